//! The membrane under simple shear (PROCEDURES.md §1): a rectangle `L × H` in the x–y plane,
//! bottom edge fixed, top edge moved by `δx` in +x with its other translations fixed, short edges
//! free, out-of-plane motion free.
//!
//! Mesh: `nx × ny` rectangular cells (aspect close to square, `2·nx·ny ≈` the requested triangle
//! count), each split by one diagonal, the diagonal direction alternating like a checkerboard
//! (a "union-jack" pattern) so the mesh is symmetric about both centre lines.
//!
//! Loading: a [`ShearSchedule`] of segments (ramp, hold, unload). The explicit method runs each
//! segment as a step with a smooth-step (isotropic reference) or linear (SF420 tests) amplitude.
//! **Mass scaling (explicit):** the real density makes 5 s of physical time take millions of
//! steps. Every explicit segment instead scales the density so that the segment lasts
//! [`QUASI_STATIC_PERIODS`] periods of the sheet's fundamental shear mode
//! `T1 = 2H/√(G/ρ)` (never below the real density). 40 periods per ramp keep the dynamic
//! response below ~1e-4 of the static one for a smooth step; the time the material sees is the
//! real time, so the SF420 pseudoelastic law is evaluated at the test's own times. The same rule
//! holds for every case and mesh.
//!
//! Pseudoelastic increments (SF420): each loading ramp is split into `increments` equal
//! sub-steps, and a new strain increment is started in every element at the start of each but
//! the first (PHYSICS.md §4.5). So with `m` increments, increment `i` is applied at
//! `t_{i−1} = (i−1)·t_L/m` with the strain `ε(t_i) − ε(t_{i−1})` of the solved field, and the
//! quasi-static method solves equilibrium at every `t_i` with that history; the end-of-ramp force
//! is observed at `t_L`, where increment `i` has the compliance `D0 + g2·ΔD((t_L − t_{i−1})/(a_T·a_σ))`.
//! The increments combine as the reference's separate analyses by default
//! ([`ShearConfig::sf420`]; `docs/VALIDATION.md`, SF420 section, compares both definitions).

use std::collections::BTreeMap;

use crate::amplitude::Amplitude;
use crate::error::{CoreError, Result};
use crate::materials::sf420::Superposition;
use crate::materials::{FilmLaw, FilmState, Sf420Film};
use crate::model::{FilmSection, Model, ModelBuilder};
use crate::observer::{Frame, Observer, Observers};
use crate::procedure::step::{ExplicitSettings, RelaxSettings, Step};
use crate::solver::Simulation;

/// Fundamental shear periods per explicit segment (see the module docs).
pub const QUASI_STATIC_PERIODS: f64 = 40.0;

/// The Wong–Pellegrino rectangle (m) and film.
pub mod wong_pellegrino {
    /// Length L, m.
    pub const LENGTH: f64 = 0.380;
    /// Height H, m.
    pub const HEIGHT: f64 = 0.128;
    /// Thickness, m.
    pub const THICKNESS: f64 = 0.025e-3;
    /// Young's modulus, Pa.
    pub const YOUNG: f64 = 3530e6;
    /// Poisson's ratio.
    pub const POISSON: f64 = 0.33;
    /// Density, kg/m³.
    pub const DENSITY: f64 = 1460.0;
    /// Shear displacement, m.
    pub const DELTA_X: f64 = 3e-3;
    /// Ramp and hold durations of the reference, s.
    pub const STEP_TIME: f64 = 2.5;
    /// Exact tension-field major PK2 stress for Green–Lagrange strain (REFERENCE.md), Pa:
    /// `E·ε1`, `ε1 = γ²/4 + √(γ⁴/16 + γ²/4)`, `γ = δx/H`.
    pub fn sigma1_exact_pk2() -> f64 {
        let g = DELTA_X / HEIGHT;
        let e1 = g * g / 4.0 + (g.powi(4) / 16.0 + g * g / 4.0).sqrt();
        YOUNG * e1
    }
}

