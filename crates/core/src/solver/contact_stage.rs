//! Self-contact of the film as part of the solver's force stage (PHYSICS.md §8, issue 5).
//!
//! ```text
//! sim.enable_contact(gap, ContactOptions::default())?;          // once, on the film triangles
//! sim.run_step(&Step::quasi_static("press", 1.0, relax), obs)?;  // contact on (the default)
//! sim.run_step(&step.with_contact(false), obs)?;                 // this step without contact
//! let c = report.contact.unwrap();                               // pairs, penetration, time
//! ```
//!
//! What the solver does with it:
//! - **Forces.** Every force evaluation of a step with `Step::contact == true` adds the penalty
//!   forces of [`crate::contact::SelfContact`] to `fields.f_ext` after the loads. They are not
//!   applied loads: the relaxation's reference norm (applied loads + reactions) excludes them,
//!   so contact cannot make a residual look small.
//! - **Stiffness.** The default `Stiffness::MassScaled` rule `k = factor·m/Δt²` gets the masses
//!   the method integrates with: the fictitious relaxation masses with `Δt = 1` in a
//!   quasi-static step (those at the start of each increment, kept through it: the penalty is
//!   part of the potential being minimised; later masses include the pairs' stiffness and are
//!   kept above a floor, `relax.rs`), the (scaled)
//!   physical masses and the explicit `Δt` in an explicit step. Nodes without mass (tied to a
//!   rigid body, fully constrained) are given the largest mass of the model, so they never
//!   limit the stiffness of a pair (`k` takes the smallest nodal value).
//! - **Energy.** `Energies::contact` is the penalty energy `Σ ½k(g−d)²` at the end of the step
//!   (it is part of the total potential `strain + load_potential + contact`). In an explicit
//!   step the contact forces are in `f_ext`, so their work is in `external_work` and the
//!   balance stays `kinetic + strain + viscous − external_work`.
//! - **Statistics.** `StepReport::contact` ([`ContactReport`]): evaluations, active pairs
//!   (last and largest), deepest penetration over the step, list builds, time spent.

use std::time::Duration;

use serde::Serialize;

use crate::contact::{ContactError, ContactOptions, ContactStats, SelfContact};
use crate::error::{CoreError, Result};
use crate::model::Model;
use crate::solver::Simulation;

/// Contact statistics of one step (in [`crate::StepReport::contact`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ContactReport {
    /// Contact was on in this step (`Step::contact`).
    pub on: bool,
    /// Contact evaluations (one per force evaluation).
    pub evaluations: u64,
    /// Active (force-carrying) pairs at the last evaluation.
    pub active_pairs: usize,
    /// Largest number of active pairs at any evaluation of the step.
    pub max_active_pairs: usize,
    /// Deepest penetration of the gap `max (gap − d)` over the step, m (> gap: through a face).
    pub max_penetration: f64,
    /// Penalty energy at the last evaluation, J.
    pub energy: f64,
    /// Candidate-list builds (broad phase runs) in the step.
    pub list_builds: u64,
    /// Edge–edge list builds alone (an edge became bent between two list builds).
    pub edge_list_builds: u64,
    /// Refreshes of the narrow phase's inner list.
    pub inner_refreshes: u64,
    /// Bend passes (the edges' bend weights taken afresh; frozen in between, see
    /// `cleft_contact::BEND_REFRESH`).
    pub bend_passes: u64,
    /// Largest number of candidate pairs (Verlet list, both kinds) at any evaluation.
    pub max_candidates: usize,
    /// Largest number of them in the narrow phase's inner lists at any evaluation.
    pub max_inner_candidates: usize,
    /// Wall time spent in contact (broad + narrow phase), s.
    pub time_s: f64,
    /// Of which in the skin check and broad phase, s.
    pub broad_s: f64,
}

/// The contact stage of a [`Simulation`] (see the module docs).
pub struct ContactStage {
    contact: SelfContact,
    /// Contact forces of the last evaluation (scratch, one per node).
    forces: Vec<[f64; 3]>,
    /// Masses handed to the stiffness rule (massless nodes replaced).
    masses: Vec<f64>,
    on: bool,
    report: ContactReport,
    time: Duration,
    broad: Duration,
    last: ContactStats,
}

