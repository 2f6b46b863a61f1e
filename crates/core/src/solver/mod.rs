//! The simulation: a model, its state, constraints and loads, and the two solution methods
//! (explicit central differences, quasi-static relaxation) behind one `run_step`.
//!
//! ```text
//! let mut sim = Simulation::new(model);
//! sim.constraints.fix_all(&bottom, &sim.state);
//! let a = sim.constraints.add_amplitude(Amplitude::SmoothStep { t0: 0.0, t1: 1.0, a0: 0.0, a1: 1.0 });
//! sim.constraints.prescribe(&top, 0, 3e-3, a, &sim.state);
//! sim.add_load(Box::new(Gravity::default()), Amplitude::Constant(1.0));
//! let report = sim.run_step(&Step::quasi_static("ramp", 1.0, RelaxSettings::default()), &mut NoObserver)?;
//! ```

pub mod assembly;
pub mod contact_stage;
pub mod explicit;
pub(crate) mod lbfgs;
pub mod relax;
pub(crate) mod rigid_modes;
pub mod stable;

use serde::Serialize;

use crate::amplitude::Amplitude;
use crate::constraint::Constraints;
use crate::element::{BarOut, ElementStress, FilmOut, element_stress};
use crate::error::Result;
use crate::external::ExternalLoad;
use crate::materials::{FilmState, Voigt};
use crate::model::{Model, NO_BODY};
use crate::observer::Observer;
use crate::procedure::step::{Method, Step};
use crate::rigid::BodyLoad;
use crate::state::State;

/// A load attached to a simulation.
pub struct LoadEntry {
    /// The load.
    pub load: Box<dyn ExternalLoad>,
    /// Its factor over time.
    pub amplitude: Amplitude,
    /// Switched on?
    pub active: bool,
}

impl std::fmt::Debug for LoadEntry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LoadEntry")
            .field("load", &self.load.name())
            .field("amplitude", &self.amplitude)
            .field("active", &self.active)
            .finish()
    }
}

/// Per-element results and nodal force fields of the last force evaluation.
#[derive(Clone, Debug, Default)]
pub struct Fields {
    /// Film triangle results (PK2 stress, strain, energy, state, angle).
    pub tri: Vec<FilmOut>,
    /// Internal forces of the three corners of each film triangle (elastic + viscous), N.
    pub tri_force: Vec<[[f64; 3]; 3]>,
    /// Bar results.
    pub bar: Vec<BarOut>,
    /// Internal nodal forces, N.
    pub f_int: Vec<[f64; 3]>,
    /// External nodal forces (all loads, incl. contact), N.
    pub f_ext: Vec<[f64; 3]>,
    /// Reactions at constrained dofs (the force the constraint applies), N.
    pub reaction: Vec<[f64; 3]>,
    /// Loads on the rigid bodies (external, without tied-node forces).
    pub body_load: Vec<BodyLoad>,
}

impl Fields {
    fn new(model: &Model) -> Self {
        let n = model.n_nodes();
        Fields {
            tri: vec![FilmOut::default(); model.n_triangles()],
            tri_force: vec![[[0.0; 3]; 3]; model.n_triangles()],
            bar: vec![BarOut::default(); model.n_bars()],
            f_int: vec![[0.0; 3]; n],
            f_ext: vec![[0.0; 3]; n],
            reaction: vec![[0.0; 3]; n],
            body_load: vec![BodyLoad::default(); model.bodies.len()],
        }
    }
}

/// Energies (PHYSICS.md §9), J.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Energies {
    /// Kinetic energy (physical, or with the mass scaling of the step). Zero at a converged
    /// quasi-static state.
    pub kinetic: f64,
    /// Film strain energy.
    pub strain_film: f64,
    /// Tendon strain energy.
    pub strain_bar: f64,
    /// Viscous dissipation accumulated since the simulation started (explicit steps).
    pub viscous: f64,
    /// Work of the external loads and of the prescribed motions accumulated since the start
    /// (explicit steps).
    pub external_work: f64,
    /// Sum of the potentials of the conservative loads (`None` contributions skipped).
    pub load_potential: f64,
    /// `kinetic + strain + viscous − external_work`: constant in an exact explicit integration.
    pub balance: f64,
    /// Self-contact penalty energy at the end of the step (0 without contact); part of the
    /// total potential. Explicit steps count the contact forces' work in `external_work`.
    pub contact: f64,
}

impl Energies {
    /// Film + tendon strain energy.
    pub fn strain(&self) -> f64 {
        self.strain_film + self.strain_bar
    }
}

