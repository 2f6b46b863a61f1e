//! A progress bar (indicatif) as a solver [`Observer`], and the Ctrl-C flag it polls.
//!
//! The bar shows the step name, its progress (time fraction for explicit steps, load-increment
//! fraction for quasi-static ones) and the current relative residual; it draws to stderr and
//! hides itself when stderr is not a terminal. Ctrl-C (SIGINT), SIGTERM and SIGHUP set a flag
//! (ctrlc's `termination` feature: a scheduler's or `timeout`'s stop is an interruption too);
//! `should_stop` returns it, so the solver ends the step and the recorders finalise their files
//! as "incomplete".

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use cleft_core::observer::{Observer, StepInfo};
use cleft_core::solver::StepReport;
use indicatif::{ProgressBar, ProgressStyle};

/// The process-wide interrupt flag (SIGINT, SIGTERM, SIGHUP; installed once).
pub fn interrupt_flag() -> Arc<AtomicBool> {
    static FLAG: std::sync::OnceLock<Arc<AtomicBool>> = std::sync::OnceLock::new();
    FLAG.get_or_init(|| {
        let f = Arc::new(AtomicBool::new(false));
        let g = f.clone();
        // if a handler is already installed (tests), keep going without one
        let _ = ctrlc::set_handler(move || g.store(true, Ordering::SeqCst));
        f
    })
    .clone()
}

/// Progress bar observer.
pub struct Progress {
    bar: ProgressBar,
    stop: Arc<AtomicBool>,
}

impl std::fmt::Debug for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Progress")
    }
}

impl Progress {
    /// A bar on stderr (hidden when `quiet`).
    pub fn new(quiet: bool) -> Self {
        let bar = if quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(1000)
        };
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} {prefix:>14} [{bar:30}] {percent:>3}% {msg} ({elapsed})",
            )
            .expect("valid template")
            .progress_chars("=> "),
        );
        Progress {
            bar,
            stop: interrupt_flag(),
        }
    }

    /// Remove the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Observer for Progress {
    fn on_step_start(&mut self, info: &StepInfo<'_>) {
        self.bar.set_prefix(info.name.to_string());
        self.bar.set_position(0);
        self.bar.set_message(info.method.to_string());
    }
    fn on_progress(&mut self, iteration: u64, progress: f64, residual: Option<f64>) {
        self.bar
            .set_position((progress.clamp(0.0, 1.0) * 1000.0) as u64);
        match residual {
            Some(r) => self
                .bar
                .set_message(format!("it {iteration} residual {r:.2e}")),
            None => self.bar.set_message(format!("step {iteration}")),
        }
    }
    fn on_step_end(&mut self, report: &StepReport) {
        self.bar.set_position(1000);
        self.bar.println(format!(
            "  {:<14} {:>12} {:>8} iterations  {:.2} s{}",
            report.name,
            report.method,
            report.iterations,
            report.wall_s,
            report
                .residual
                .map(|r| format!("  residual {r:.2e}"))
                .unwrap_or_default()
        ));
    }
    fn should_stop(&mut self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}