/// SF420 film data (PHYSICS.md §4.5): thickness 38 µm; density of LLDPE.
pub mod sf420 {
    /// Thickness, m.
    pub const THICKNESS: f64 = 38e-6;
    /// Density, kg/m³ (LLDPE, 920 kg/m³; only inertia — irrelevant to the quasi-static result).
    pub const DENSITY: f64 = 920.0;
}

/// How the top edge moves over one segment.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// Name ("ramp", "hold", "unload").
    pub name: String,
    /// Duration, s.
    pub duration: f64,
    /// Displacement fraction of `δx` at the start and the end.
    pub from: f64,
    /// End fraction.
    pub to: f64,
    /// A loading segment is split into the pseudoelastic increments.
    pub split: bool,
}

/// Ramp/hold/unload schedule and the amplitude shape.
#[derive(Clone, Debug, PartialEq)]
pub struct ShearSchedule {
    /// The segments in order.
    pub segments: Vec<Segment>,
    /// Smooth step (true) or linear (false) within each segment.
    pub smooth: bool,
}

impl ShearSchedule {
    /// The Wong–Pellegrino schedule: smooth ramp 2.5 s, hold 2.5 s.
    pub fn isotropic_reference() -> Self {
        let t = wong_pellegrino::STEP_TIME;
        ShearSchedule {
            segments: vec![
                Segment {
                    name: "ramp".into(),
                    duration: t,
                    from: 0.0,
                    to: 1.0,
                    split: true,
                },
                Segment {
                    name: "hold".into(),
                    duration: t,
                    from: 1.0,
                    to: 1.0,
                    split: false,
                },
            ],
            smooth: true,
        }
    }
    /// A linear ramp over `t_l`, hold over `t_c`, optional linear unload over `t_u`.
    pub fn ramp_hold_unload(t_l: f64, t_c: f64, t_u: Option<f64>) -> Self {
        let mut segments = vec![Segment {
            name: "ramp".into(),
            duration: t_l,
            from: 0.0,
            to: 1.0,
            split: true,
        }];
        if t_c > 0.0 {
            segments.push(Segment {
                name: "hold".into(),
                duration: t_c,
                from: 1.0,
                to: 1.0,
                split: false,
            });
        }
        if let Some(tu) = t_u {
            segments.push(Segment {
                name: "unload".into(),
                duration: tu,
                from: 1.0,
                to: 0.0,
                split: true,
            });
        }
        ShearSchedule {
            segments,
            smooth: false,
        }
    }
}

/// Solution method of the shear procedure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShearMethod {
    /// Explicit dynamics with the mass scaling of the module docs.
    Explicit,
    /// Quasi-static relaxation at the end of every (sub-)segment.
    QuasiStatic,
}

/// A shear test definition.
#[derive(Clone, Debug)]
pub struct ShearConfig {
    /// Length L (x), m.
    pub length: f64,
    /// Height H (y), m.
    pub height: f64,
    /// Film law.
    pub law: FilmLaw,
    /// Thickness, m.
    pub thickness: f64,
    /// Density, kg/m³.
    pub density: f64,
    /// Material axis 1 along x (true: isotropic, SF420 "M") or along y (SF420 "T").
    pub machine_along_x: bool,
    /// Shear displacement δx, m.
    pub delta_x: f64,
    /// Approximate number of triangles.
    pub triangles: usize,
    /// Loading schedule.
    pub schedule: ShearSchedule,
    /// Pseudoelastic increments per loading segment (1 for an elastic law).
    pub increments: usize,
    /// Method.
    pub method: ShearMethod,
    /// Explicit settings (mass scaling is set per segment by the procedure).
    pub explicit: ExplicitSettings,
    /// Relaxation settings.
    pub relax: RelaxSettings,
}

