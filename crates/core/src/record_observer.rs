//! An [`Observer`] that records a run with `crates/record`: an MCAP file (hull scene coloured
//! by the major principal stress by default, exact frames, energy and metric series) and a
//! VTU/PVD series for ParaView. Frames are written at the solver's frame interval; energies at
//! every frame too. Errors while writing are kept and returned by [`RecordObserver::finish`]
//! (the solver loop is never interrupted by an I/O error). Call `finish(complete)` at the end:
//! an interrupted or failed run is finalised as "incomplete" so the files stay readable.

use std::path::{Path, PathBuf};

use crate::error::{CoreError, Result};
use crate::model::Model;
use crate::observer::{Frame, Observer, StepInfo};
use crate::record::{self, Field, McapOptions, McapRecorder, Topology, VtuSeries};
use crate::solver::StepReport;

/// Which files to write.
#[derive(Clone, Debug)]
pub struct RecordOptions {
    /// Write `BASE.mcap`.
    pub mcap: bool,
    /// Write `BASE_NNNN.vtu` + `BASE.pvd`.
    pub vtu: bool,
    /// MCAP options (colouring, clock).
    pub mcap_options: McapOptions,
    /// Keep only every n-th frame for the VTU series (VTU frames are large).
    pub vtu_every: usize,
}

impl Default for RecordOptions {
    fn default() -> Self {
        RecordOptions {
            mcap: true,
            vtu: true,
            mcap_options: McapOptions::default(),
            vtu_every: 1,
        }
    }
}

/// Records frames to MCAP and VTU.
pub struct RecordObserver {
    mcap: Option<McapRecorder>,
    vtu: Option<VtuSeries>,
    vtu_every: usize,
    frames: u64,
    stress: Vec<[f64; 3]>,
    state: Vec<u8>,
    bar_force: Vec<f64>,
    sigma1: Vec<f64>,
    /// Green–Lagrange strain `(E11, E22, γ12)` of each film triangle (VTU `green_strain`).
    strain: Vec<[f64; 3]>,
    /// Strain energy of each film triangle and of each bar, J (VTU `strain_energy`: the cells
    /// sum to the run's strain energy, so colouring by it shows where that energy sits).
    tri_energy: Vec<f64>,
    bar_energy: Vec<f64>,
    /// Film strain energy per unit reference area, J/m² (VTU `strain_energy_density`: free of
    /// the mesh's grading, which `strain_energy` per cell is not).
    energy_density: Vec<f64>,
    /// Reference area `A0` of each film triangle, m² (from the model at creation).
    area0: Vec<f64>,
    /// Out-of-balance force per node, `f_ext − f_int + reaction` (N): zero at equilibrium
    /// except on nodes tied to a rigid fitting (they carry their share of the fitting's
    /// balance); where a relaxation stalls, this shows where (VTU point field `out_of_balance`).
    out_of_balance: Vec<[f64; 3]>,
    /// Self-contact force per node, N (VTU point field `contact_force`; zero where no pair
    /// acts and throughout a step with contact off): where the film presses on itself, and
    /// how hard. It is part of `f_ext`, so of `out_of_balance` too.
    contact_force: Vec<[f64; 3]>,
    error: Option<String>,
    step_name: String,
    stop: Option<Box<dyn FnMut() -> bool + Send>>,
}

impl std::fmt::Debug for RecordObserver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RecordObserver")
            .field("frames", &self.frames)
            .field("error", &self.error)
            .finish()
    }
}

fn out_err(e: record::RecordError) -> CoreError {
    CoreError::Output(e.to_string())
}

/// Makes a run's output folder (and its parents). A folder that cannot be made is the user's
/// input at fault, [`CoreError::Input`] naming the folder (a file in its place says so), so the
/// CLI exits 2 and Python raises `InputError`; both call this before a run starts, and
/// [`RecordObserver::create`] calls it too.
pub fn create_out_dir(dir: &Path) -> Result<()> {
    let problem = if dir.exists() && !dir.is_dir() {
        Some("is a file, not a folder (give a folder for the run's files)".to_string())
    } else {
        std::fs::create_dir_all(dir).err().map(|e| e.to_string())
    };
    match problem {
        None => Ok(()),
        Some(message) => Err(CoreError::Input {
            file: dir.display().to_string(),
            message,
        }),
    }
}

impl RecordObserver {
    /// Create the files `dir/base.mcap` and `dir/base_*.vtu`, `dir/base.pvd`.
    pub fn create(dir: &Path, base: &str, model: &Model, opts: RecordOptions) -> Result<Self> {
        create_out_dir(dir)?;
        let bars = model.bars.nodes.clone();
        let topo = Topology {
            n_nodes: model.n_nodes(),
            triangles: &model.triangles.nodes,
            bars: &bars,
        };
        let mcap = if opts.mcap {
            Some(
                McapRecorder::create(
                    dir.join(format!("{base}.mcap")),
                    topo,
                    opts.mcap_options.clone(),
                )
                .map_err(out_err)?,
            )
        } else {
            None
        };
        let vtu = if opts.vtu {
            Some(VtuSeries::create(dir, base, topo).map_err(out_err)?)
        } else {
            None
        };
        Ok(RecordObserver {
            mcap,
            vtu,
            vtu_every: opts.vtu_every.max(1),
            frames: 0,
            stress: vec![[0.0; 3]; model.n_triangles()],
            state: vec![0; model.n_triangles()],
            bar_force: vec![0.0; model.n_bars()],
            sigma1: vec![0.0; model.n_triangles()],
            strain: vec![[0.0; 3]; model.n_triangles()],
            tri_energy: vec![0.0; model.n_triangles()],
            bar_energy: vec![0.0; model.n_bars()],
            energy_density: vec![0.0; model.n_triangles()],
            area0: model.triangles.area0.clone(),
            out_of_balance: vec![[0.0; 3]; model.n_nodes()],
            contact_force: vec![[0.0; 3]; model.n_nodes()],
            error: None,
            step_name: String::new(),
            stop: None,
        })
    }