/// The outcome of one step.
#[derive(Clone, Debug, Default, Serialize)]
pub struct StepReport {
    /// Step name.
    pub name: String,
    /// "explicit" or "quasi-static".
    pub method: &'static str,
    /// Quasi-static: every increment reached its tolerance. Explicit: finished its time.
    pub converged: bool,
    /// Stopped by an observer.
    pub interrupted: bool,
    /// Time steps (explicit) or relaxation iterations summed over increments (quasi-static).
    pub iterations: u64,
    /// Iterations of each load increment (quasi-static).
    pub increment_iterations: Vec<u64>,
    /// Analysis time at start and end, s.
    pub t_start: f64,
    /// Analysis time at the end, s.
    pub t_end: f64,
    /// Explicit time step used, s.
    pub dt: Option<f64>,
    /// Final relative out-of-balance force (quasi-static).
    pub residual: Option<f64>,
    /// Energies at the end.
    pub energies: Energies,
    /// Largest |balance − balance at step start| during the step relative to the largest of
    /// the strain, kinetic and work terms (explicit).
    pub energy_balance_error: Option<f64>,
    /// Film state changes counted over the last check interval (quasi-static; chatter
    /// diagnostic: a relaxation that stalls with elements flipping taut ↔ wrinkled shows it).
    pub state_flips: u64,
    /// Wall time, s.
    pub wall_s: f64,
    /// Of it, the element force stage (film and tendon internal forces, every evaluation of
    /// the step), s: the cost the contact stage ([`contact_stage::ContactReport::time_s`]) is
    /// measured against (issue 5). Where the gas pressure is fused into the element pass
    /// ([`assembly::forces`]: every procedure's balloon), it includes the pressure's film
    /// part, which that pass and its gather now evaluate.
    pub element_force_s: f64,
    /// Self-contact statistics (`None` without a contact stage), see
    /// [`contact_stage::ContactReport`].
    pub contact: Option<contact_stage::ContactReport>,
    /// Quasi-static steps that stop short of their tolerance (capped or interrupted): the nodes
    /// with the largest out-of-balance force where they stopped, largest first (at most
    /// [`RESIDUAL_HOTSPOTS`]; nodes with none left out). Empty for a converged step and for
    /// explicit steps. Where a relaxation stalls, this says where: a few nodes holding most of
    /// the residual point at a local cause (VALIDATION's stall items), a spread one at the
    /// whole model still moving.
    pub residual_hotspots: Vec<ResidualHotspot>,
    /// Kinetic damping with `RelaxSettings::rigid_mode_interval` > 0: what the rigid-mode
    /// correction did (`None` otherwise).
    pub rigid_corrections: Option<RigidCorrections>,
}

/// The rigid-mode corrections of a relaxation step (`solver/rigid_modes.rs`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct RigidCorrections {
    /// Corrections tried and kept.
    pub kept: u64,
    /// Corrections tried and undone (the residual's rigid part did not fall, or the whole
    /// residual grew too much).
    pub undone: u64,
    /// Intervals at which none was tried: less than `rigid_modes::RIGID_SHARE` of the kinetic
    /// energy was in the rigid motions, or the nodes were at rest (just after a kinetic-energy
    /// peak). Kept + undone + skipped is the step's iterations over the interval.
    pub skipped: u64,
}

/// How many nodes [`StepReport::residual_hotspots`] lists: ten, enough to tell one place from
/// several and short enough to read in a summary.
pub const RESIDUAL_HOTSPOTS: usize = 10;

/// A node where a quasi-static step stopped with much of its out-of-balance force
/// ([`StepReport::residual_hotspots`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ResidualHotspot {
    /// Node index.
    pub node: u32,
    /// Its position where the step stopped, m.
    pub position: [f64; 3],
    /// Its out-of-balance force, N: applied loads and contact less internal forces, on its
    /// free axes (what the relaxation's residual sums; a node tied to a rigid body has none of
    /// its own, its share goes to the body).
    pub residual_n: [f64; 3],
    /// `|residual_n|`, N.
    pub magnitude_n: f64,
    /// Its share of the nodes' squared out-of-balance force (the rigid bodies' left out).
    pub share: f64,
    /// The magnitude of the contact force on it, N (0 without contact).
    pub contact_n: f64,
}