impl ShearConfig {
    /// The Wong–Pellegrino isotropic test.
    pub fn isotropic(triangles: usize, method: ShearMethod) -> Self {
        use wong_pellegrino as w;
        ShearConfig {
            length: w::LENGTH,
            height: w::HEIGHT,
            law: FilmLaw::isotropic(w::YOUNG, w::POISSON),
            thickness: w::THICKNESS,
            density: w::DENSITY,
            machine_along_x: true,
            delta_x: w::DELTA_X,
            triangles,
            schedule: ShearSchedule::isotropic_reference(),
            increments: 1,
            method,
            explicit: ExplicitSettings::default(),
            relax: RelaxSettings::default(),
        }
    }

    /// An SF420 test from `data/sf420_shear_tests.csv`, with the increments combined as the
    /// reference work did ([`Superposition::Separate`]: each increment its own pseudoelastic
    /// analysis, stresses summed). This is the definition behind the REFERENCE.md forces of
    /// test b (16.445 / 18.970 / 20.117 N); see [`ShearConfig::sf420_with`] for the other.
    pub fn sf420(
        test: &Sf420Test,
        increments: usize,
        triangles: usize,
        method: ShearMethod,
    ) -> Self {
        Self::sf420_with(test, increments, triangles, method, Superposition::Separate)
    }

    /// An SF420 test with a chosen [`Superposition`] ([`Superposition::Coupled`]: PHYSICS.md
    /// §4.5 as written, one `g2`/`a_σ` from the total stress per element, which converges to the
    /// Schapery integral as the increments get finer).
    pub fn sf420_with(
        test: &Sf420Test,
        increments: usize,
        triangles: usize,
        method: ShearMethod,
        superposition: Superposition,
    ) -> Self {
        ShearConfig {
            length: wong_pellegrino::LENGTH,
            height: wong_pellegrino::HEIGHT,
            law: FilmLaw::Sf420(Box::new(
                Sf420Film::new(test.temperature_k).with_superposition(superposition),
            )),
            thickness: sf420::THICKNESS,
            density: sf420::DENSITY,
            machine_along_x: test.direction == 'M',
            delta_x: test.delta_x_mm * 1e-3,
            triangles,
            schedule: ShearSchedule::ramp_hold_unload(test.t_l, test.t_c, test.t_u),
            increments,
            method,
            explicit: ExplicitSettings::default(),
            relax: RelaxSettings::default(),
        }
    }
}

/// One row of `sf420_shear_tests.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct Sf420Test {
    /// Test letter.
    pub test: String,
    /// 'M' or 'T'.
    pub direction: char,
    /// Shear displacement, mm.
    pub delta_x_mm: f64,
    /// Temperature, K.
    pub temperature_k: f64,
    /// Ramp time, s.
    pub t_l: f64,
    /// Hold time, s.
    pub t_c: f64,
    /// Unload time, s (none if blank).
    pub t_u: Option<f64>,
}

/// Read the SF420 shear tests (comment lines start with '#'); errors name the file, line and field.
pub fn read_sf420_tests(path: &std::path::Path) -> Result<Vec<Sf420Test>> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| CoreError::Input {
        file: file.clone(),
        message: e.to_string(),
    })?;
    let mut out = Vec::new();
    let mut header: Option<Vec<String>> = None;
    for (ln, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = line.split(',').map(|c| c.trim()).collect();
        let Some(h) = &header else {
            header = Some(cols.iter().map(|c| c.to_string()).collect());
            continue;
        };
        let get = |name: &str| -> Result<&str> {
            let i = h
                .iter()
                .position(|c| c == name)
                .ok_or_else(|| CoreError::Input {
                    file: file.clone(),
                    message: format!("missing column '{name}'"),
                })?;
            Ok(cols.get(i).copied().unwrap_or(""))
        };
        let num = |name: &str| -> Result<f64> {
            let v = get(name)?;
            v.parse::<f64>().map_err(|_| CoreError::Input {
                file: file.clone(),
                message: format!("line {}: field '{name}' = '{v}' is not a number", ln + 1),
            })
        };
        let dir = get("direction")?;
        let direction = match dir {
            "M" => 'M',
            "T" => 'T',
            _ => {
                return Err(CoreError::Input {
                    file: file.clone(),
                    message: format!(
                        "line {}: field 'direction' = '{dir}' must be M or T",
                        ln + 1
                    ),
                });
            }
        };
        let tu = get("t_U_s")?;
        out.push(Sf420Test {
            test: get("test")?.to_string(),
            direction,
            delta_x_mm: num("delta_x_mm")?,
            temperature_k: num("temperature_K")?,
            t_l: num("t_L_s")?,
            t_c: num("t_C_s")?,
            t_u: if tu.is_empty() {
                None
            } else {
                Some(num("t_U_s")?)
            },
        });
    }
    Ok(out)
}