    /// Also poll this function in `should_stop` (e.g. a Ctrl-C flag).
    pub fn with_stop(mut self, f: impl FnMut() -> bool + Send + 'static) -> Self {
        self.stop = Some(Box::new(f));
        self
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Add a metric series sample (`/metrics`).
    pub fn metrics(&mut self, time: f64, step: u64, values: &[(&str, f64)]) {
        if let Some(m) = &mut self.mcap
            && let Err(e) = m.write_metrics(time, step, values)
        {
            self.error.get_or_insert(e.to_string());
        }
    }

    /// Put a key/value into the MCAP summary record.
    pub fn summary(&mut self, key: &str, value: &str) {
        if let Some(m) = &mut self.mcap {
            m.set_summary(key, value);
        }
    }

    /// Finalise the files; `complete = false` marks the MCAP summary incomplete (interrupted
    /// or failed run). Returns the paths written, or the first write error.
    pub fn finish(self, complete: bool, reason: &str) -> Result<Vec<PathBuf>> {
        let mut paths = Vec::new();
        if let Some(m) = self.mcap {
            let p = m.path().to_path_buf();
            if complete {
                m.finish()
            } else {
                m.finish_incomplete(reason)
            }
            .map_err(out_err)?;
            paths.push(p);
        }
        if let Some(v) = self.vtu {
            paths.push(v.finish().map_err(out_err)?);
        }
        if let Some(e) = self.error {
            return Err(CoreError::Output(e));
        }
        Ok(paths)
    }
}

impl Observer for RecordObserver {
    fn on_step_start(&mut self, info: &StepInfo<'_>) {
        self.step_name = info.name.to_string();
    }

    fn on_frame(&mut self, f: &Frame<'_>) {
        for (i, o) in f.fields.tri.iter().enumerate() {
            self.stress[i] = o.stress;
            self.state[i] = o.state as u8;
        }
        for (i, o) in f.fields.bar.iter().enumerate() {
            self.bar_force[i] = o.axial;
        }
        let step = self.frames;
        if let Some(m) = &mut self.mcap {
            let frame = record::Frame {
                stress: &self.stress,
                state: &self.state,
                bar_force: &self.bar_force,
                ..record::Frame::new(f.time, step, &f.state.x)
            };
            let en = record::Energies {
                time: f.time,
                step,
                kinetic: f.energies.kinetic,
                strain: f.energies.strain(),
                viscous: f.energies.viscous,
                external_work: f.energies.external_work,
                balance: f.energies.balance,
            };
            let r = m.write_frame(&frame).and_then(|_| m.write_energies(&en));
            let r = r.and_then(|_| match f.residual {
                Some(res) => m.write_metrics(
                    f.time,
                    step,
                    &[("residual", res), ("iteration", f.iteration as f64)],
                ),
                None => Ok(()),
            });
            if let Err(e) = r {
                self.error.get_or_insert(e.to_string());
            }
        }
        if let Some(v) = &mut self.vtu
            && self.frames.is_multiple_of(self.vtu_every as u64)
        {
            // the fields only the VTU frames carry, filled only for them
            let fl = f.fields;
            for (i, o) in fl.tri.iter().enumerate() {
                self.sigma1[i] = crate::element::stress::principal(o.stress)[0];
                self.strain[i] = o.strain;
                self.tri_energy[i] = o.energy;
            }
            crate::measure::strain_energy_density_into(
                &fl.tri,
                &self.area0,
                &mut self.energy_density,
            );
            for (b, o) in self.bar_energy.iter_mut().zip(&fl.bar) {
                *b = o.energy;
            }
            let film = [
                Field::triple("pk2_stress", &self.stress),
                Field::scalar("sigma1", &self.sigma1),
                Field::u8("state", &self.state),
                Field::triple("green_strain", &self.strain),
                Field::scalar("strain_energy", &self.tri_energy),
                Field::scalar("strain_energy_density", &self.energy_density),
            ];
            let bars = [
                Field::scalar("axial_force", &self.bar_force),
                Field::scalar("strain_energy", &self.bar_energy),
            ];
            for (i, o) in self.out_of_balance.iter_mut().enumerate() {
                *o = [0, 1, 2].map(|d| fl.f_ext[i][d] - fl.f_int[i][d] + fl.reaction[i][d]);
            }
            match f.contact_force {
                Some(c) => self.contact_force.copy_from_slice(c),
                None => self.contact_force.fill([0.0; 3]),
            }
            let points = [
                Field::triple("out_of_balance", &self.out_of_balance),
                Field::triple("contact_force", &self.contact_force),
            ];
            if let Err(e) = v.write_frame(
                f.time,
                step,
                &f.state.x,
                &points,
                &film,
                if self.bar_force.is_empty() {
                    &[]
                } else {
                    &bars
                },
            ) {
                self.error.get_or_insert(e.to_string());
            }
        }
        self.frames += 1;
    }

    fn on_step_end(&mut self, report: &StepReport) {
        if let Some(m) = &mut self.mcap {
            m.set_summary(
                format!("step.{}", report.name),
                format!(
                    "{} iterations, converged {}",
                    report.iterations, report.converged
                ),
            );
        }
    }

    fn should_stop(&mut self) -> bool {
        self.stop.as_mut().map(|f| f()).unwrap_or(false)
    }
}
