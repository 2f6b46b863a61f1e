//! The Python side of a run while the solver steps with the GIL released: a core [`Observer`]
//! that re-attaches to the interpreter now and then to call the user's progress callback, and
//! a watching thread that lets Python handle pending signals (Ctrl-C).
//!
//! When it attaches: at every `on_progress` call of the solver (explicit: every ~1% of a step;
//! quasi-static: every 200 relaxation iterations), at every step start and end. Attaching costs
//! a few µs; a progress call comes every ~0.1–10 ms of solver work, so the overhead is well below
//! 1%. Frames are not attached for (they come at the step's frame rate and carry nothing the
//! callback's dict lacks); the last frame's time and energies are remembered for the dict.
//!
//! Where it runs: the solver steps on a thread of the rayon pool (`Simulation::run_step` moves
//! its loop there), so the observer is called from that thread, and so is the callback.
//! Python runs signal handlers on its main thread only (`PyErr_CheckSignals` does nothing
//! elsewhere), so [`PyProgress::detach_watching`] starts the run on a thread of its own and
//! keeps the calling thread, with the GIL released, checking signals every
//! [`SIGNAL_POLL`].
//!
//! Stopping: if the callback raises, or the watching thread's `py.check_signals()` raises
//! (KeyboardInterrupt from Ctrl-C, or any exception of a Python signal handler), the exception
//! is kept and `should_stop` returns true; the solver ends the step with
//! `CoreError::Interrupted` after calling `on_step_end` (so recorders finalise their files as
//! incomplete), and the binding re-raises the kept exception once the run has returned
//! ([`PyProgress::take_error`]).

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use cleft_core::observer::{Frame, Observer, StepInfo};
use cleft_core::solver::StepReport;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// How often the watching thread checks Python's signals while a run goes: a Ctrl-C stops the
/// run within about this much (plus the ≤ 200 iterations to the solver's next progress call).
/// Each check attaches to the interpreter for a few µs.
pub const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// What the callback's dict is built from (plain data, so the adapter is `Send`).
#[derive(Clone, Debug, Default)]
struct Status {
    event: &'static str,
    step: String,
    step_index: usize,
    method: &'static str,
    iteration: u64,
    fraction: f64,
    time: f64,
    t_start: f64,
    t_end: f64,
    residual: Option<f64>,
    strain_energy: Option<f64>,
    kinetic_energy: Option<f64>,
}

/// The progress/interrupt adapter. `callback` may be `None`: signals are still checked.
pub struct PyProgress {
    callback: Option<Py<PyAny>>,
    status: Status,
    error: Option<PyErr>,
    /// Set by the watching thread when a signal handler raised.
    interrupted: Arc<AtomicBool>,
    /// Calls made to the callback (for the result object).
    pub calls: u64,
}

impl PyProgress {
    /// An adapter calling `callback(dict)` (if given).
    pub fn new(callback: Option<Py<PyAny>>) -> Self {
        PyProgress {
            callback,
            status: Status::default(),
            error: None,
            interrupted: Arc::new(AtomicBool::new(false)),
            calls: 0,
        }
    }

    /// Run `f` (a run that steps the solver with this observer) with the GIL released, on a
    /// thread of its own, while the calling thread checks Python's signals every
    /// [`SIGNAL_POLL`]; a signal handler's exception (KeyboardInterrupt) stops the run and is
    /// kept for [`PyProgress::take_error`] unless the callback raised first. Call it from the
    /// thread that should see the signals: Python's main thread, where handlers run.
    pub fn detach_watching<T: Send>(
        &mut self,
        py: Python<'_>,
        f: impl FnOnce(&mut PyProgress) -> T + Send,
    ) -> T {
        let flag = Arc::clone(&self.interrupted);
        let (out, signal) = py.detach(|| {
            let watcher = std::thread::current();
            std::thread::scope(|s| {
                let run = s.spawn(|| {
                    let out = f(self);
                    watcher.unpark();
                    out
                });
                let mut signal = None;
                while !run.is_finished() {
                    std::thread::park_timeout(SIGNAL_POLL);
                    if signal.is_none()
                        && let Err(e) = Python::attach(|py| py.check_signals())
                    {
                        flag.store(true, Ordering::SeqCst);
                        signal = Some(e);
                    }
                }
                let out = run
                    .join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
                (out, signal)
            })
        });
        if self.error.is_none() {
            self.error = signal;
        }
        out
    }

    /// The exception that stopped the run (callback error or KeyboardInterrupt), if any.
    pub fn take_error(&mut self) -> Option<PyErr> {
        self.error.take()
    }

    /// Attach and call the callback with the current status. Keeps the first error.
    fn poll(&mut self, event: &'static str) {
        if self.error.is_some() {
            return;
        }
        self.status.event = event;
        let status = &self.status;
        let callback = self.callback.as_ref();
        let result = Python::attach(|py| -> PyResult<bool> {
            let mut called = false;
            if let Some(cb) = callback {
                let d = PyDict::new(py);
                d.set_item("event", status.event)?;
                d.set_item("step", &status.step)?;
                d.set_item("step_index", status.step_index)?;
                d.set_item("method", status.method)?;
                d.set_item("iteration", status.iteration)?;
                d.set_item("fraction", status.fraction)?;
                d.set_item("time", status.time)?;
                d.set_item("residual", status.residual)?;
                d.set_item("strain_energy", status.strain_energy)?;
                d.set_item("kinetic_energy", status.kinetic_energy)?;
                cb.call1(py, (d,))?;
                called = true;
            }
            Ok(called)
        });
        match result {
            Ok(called) => self.calls += u64::from(called),
            Err(e) => self.error = Some(e),
        }
    }
}

impl Observer for PyProgress {
    fn on_step_start(&mut self, info: &StepInfo<'_>) {
        self.status = Status {
            step: info.name.to_owned(),
            step_index: info.index,
            method: info.method,
            time: info.t_start,
            t_start: info.t_start,
            t_end: info.t_end,
            ..Status::default()
        };
        self.poll("step_start");
    }

    fn on_frame(&mut self, frame: &Frame<'_>) {
        self.status.iteration = frame.iteration;
        self.status.time = frame.time;
        self.status.strain_energy = Some(frame.energies.strain());
        self.status.kinetic_energy = Some(frame.energies.kinetic);
        if frame.residual.is_some() {
            self.status.residual = frame.residual;
        }
    }

    fn on_progress(&mut self, iteration: u64, progress: f64, residual: Option<f64>) {
        let s = &mut self.status;
        s.iteration = iteration;
        s.fraction = progress;
        if residual.is_some() {
            s.residual = residual;
        }
        if s.method == "explicit" {
            // explicit progress is the time fraction of the step
            s.time = s.t_start + progress * (s.t_end - s.t_start);
        }
        self.poll("progress");
    }

    fn on_step_end(&mut self, report: &StepReport) {
        let s = &mut self.status;
        s.iteration = report.iterations;
        s.fraction = if report.interrupted { s.fraction } else { 1.0 };
        s.time = report.t_end;
        s.residual = report.residual.or(s.residual);
        s.strain_energy = Some(report.energies.strain());
        s.kinetic_energy = Some(report.energies.kinetic);
        if !report.interrupted {
            self.poll("step_end");
        }
    }

    fn should_stop(&mut self) -> bool {
        self.error.is_some() || self.interrupted.load(Ordering::SeqCst)
    }
}