/// The structured rectangle mesh as a model, with node sets "bottom", "top", "left", "right"
/// and the nodes of every triangle.
pub fn rectangle_model(cfg: &ShearConfig) -> Result<(Model, usize, usize)> {
    if !(cfg.length > 0.0 && cfg.height > 0.0 && cfg.delta_x.is_finite()) {
        return Err(CoreError::BadParameter {
            field: "shear: length/height".into(),
            value: cfg.length,
            reason: "must be positive",
        });
    }
    if cfg.triangles < 4 {
        return Err(CoreError::BadParameter {
            field: "shear: triangles".into(),
            value: cfg.triangles as f64,
            reason: "need at least 4 triangles",
        });
    }
    let ny = ((cfg.triangles as f64 * cfg.height / (2.0 * cfg.length))
        .sqrt()
        .round() as usize)
        .max(1);
    let ny = ny + ny % 2; // even: the mid-height line is a mesh line
    let nx = ((cfg.triangles as f64 / (2.0 * ny as f64)).round() as usize).max(1);
    let nx = nx + nx % 2;
    let mut b = ModelBuilder::new();
    let film = b.add_film(FilmSection::new(
        cfg.law.clone(),
        cfg.thickness,
        cfg.density,
    ));
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    for j in 0..=ny {
        for i in 0..=nx {
            b.add_node([
                cfg.length * i as f64 / nx as f64,
                cfg.height * j as f64 / ny as f64,
                0.0,
            ]);
        }
    }
    let refxy = |p: [f64; 3]| {
        if cfg.machine_along_x {
            [p[0], p[1]]
        } else {
            [p[1], -p[0]]
        }
    };
    for j in 0..ny {
        for i in 0..nx {
            let (a, bb, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            let tris = if (i + j) % 2 == 0 {
                [[a, bb, c], [a, c, d]]
            } else {
                [[a, bb, d], [bb, c, d]]
            };
            for t in tris {
                let r = [
                    refxy(b.node_position(t[0])),
                    refxy(b.node_position(t[1])),
                    refxy(b.node_position(t[2])),
                ];
                b.add_triangle(t, r, film);
            }
        }
    }
    b.add_node_set("bottom", (0..=nx).map(|i| id(i, 0)).collect());
    b.add_node_set("top", (0..=nx).map(|i| id(i, ny)).collect());
    b.add_node_set("left", (0..=ny).map(|j| id(0, j)).collect());
    b.add_node_set("right", (0..=ny).map(|j| id(nx, j)).collect());
    Ok((b.build()?, nx, ny))
}

/// One sample of the force history.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ShearSample {
    /// Time, s.
    pub time: f64,
    /// Top-edge displacement, m.
    pub displacement: f64,
    /// Shear force on the top edge, N.
    pub shear_force: f64,
    /// Strain energy, J.
    pub strain_energy: f64,
    /// Kinetic energy, J.
    pub kinetic_energy: f64,
}

/// What the triangles at one corner of the sheet do.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Corner {
    /// "bottom-left", "bottom-right", "top-right", "top-left".
    pub name: &'static str,
    /// Triangles touching the corner node.
    pub n_triangles: usize,
    /// How many of them are slack.
    pub n_slack: usize,
    /// Their largest major principal PK2 stress, Pa.
    pub max_sigma1: f64,
}

