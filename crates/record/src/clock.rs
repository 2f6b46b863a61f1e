//! Log times: simulation time (or step index) mapped to monotonic MCAP nanoseconds.

/// How a sample's `(time, step)` becomes the MCAP log time (nanoseconds).
///
/// Both variants are made monotonic: when the caller's clock goes backwards (a procedure
/// starting its next step at `t = 0`, a relaxation restarting its iteration counter) an
/// offset is added so the new sample gets the last log time and the series continues from
/// there. Log times therefore never decrease, and playback in Foxglove shows the steps of
/// a procedure one after another.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LogClock {
    /// `log_ns = round(time · ns_per_second)`. Default `ns_per_second = 1e9`: one simulated
    /// second plays as one second. Use a larger value to slow down very short transients
    /// (e.g. `1e12` plays 1 ms as 1 s).
    SimTime { ns_per_second: f64 },
    /// `log_ns = step · ns_per_step`, for quasi-static relaxations whose time is fictitious.
    /// `ns_per_step = 1_000_000` plays 1000 iterations per second.
    Step { ns_per_step: u64 },
}

impl Default for LogClock {
    fn default() -> Self {
        LogClock::SimTime { ns_per_second: 1e9 }
    }
}

/// The stateful monotonic mapping of a [`LogClock`].
#[derive(Debug, Clone)]
pub(crate) struct MonotonicClock {
    kind: LogClock,
    offset: u64,
    last: u64,
}

impl MonotonicClock {
    pub(crate) fn new(kind: LogClock) -> Self {
        Self {
            kind,
            offset: 0,
            last: 0,
        }
    }

    /// Raw (unshifted) nanoseconds of a sample; negative or non-finite times map to 0.
    fn raw(&self, time: f64, step: u64) -> u64 {
        match self.kind {
            LogClock::SimTime { ns_per_second } => {
                let ns = time * ns_per_second;
                if ns.is_finite() && ns > 0.0 {
                    ns.round().min(u64::MAX as f64 / 2.0) as u64
                } else {
                    0
                }
            }
            LogClock::Step { ns_per_step } => step.saturating_mul(ns_per_step),
        }
    }

    /// The log time of a sample: `raw + offset`, with `offset` raised when needed so the
    /// result is never below the previous one.
    pub(crate) fn log_time(&mut self, time: f64, step: u64) -> u64 {
        let raw = self.raw(time, step);
        let mut t = raw.saturating_add(self.offset);
        if t < self.last {
            self.offset += self.last - t;
            t = self.last;
        }
        self.last = t;
        t
    }

    /// The same shifted time in seconds (for PVD timesteps).
    pub(crate) fn seconds(&mut self, time: f64, step: u64) -> f64 {
        let ns = self.log_time(time, step);
        match self.kind {
            LogClock::SimTime { ns_per_second } => ns as f64 / ns_per_second,
            LogClock::Step { ns_per_step } => ns as f64 / ns_per_step.max(1) as f64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sim_time_maps_to_nanoseconds_and_never_decreases_across_a_reset() {
        let mut c = MonotonicClock::new(LogClock::default());
        assert_eq!(c.log_time(0.5, 0), 500_000_000);
        assert_eq!(c.log_time(1.0, 1), 1_000_000_000);
        // the next procedure step restarts at t = 0: it continues from the last time
        assert_eq!(c.log_time(0.0, 0), 1_000_000_000);
        assert_eq!(c.log_time(0.25, 1), 1_250_000_000);
    }

    #[test]
    fn step_clock_uses_step_index() {
        let mut c = MonotonicClock::new(LogClock::Step { ns_per_step: 1000 });
        assert_eq!(c.log_time(99.0, 7), 7000);
        assert_eq!(c.log_time(0.0, 2), 7000);
        assert_eq!(c.log_time(0.0, 3), 8000);
    }
}
