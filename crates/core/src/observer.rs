//! Observers: what the solver calls while it runs (progress bars, recorders, Ctrl-C checks).
//!
//! The solver calls `on_step_start`, then `on_frame` at the step's frame interval (and once at
//! the end of the step), then `on_step_end`; it polls `should_stop` every few iterations and, if
//! it returns true, ends the step with [`crate::CoreError::Interrupted`] after calling
//! `on_step_end` with `report.interrupted = true`, so recorders can finalise valid files.

use crate::model::Model;
use crate::solver::{Energies, Fields, StepReport};
use crate::state::State;

/// Announced when a step starts.
#[derive(Clone, Copy, Debug)]
pub struct StepInfo<'a> {
    /// Index of the step in its simulation (0-based, counts every `run_step`).
    pub index: usize,
    /// Step name.
    pub name: &'a str,
    /// "explicit" or "quasi-static".
    pub method: &'static str,
    /// Analysis time at the start, s.
    pub t_start: f64,
    /// Analysis time at the end, s.
    pub t_end: f64,
    /// Expected iterations (explicit: the number of time steps; quasi-static: the iteration cap).
    pub expected_iterations: u64,
}

/// A snapshot handed to observers.
#[derive(Clone, Copy)]
pub struct Frame<'a> {
    /// Step index.
    pub step_index: usize,
    /// Step name.
    pub step_name: &'a str,
    /// Iteration (explicit time step or relaxation iteration) within the step.
    pub iteration: u64,
    /// Analysis time, s.
    pub time: f64,
    /// Progress through the step in [0, 1] (time fraction, or load increment fraction).
    pub progress: f64,
    /// The model.
    pub model: &'a Model,
    /// The state.
    pub state: &'a State,
    /// Per-element results and nodal forces of the last force evaluation.
    pub fields: &'a Fields,
    /// Energies.
    pub energies: &'a Energies,
    /// Relative out-of-balance force (quasi-static only).
    pub residual: Option<f64>,
    /// Self-contact force on each node at the last force evaluation, N (already part of
    /// `fields.f_ext`); `None` when self-contact is not enabled or is off in this step.
    pub contact_force: Option<&'a [[f64; 3]]>,
}

impl std::fmt::Debug for Frame<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Frame")
            .field("step", &self.step_name)
            .field("iteration", &self.iteration)
            .field("time", &self.time)
            .finish()
    }
}

/// Called by the solver while it runs. Every method has a do-nothing default. `Send`, because
/// a step runs on a thread of the rayon pool ([`crate::Simulation::run_step`]).
pub trait Observer: Send {
    /// A step starts.
    fn on_step_start(&mut self, _info: &StepInfo<'_>) {}
    /// A frame (at the step's frame interval, and at the end of the step).
    fn on_frame(&mut self, _frame: &Frame<'_>) {}
    /// Progress without a full frame (called more often than frames: every ~1% of a step).
    fn on_progress(&mut self, _iteration: u64, _progress: f64, _residual: Option<f64>) {}
    /// A step ended (also when it did not converge or was interrupted).
    fn on_step_end(&mut self, _report: &StepReport) {}
    /// Return true to interrupt the run (Ctrl-C, Python KeyboardInterrupt).
    fn should_stop(&mut self) -> bool {
        false
    }
}

/// An observer that does nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoObserver;
impl Observer for NoObserver {}

/// Several observers called in order.
#[derive(Default)]
pub struct Observers<'a>(pub Vec<&'a mut dyn Observer>);

impl std::fmt::Debug for Observers<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Observers({})", self.0.len())
    }
}

impl Observer for Observers<'_> {
    fn on_step_start(&mut self, info: &StepInfo<'_>) {
        self.0.iter_mut().for_each(|o| o.on_step_start(info));
    }
    fn on_frame(&mut self, frame: &Frame<'_>) {
        self.0.iter_mut().for_each(|o| o.on_frame(frame));
    }
    fn on_progress(&mut self, iteration: u64, progress: f64, residual: Option<f64>) {
        self.0
            .iter_mut()
            .for_each(|o| o.on_progress(iteration, progress, residual));
    }
    fn on_step_end(&mut self, report: &StepReport) {
        self.0.iter_mut().for_each(|o| o.on_step_end(report));
    }
    /// Asks every observer, without stopping at the first that says yes (`any` would): each
    /// may have a stop request of its own to take note of.
    #[allow(clippy::unnecessary_fold)]
    fn should_stop(&mut self) -> bool {
        self.0
            .iter_mut()
            .fold(false, |acc, o| o.should_stop() || acc)
    }
}