/// Results of a shear test.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ShearResult {
    /// Mean major principal PK2 stress along the mid-height line over the central third, Pa.
    pub sigma1_mid: f64,
    /// Most negative minor principal PK2 stress anywhere, Pa.
    pub sigma2_min: f64,
    /// Mean tension (wrinkle) direction along the mid-line, degrees from +x.
    pub wrinkle_angle_mid_deg: f64,
    /// Mean tension direction over all wrinkled elements, degrees from +x.
    pub wrinkle_angle_mean_deg: f64,
    /// Strain energy at the end, J.
    pub strain_energy: f64,
    /// Strain energy at the end of each segment, J.
    pub segment_strain_energy: BTreeMap<String, f64>,
    /// Shear force at the end of each segment, N.
    pub segment_shear_force: BTreeMap<String, f64>,
    /// Final shear force, N.
    pub shear_force: f64,
    /// Shear force at the end of the (first) loading ramp, N.
    pub shear_force_end_of_ramp: f64,
    /// Triangles.
    pub n_triangles: usize,
    /// Elements by state.
    pub n_taut: usize,
    /// Wrinkled elements.
    pub n_wrinkled: usize,
    /// Slack elements.
    pub n_slack: usize,
    /// Per corner (bottom-left, bottom-right, top-right, top-left): the number of slack
    /// triangles among those touching the corner node, and their largest major PK2 stress (Pa).
    pub corners: Vec<Corner>,
    /// Iterations / time steps per step.
    pub iterations: Vec<u64>,
    /// Force and energy history.
    pub history: Vec<ShearSample>,
    /// Largest relative energy-balance error of the explicit steps.
    pub energy_balance_error: f64,
    /// Intersecting pairs of triangles of the sheet at the end
    /// (`contact::count_intersections`; a sheet in plane shear folds nothing: 0).
    pub intersections: usize,
    /// Wall time of the solve, s.
    pub wall_s: f64,
}

struct HistoryRecorder {
    top: Vec<u32>,
    x0: f64,
    history: Vec<ShearSample>,
}

impl Observer for HistoryRecorder {
    fn on_frame(&mut self, f: &Frame<'_>) {
        let mut force = 0.0;
        for &a in &self.top {
            force += f.fields.f_int[a as usize][0];
        }
        let d = f.state.x[self.top[0] as usize][0] - self.x0;
        self.history.push(ShearSample {
            time: f.time,
            displacement: d,
            shear_force: force,
            strain_energy: f.energies.strain(),
            kinetic_energy: f.energies.kinetic,
        });
    }
}