/// Scratch buffers of the solver (apart from the State; nothing here is physical state).
#[derive(Clone, Debug, Default)]
pub struct Workspace {
    pub(crate) tri_partial: Vec<[f64; 2]>,
    /// Per film triangle: the corner force of a fused gas-pressure load
    /// ([`assembly::forces`]).
    pub(crate) tri_pressure: Vec<[f64; 3]>,
    pub(crate) bar_partial: Vec<[f64; 2]>,
    pub(crate) node_partial: Vec<[f64; 4]>,
    /// Per-triangle bulk-viscosity coefficient `b1·ρ·c_d·L_e` (Pa·s) of the current step.
    pub(crate) viscosity: Vec<f64>,
    pub(crate) b1: f64,
    /// Nodal masses of the current step (scaled physical, or fictitious).
    pub(crate) mass: Vec<f64>,
    /// Per-node flags: bits 0–2 constrained axes, bit 3 on a plane, bit 4 tied to a body.
    pub(crate) mask: Vec<u8>,
    /// Nodes with any of the mask bits 0–3 set.
    pub(crate) masked: Vec<u32>,
    pub(crate) resid: Vec<[f64; 3]>,
    pub(crate) v_old: Vec<[f64; 3]>,
    pub(crate) rows: Vec<[f64; 3]>,
    pub(crate) gersh: Vec<f64>,
    pub(crate) stress_tmp: Vec<Voigt>,
    pub(crate) axial_tmp: Vec<f64>,
    pub(crate) prev_state: Vec<FilmState>,
    /// Wall time spent in [`assembly::internal_forces`] since the start of the step.
    pub(crate) element_time: std::time::Duration,
}

impl Workspace {
    fn new(model: &Model) -> Self {
        let n = model.n_nodes();
        let ch = assembly::ELEMENT_CHUNK;
        Workspace {
            tri_partial: vec![[0.0; 2]; model.n_triangles().div_ceil(ch)],
            tri_pressure: vec![[0.0; 3]; model.n_triangles()],
            bar_partial: vec![[0.0; 2]; model.n_bars().div_ceil(ch)],
            node_partial: vec![[0.0; 4]; n.div_ceil(assembly::NODE_CHUNK)],
            viscosity: vec![0.0; model.n_triangles()],
            b1: 0.0,
            mass: model.node_mass.clone(),
            mask: vec![0; n],
            masked: Vec::new(),
            resid: vec![[0.0; 3]; n],
            v_old: vec![[0.0; 3]; n],
            rows: vec![[0.0; 3]; n],
            gersh: vec![0.0; n],
            stress_tmp: vec![[0.0; 3]; model.n_triangles()],
            axial_tmp: vec![0.0; model.n_bars()],
            prev_state: vec![FilmState::Taut; model.n_triangles()],
            element_time: std::time::Duration::ZERO,
        }
    }
}

/// A model with its state, constraints and loads.
pub struct Simulation {
    /// The static model.
    pub model: Model,
    /// The evolving state.
    pub state: State,
    /// Constraints (change them between steps).
    pub constraints: Constraints,
    /// External loads.
    pub loads: Vec<LoadEntry>,
    /// Results of the last force evaluation.
    pub fields: Fields,
    /// Energies after the last step.
    pub energies: Energies,
    pub(crate) ws: Workspace,
    pub(crate) steps_run: usize,
    /// Self-contact of the film ([`Simulation::enable_contact`]); `None` = no contact.
    pub contact: Option<contact_stage::ContactStage>,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("nodes", &self.model.n_nodes())
            .field("triangles", &self.model.n_triangles())
            .field("bars", &self.model.n_bars())
            .field("time", &self.state.time)
            .field("loads", &self.loads)
            .finish()
    }
}

impl Simulation {
    /// A simulation at the model's initial state, unconstrained, without loads.
    pub fn new(model: Model) -> Self {
        let state = State::new(&model);
        let constraints = Constraints::new(&model);
        let fields = Fields::new(&model);
        let ws = Workspace::new(&model);
        Simulation {
            model,
            state,
            constraints,
            loads: Vec::new(),
            fields,
            energies: Energies::default(),
            ws,
            steps_run: 0,
            contact: None,
        }
    }

    /// Attach a load; returns its index in `loads` (switch it with `loads[i].active`).
    pub fn add_load(&mut self, load: Box<dyn ExternalLoad>, amplitude: Amplitude) -> usize {
        self.loads.push(LoadEntry {
            load,
            amplitude,
            active: true,
        });
        self.loads.len() - 1
    }

    /// Run one step; see [`Step`]. A quasi-static step that misses its tolerance returns
    /// [`crate::CoreError::NotConverged`] (the state stays where the relaxation stopped); an
    /// interrupted one returns [`crate::CoreError::Interrupted`].
    ///
    /// The step's loop runs on a thread of the current rayon pool (`rayon::scope`; in place
    /// when the caller already is one, e.g. inside `ThreadPool::install`). Called from any
    /// other thread, each of an iteration's parallel passes would be handed to the pool and
    /// waited for (a wake-up and a sleep per pass, and rayon's injector queue allocates a
    /// block every 63 passes); from a pool thread the passes are split on that thread's own
    /// deque, which it works on too, and after the first iterations have sized the
    /// workspace the loop does not allocate (`tests/step_allocations.rs`). The bits are the
    /// same either way: the passes' chunks and reduction order do not depend on the thread.
    pub fn run_step(&mut self, step: &Step, observer: &mut dyn Observer) -> Result<StepReport> {
        rayon::scope(|_| self.run_step_here(step, observer))
    }