impl std::fmt::Debug for ContactStage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ContactStage")
            .field("contact", &self.contact)
            .field("report", &self.report)
            .finish()
    }
}

/// A contact error as a core error naming the field.
fn core_error(e: ContactError) -> CoreError {
    let value = match &e {
        ContactError::BadGap(g) => *g,
        ContactError::BadOption { value, .. } => *value,
        _ => f64::NAN,
    };
    CoreError::BadParameter {
        field: format!("self-contact: {e}"),
        value,
        reason: "see the self-contact options (crates/contact ContactOptions)",
    }
}

impl ContactStage {
    /// A contact stage on the film triangles of `model` keeping them `gap` (m) apart.
    pub fn new(model: &Model, gap: f64, options: ContactOptions) -> Result<Self> {
        let contact = SelfContact::new(model.n_nodes(), &model.triangles.nodes, gap, options)
            .map_err(core_error)?;
        Ok(ContactStage {
            contact,
            forces: vec![[0.0; 3]; model.n_nodes()],
            masses: vec![0.0; model.n_nodes()],
            on: false,
            report: ContactReport::default(),
            time: Duration::ZERO,
            broad: Duration::ZERO,
            last: ContactStats::default(),
        })
    }

    /// The contact model (masks, options, candidate lists).
    pub fn contact(&self) -> &SelfContact {
        &self.contact
    }

    /// The contact model, mutable (e.g. `set_triangle_active`, `set_options`).
    pub fn contact_mut(&mut self) -> &mut SelfContact {
        &mut self.contact
    }

    /// Statistics of the last evaluation.
    pub fn last_stats(&self) -> &ContactStats {
        &self.last
    }

    /// Contact forces of the last evaluation, N per node (zero when contact was off).
    pub fn forces(&self) -> &[[f64; 3]] {
        &self.forces
    }

    /// Start of a step: on/off, and the masses and time step of the method.
    pub(crate) fn begin_step(&mut self, on: bool, masses: &[f64], dt: f64) -> Result<()> {
        self.on = on;
        self.report = ContactReport {
            on,
            ..ContactReport::default()
        };
        self.time = Duration::ZERO;
        self.broad = Duration::ZERO;
        self.last = ContactStats::default();
        self.forces.iter_mut().for_each(|f| *f = [0.0; 3]);
        self.contact.restart_bend_weights();
        self.set_masses(masses, dt)
    }

    /// New masses (the relaxation recomputes its fictitious masses now and then).
    pub(crate) fn set_masses(&mut self, masses: &[f64], dt: f64) -> Result<()> {
        let m_max = masses
            .iter()
            .copied()
            .filter(|m| m.is_finite())
            .fold(0.0f64, f64::max);
        let fallback = if m_max > 0.0 { m_max } else { 1.0 };
        for (o, &m) in self.masses.iter_mut().zip(masses) {
            *o = if m.is_finite() && m > 0.0 {
                m
            } else {
                fallback
            };
        }
        self.contact
            .set_nodal_masses(&self.masses, dt)
            .map_err(core_error)
    }

    /// Adds the contact stiffness of the pairs active at the last evaluation to the
    /// Gershgorin row sums `rows` (`SelfContact::add_stiffness_rows`; nothing when off).
    pub(crate) fn add_stiffness_rows(&self, rows: &mut [f64]) {
        if self.on {
            self.contact.add_stiffness_rows(rows);
        }
    }

    /// Raises each of `masses` to at least `fraction` × the mass the stiffness was last set
    /// from (nothing when contact is off in this step).
    pub(crate) fn floor_masses(&self, masses: &mut [f64], fraction: f64) {
        if !self.on {
            return;
        }
        for (m, &m0) in masses.iter_mut().zip(&self.masses) {
            *m = m.max(fraction * m0);
        }
    }