/// Run the shear test; returns the simulation (for recording the final state) and the results.
pub fn run_shear(
    cfg: &ShearConfig,
    observer: &mut dyn Observer,
) -> Result<(Simulation, ShearResult)> {
    let wall = std::time::Instant::now();
    let (model, _nx, _ny) = rectangle_model(cfg)?;
    let top = model.node_set("top")?.to_vec();
    let bottom = model.node_set("bottom")?.to_vec();
    let mut sim = Simulation::new(model);
    sim.constraints.fix_all(&bottom, &sim.state);
    sim.constraints.fix(&top, [false, true, true], &sim.state);
    // amplitude over the whole schedule, in absolute time
    let mut t = 0.0;
    let mut pieces: Vec<(f64, f64, f64, f64)> = Vec::new();
    for s in &cfg.schedule.segments {
        pieces.push((t, t + s.duration, s.from, s.to));
        t += s.duration;
    }
    let amp = if cfg.schedule.smooth {
        // smooth steps chained: a table cannot express them, so one SmoothStep per segment is
        // set when the segment starts (see below)
        None
    } else {
        let mut pts = vec![[0.0, pieces.first().map(|p| p.2).unwrap_or(0.0)]];
        for p in &pieces {
            pts.push([p.1, p.3]);
        }
        Some(Amplitude::Table(pts))
    };
    let x_top0 = sim.state.x[top[0] as usize][0];
    let mut rec = HistoryRecorder {
        top: top.clone(),
        x0: x_top0,
        history: Vec::new(),
    };
    let g = cfg.law_shear_modulus();
    let t1_real = 2.0 * cfg.height / (g / cfg.density).sqrt();
    let mut iterations = Vec::new();
    let mut seg_u = BTreeMap::new();
    let mut seg_f = BTreeMap::new();
    let mut end_of_ramp = None;
    let mut balance_err: f64 = 0.0;
    for (si, s) in cfg.schedule.segments.iter().enumerate() {
        let (ta, tb, fa, fb) = pieces[si];
        let a = match &amp {
            Some(tab) => tab.clone(),
            None => Amplitude::SmoothStep {
                t0: ta,
                t1: tb,
                a0: fa,
                a1: fb,
            },
        };
        // re-prescribe from the initial top position (base = x0) with this segment's amplitude
        let ai = sim.constraints.add_amplitude(a);
        set_top(&mut sim, &top, x_top0, cfg.delta_x, ai);
        let n_sub = if s.split { cfg.increments.max(1) } else { 1 };
        for k in 0..n_sub {
            let dur = s.duration / n_sub as f64;
            let name = if n_sub > 1 {
                format!("{}-{}", s.name, k + 1)
            } else {
                s.name.clone()
            };
            let mut step = match cfg.method {
                ShearMethod::Explicit => {
                    let mut e = cfg.explicit.clone();
                    let t1_target = dur / QUASI_STATIC_PERIODS;
                    e.mass_scaling = (t1_target / t1_real).powi(2).max(1.0);
                    Step::explicit(&name, dur, e)
                }
                ShearMethod::QuasiStatic => Step::quasi_static(&name, dur, cfg.relax.clone()),
            };
            // a new pseudoelastic increment at every sub-step boundary of a loading segment
            // except the very first of the test (a fresh history is one increment from t = 0)
            step.begin_increment = s.split && cfg.increments > 1 && sim.state.time > 0.0;
            if s.split && sim.state.time > 0.0 && k == 0 && cfg.increments > 1 {
                step.begin_increment = true;
            }
            let report = {
                let mut obs = Observers(vec![&mut rec, observer]);
                sim.run_step(&step, &mut obs)?
            };
            iterations.push(report.iterations);
            if let Some(e) = report.energy_balance_error {
                balance_err = balance_err.max(e);
            }
        }
        sim.evaluate();
        let force: f64 = top.iter().map(|&a| sim.fields.f_int[a as usize][0]).sum();
        seg_u.insert(s.name.clone(), sim.energies.strain());
        seg_f.insert(s.name.clone(), force);
        if s.name == "ramp" && end_of_ramp.is_none() {
            end_of_ramp = Some(force);
        }
    }
    sim.evaluate();
    let res = measure(
        cfg,
        &sim,
        &top,
        rec.history,
        iterations,
        seg_u,
        seg_f,
        end_of_ramp,
        balance_err,
        wall.elapsed().as_secs_f64(),
    );
    Ok((sim, res))
}

fn set_top(sim: &mut Simulation, top: &[u32], x0: f64, delta: f64, amp: u32) {
    use crate::constraint::{DofConstraint, DofMotion};
    sim.constraints
        .dofs
        .retain(|d| !(d.axis == 0 && top.contains(&d.node)));
    for &a in top {
        sim.constraints.dofs.push(DofConstraint {
            node: a,
            axis: 0,
            motion: DofMotion::Prescribed {
                base: x0 + (sim.model.x0[a as usize][0] - sim.model.x0[top[0] as usize][0]),
                magnitude: delta,
                amplitude: amp,
            },
        });
    }
}