    fn run_step_here(&mut self, step: &Step, observer: &mut dyn Observer) -> Result<StepReport> {
        self.constraints.validate(&self.model)?;
        if step.begin_increment {
            self.state.begin_increment(&self.model);
        }
        if step.start_at_rest {
            self.state.stop();
        }
        let index = self.steps_run;
        self.steps_run += 1;
        match &step.method {
            Method::Explicit(s) => explicit::run(self, step, s, observer, index),
            Method::QuasiStatic(s) => relax::run(self, step, s, observer, index),
        }
    }

    /// Evaluate forces, stresses and energies at the current state without moving (no
    /// viscosity); fills [`Simulation::fields`].
    pub fn evaluate(&mut self) -> Energies {
        let mut body = std::mem::take(&mut self.fields.body_load);
        let (sums, _) = assembly::forces(
            &self.model,
            &self.state,
            &mut self.loads,
            &mut self.fields,
            &mut self.ws,
            false,
            &mut body,
        );
        self.fields.body_load = body;
        self.energies.strain_film = sums.film;
        self.energies.strain_bar = sums.bar;
        self.energies.load_potential = self.load_potential();
        self.energies
    }

    /// Sends the current state to `obs` as one frame of step `step_index` (`step_name`) at
    /// `iteration`, with the film and bar strain energies of the last force evaluation: the
    /// frames of a relaxation, and the one frame a procedure records of the state it starts
    /// from (a relaxation records none at its iteration 0).
    pub fn send_frame(
        &self,
        obs: &mut dyn Observer,
        step_index: usize,
        step_name: &str,
        iteration: u64,
        progress: f64,
        residual: Option<f64>,
    ) {
        let mut energies = self.energies;
        energies.strain_film = self.fields.tri.iter().map(|o| o.energy).sum();
        energies.strain_bar = self.fields.bar.iter().map(|o| o.energy).sum();
        obs.on_frame(&crate::observer::Frame {
            step_index,
            step_name,
            iteration,
            time: self.state.time,
            progress,
            model: &self.model,
            state: &self.state,
            fields: &self.fields,
            energies: &energies,
            residual,
            contact_force: self.contact.as_ref().and_then(|c| c.last_forces()),
        });
    }

    /// Sum of the potentials of the conservative active loads at the current state.
    pub fn load_potential(&self) -> f64 {
        let mut p = 0.0;
        for e in &self.loads {
            if e.active {
                let ctx = crate::external::LoadContext {
                    model: &self.model,
                    time: self.state.time,
                    factor: e.amplitude.value(self.state.time),
                    bodies: &self.state.bodies,
                };
                p += e.load.potential(&ctx, &self.state.x).unwrap_or(0.0);
            }
        }
        p
    }

    /// Stress measures of every film triangle at the last force evaluation.
    pub fn element_stresses(&self) -> Vec<ElementStress> {
        (0..self.model.n_triangles())
            .map(|e| {
                let o = &self.fields.tri[e];
                element_stress(&self.model, &self.state.x, e, o.stress, o.state, o.angle())
            })
            .collect()
    }

    /// Resultant internal force on a set of nodes (e.g. the shear force on a loaded edge: the
    /// force the film exerts back on the edge is minus this), N.
    pub fn internal_resultant(&self, nodes: &[u32]) -> [f64; 3] {
        let mut s = [0.0; 3];
        for &a in nodes {
            for k in 0..3 {
                s[k] += self.fields.f_int[a as usize][k];
            }
        }
        s
    }

    /// Number of film triangles in each state `[taut, wrinkled, slack]`.
    pub fn state_counts(&self) -> [usize; 3] {
        let mut c = [0; 3];
        for o in &self.fields.tri {
            c[o.state as usize] += 1;
        }
        c
    }

    /// Workspace flags (used by the method implementations).
    pub(crate) fn compile_masks(&mut self) {
        let model = &self.model;
        let ws = &mut self.ws;
        let m = self.constraints.dof_mask(model);
        ws.mask.copy_from_slice(&m);
        ws.masked.clear();
        for (a, f) in ws.mask.iter_mut().enumerate() {
            if *f != 0 {
                ws.masked.push(a as u32);
            }
            if model.node_body[a] != NO_BODY {
                *f |= 16;
            }
        }
    }
}