    /// Adds the contact forces at `x` to `f_ext` (nothing when contact is off in this step).
    /// A non-finite position is left to the method's divergence check (no force is added).
    pub(crate) fn add_forces(&mut self, x: &[[f64; 3]], f_ext: &mut [[f64; 3]]) {
        if !self.on {
            return;
        }
        self.forces.iter_mut().for_each(|f| *f = [0.0; 3]);
        let Ok(s) = self.contact.compute(x, &mut self.forces) else {
            return;
        };
        for (fe, fc) in f_ext.iter_mut().zip(&self.forces) {
            fe[0] += fc[0];
            fe[1] += fc[1];
            fe[2] += fc[2];
        }
        let r = &mut self.report;
        r.evaluations += 1;
        r.active_pairs = s.active_pairs();
        r.max_active_pairs = r.max_active_pairs.max(s.active_pairs());
        r.max_penetration = r.max_penetration.max(s.max_penetration);
        r.energy = s.energy;
        r.list_builds += s.list_rebuilt as u64;
        r.edge_list_builds += s.edge_list_rebuilt as u64;
        r.inner_refreshes += s.inner_list_rebuilt as u64;
        r.bend_passes += s.bends_refreshed as u64;
        r.max_candidates = r.max_candidates.max(s.candidates);
        r.max_inner_candidates = r.max_inner_candidates.max(s.inner_candidates);
        self.time += s.broad_phase + s.narrow_phase;
        self.broad += s.broad_phase;
        r.time_s = self.time.as_secs_f64();
        r.broad_s = self.broad.as_secs_f64();
        self.last = s;
    }

    /// Contact force on each node at the last evaluation (`None` when off in this step).
    pub(crate) fn last_forces(&self) -> Option<&[[f64; 3]]> {
        self.on.then(|| self.forces())
    }

    /// Penalty energy of the last evaluation (0 when off).
    pub(crate) fn energy(&self) -> f64 {
        if self.on { self.last.energy } else { 0.0 }
    }

    /// The statistics of the step so far.
    pub fn report(&self) -> ContactReport {
        self.report
    }
}

/// Helpers used by the methods.
pub(crate) fn begin_step(sim: &mut Simulation, on: bool, dt: f64) -> Result<()> {
    if let Some(c) = sim.contact.as_mut() {
        c.begin_step(on, &sim.ws.mass, dt)?;
    }
    Ok(())
}

pub(crate) fn report(sim: &Simulation) -> Option<ContactReport> {
    sim.contact.as_ref().map(|c| c.report())
}

impl Simulation {
    /// Switch self-contact of the film on for the coming steps (each step can still turn it
    /// off with `Step::with_contact(false)`): the film triangles are kept `gap` (m) apart.
    /// The gap must be below about half the smallest triangle altitude (else the flat film is
    /// in contact with itself). Replaces an earlier contact stage.
    pub fn enable_contact(&mut self, gap: f64, options: ContactOptions) -> Result<()> {
        self.contact = Some(ContactStage::new(&self.model, gap, options)?);
        Ok(())
    }

    /// Switch self-contact on with a gap per node: `fraction` × the smallest reference
    /// altitude of the node's film triangles (`contact::gaps_from_altitudes`; a pair takes
    /// its gap from its nodes', `SelfContact::set_node_gaps`). Use it on a mesh whose
    /// triangle sizes vary: one gap for all would be set by the smallest triangles (a
    /// balloon's fitting slivers: 1.4 mm on a hull of 20 cm triangles at thesis resolution),
    /// a gap the relaxation's motion and the pressed film get through. `fraction < ½` keeps
    /// the flat film out of contact with itself; 0.2 leaves room for wrinkled distortion.
    pub fn enable_contact_by_altitude(
        &mut self,
        fraction: f64,
        options: ContactOptions,
    ) -> Result<()> {
        let tris = &self.model.triangles;
        let gaps = crate::contact::gaps_from_altitudes(
            self.model.n_nodes(),
            &tris.nodes,
            &tris.height,
            fraction,
        )
        .map_err(core_error)?;
        // Built with a placeholder gap, replaced by the node gaps before any evaluation.
        let mut stage = ContactStage::new(&self.model, 1.0, options)?;
        stage.contact.set_node_gaps(&gaps).map_err(core_error)?;
        self.contact = Some(stage);
        Ok(())
    }

    /// Remove the contact stage.
    pub fn disable_contact(&mut self) {
        self.contact = None;
    }
}