impl ShearConfig {
    /// In-plane shear modulus `C66` of the taut film (probed), Pa.
    fn law_shear_modulus(&self) -> f64 {
        crate::model::probe_stiffness(&self.law)[2][2]
    }
}

#[allow(clippy::too_many_arguments)]
fn measure(
    cfg: &ShearConfig,
    sim: &Simulation,
    top: &[u32],
    history: Vec<ShearSample>,
    iterations: Vec<u64>,
    seg_u: BTreeMap<String, f64>,
    seg_f: BTreeMap<String, f64>,
    end_of_ramp: Option<f64>,
    balance_err: f64,
    wall_s: f64,
) -> ShearResult {
    let model = &sim.model;
    let stresses = sim.element_stresses();
    let rot = if cfg.machine_along_x { 0.0 } else { 90.0 };
    let (l, h) = (cfg.length, cfg.height);
    let mut s1 = 0.0;
    let mut ang = 0.0;
    let mut n_mid = 0usize;
    let mut s2min = f64::INFINITY;
    let (mut wsum, mut wn) = (0.0, 0usize);
    let names = ["bottom-left", "bottom-right", "top-right", "top-left"];
    let corners = [[0.0, 0.0], [l, 0.0], [l, h], [0.0, h]];
    let mut corner_out: Vec<Corner> = names
        .iter()
        .map(|&name| Corner {
            name,
            n_triangles: 0,
            n_slack: 0,
            max_sigma1: f64::NEG_INFINITY,
        })
        .collect();
    for (e, st) in stresses.iter().enumerate() {
        let n = model.triangles.nodes[e];
        let ys: Vec<f64> = n.iter().map(|&a| model.x0[a as usize][1]).collect();
        let xs: Vec<f64> = n.iter().map(|&a| model.x0[a as usize][0]).collect();
        let (ymin, ymax) = (
            ys.iter().cloned().fold(f64::INFINITY, f64::min),
            ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        );
        let xc = xs.iter().sum::<f64>() / 3.0;
        s2min = s2min.min(st.pk2_principal[1]);
        let deg = (st.angle.to_degrees() + rot).rem_euclid(180.0);
        if st.state == FilmState::Wrinkled {
            wsum += deg;
            wn += 1;
        }
        if ymin <= 0.5 * h + 1e-12 && ymax >= 0.5 * h - 1e-12 && xc > l / 3.0 && xc < 2.0 * l / 3.0
        {
            s1 += st.pk2_principal[0];
            ang += deg;
            n_mid += 1;
        }
        for (c, p) in corners.iter().enumerate() {
            if n.iter().any(|&a| {
                (model.x0[a as usize][0] - p[0]).hypot(model.x0[a as usize][1] - p[1]) < 1e-9 * l
            }) {
                let co = &mut corner_out[c];
                co.n_triangles += 1;
                co.n_slack += usize::from(st.state == FilmState::Slack);
                co.max_sigma1 = co.max_sigma1.max(st.pk2_principal[0]);
            }
        }
    }
    let counts = sim.state_counts();
    let force: f64 = top.iter().map(|&a| sim.fields.f_int[a as usize][0]).sum();
    ShearResult {
        sigma1_mid: s1 / n_mid.max(1) as f64,
        sigma2_min: s2min,
        wrinkle_angle_mid_deg: ang / n_mid.max(1) as f64,
        wrinkle_angle_mean_deg: if wn > 0 { wsum / wn as f64 } else { f64::NAN },
        strain_energy: sim.energies.strain(),
        segment_strain_energy: seg_u,
        segment_shear_force: seg_f,
        shear_force: force,
        shear_force_end_of_ramp: end_of_ramp.unwrap_or(force),
        n_triangles: model.n_triangles(),
        n_taut: counts[0],
        n_wrinkled: counts[1],
        n_slack: counts[2],
        corners: corner_out,
        iterations,
        history,
        energy_balance_error: balance_err,
        intersections: crate::contact::count_intersections(&sim.state.x, &model.triangles.nodes),
        wall_s,
    }
}
