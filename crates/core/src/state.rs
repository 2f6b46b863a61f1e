//! What changes during a run: positions, velocities, per-element strain histories, time and the
//! rigid-body states. The static data is in [`crate::Model`].

use crate::element::film::green_strain;
use crate::materials::{MAX_INCREMENTS, StrainHistory};
use crate::model::Model;
use crate::rigid::BodyState;

/// The evolving state of a model.
#[derive(Clone, Debug)]
pub struct State {
    /// Analysis time, s (the time the material laws and amplitudes see).
    pub time: f64,
    /// Current positions, m.
    pub x: Vec<[f64; 3]>,
    /// Velocities (half-step velocities inside the explicit loop), m/s.
    pub v: Vec<[f64; 3]>,
    /// Per-triangle pseudoelastic increment history.
    pub history: Vec<StrainHistory>,
    /// Rigid-body states, one per [`Model::bodies`].
    pub bodies: Vec<BodyState>,
    /// True when `v` holds the half-step velocities `v_{n−½}` of an explicit run (set by an
    /// explicit step); false when `v` is a velocity at the current time (a new state, after
    /// [`State::stop`] or a quasi-static step, or set by the user), in which case the next
    /// explicit step starts with the half step `v_{½} = v_0 + ½Δt·a_0`.
    pub velocity_half_step: bool,
}

impl State {
    /// The initial state: at rest at the model's initial positions, time 0, no history.
    pub fn new(model: &Model) -> Self {
        State {
            time: 0.0,
            x: model.x0.clone(),
            v: vec![[0.0; 3]; model.n_nodes()],
            history: vec![StrainHistory::default(); model.n_triangles()],
            bodies: model
                .bodies
                .iter()
                .map(|b| BodyState::at_rest(b.reference))
                .collect(),
            velocity_half_step: false,
        }
    }

    /// Zero all velocities (nodes and bodies) — "restart from the current geometry at rest".
    pub fn stop(&mut self) {
        self.v.iter_mut().for_each(|v| *v = [0.0; 3]);
        self.velocity_half_step = false;
        for b in &mut self.bodies {
            b.velocity = [0.0; 3];
            b.angular_velocity = [0.0; 3];
        }
    }

    /// Start a new pseudoelastic strain increment in every film triangle at the current time
    /// (PHYSICS.md §4.5): record `t_{i−1} = time` and the current total strain. The first call on
    /// a fresh history also records the implicit increment that started at `t = 0` from zero
    /// strain. Returns false (and changes nothing) if some triangle already holds
    /// [`MAX_INCREMENTS`] increments.
    pub fn begin_increment(&mut self, model: &Model) -> bool {
        if self
            .history
            .iter()
            .any(|h| h.count as usize >= MAX_INCREMENTS - usize::from(h.count == 0))
        {
            return false;
        }
        let t = self.time;
        for (e, h) in self.history.iter_mut().enumerate() {
            if h.count == 0 {
                h.start_time[0] = 0.0;
                h.start_strain[0] = [0.0; 3];
                h.count = 1;
            }
            let strain = green_strain(model, &self.x, e);
            let k = h.count as usize;
            h.start_time[k] = t;
            h.start_strain[k] = strain;
            h.count += 1;
        }
        true
    }
}
