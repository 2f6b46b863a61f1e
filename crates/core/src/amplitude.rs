//! Amplitudes: load or displacement factors as functions of the analysis time.
//!
//! Times are absolute analysis times (`State::time`), so an amplitude means the same thing to an
//! explicit step that integrates through it and to a quasi-static step that evaluates it at its
//! load increments.

/// A scalar factor `A(t)`.
#[derive(Clone, Debug, PartialEq)]
pub enum Amplitude {
    /// `A = a` always.
    Constant(f64),
    /// Smooth step from `a0` at `t0` to `a1` at `t1` (held outside), PROCEDURES.md §0:
    /// `A = a0 + (a1 − a0)·τ³(10 − 15τ + 6τ²)`, `τ = (t − t0)/(t1 − t0)`. Zero velocity and
    /// acceleration at both ends, so an explicit ramp excites no high modes.
    SmoothStep {
        /// Start time, s.
        t0: f64,
        /// End time, s.
        t1: f64,
        /// Value at and before `t0`.
        a0: f64,
        /// Value at and after `t1`.
        a1: f64,
    },
    /// Linear ramp from `a0` at `t0` to `a1` at `t1`, held outside.
    Linear {
        /// Start time, s.
        t0: f64,
        /// End time, s.
        t1: f64,
        /// Value at and before `t0`.
        a0: f64,
        /// Value at and after `t1`.
        a1: f64,
    },
    /// Piecewise linear through `(t, a)` points (times increasing), held constant outside —
    /// e.g. ramp–hold–unload.
    Table(Vec<[f64; 2]>),
}

/// The smooth step `τ³(10 − 15τ + 6τ²)` on `τ ∈ [0, 1]`, clamped outside.
#[inline]
pub fn smooth_step(tau: f64) -> f64 {
    let t = tau.clamp(0.0, 1.0);
    t * t * t * (10.0 + t * (-15.0 + 6.0 * t))
}

impl Amplitude {
    /// The value at analysis time `t`.
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Amplitude::Constant(a) => *a,
            Amplitude::SmoothStep { t0, t1, a0, a1 } => {
                let tau = if t1 > t0 {
                    (t - t0) / (t1 - t0)
                } else if t >= *t1 {
                    1.0
                } else {
                    0.0
                };
                a0 + (a1 - a0) * smooth_step(tau)
            }
            Amplitude::Linear { t0, t1, a0, a1 } => {
                let tau = if t1 > t0 {
                    ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
                } else if t >= *t1 {
                    1.0
                } else {
                    0.0
                };
                a0 + (a1 - a0) * tau
            }
            Amplitude::Table(pts) => table_value(pts, t),
        }
    }
}

fn table_value(pts: &[[f64; 2]], t: f64) -> f64 {
    match pts {
        [] => 0.0,
        [p] => p[1],
        _ => {
            if t <= pts[0][0] {
                return pts[0][1];
            }
            for w in pts.windows(2) {
                let ([ta, aa], [tb, ab]) = (w[0], w[1]);
                if t <= tb {
                    return if tb > ta {
                        aa + (ab - aa) * (t - ta) / (tb - ta)
                    } else {
                        ab
                    };
                }
            }
            pts[pts.len() - 1][1]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_step_ends_and_midpoint() {
        assert_eq!(smooth_step(0.0), 0.0);
        assert_eq!(smooth_step(1.0), 1.0);
        assert!((smooth_step(0.5) - 0.5).abs() < 1e-15);
        // zero slope at the ends: A(h) ≈ 10 h³
        let h = 1e-3;
        assert!((smooth_step(h) - 10.0 * h * h * h).abs() < 1e-10);
    }

    #[test]
    fn table_ramp_hold_unload() {
        let a = Amplitude::Table(vec![[0.0, 0.0], [2.0, 1.0], [5.0, 1.0], [6.0, 0.0]]);
        assert_eq!(a.value(-1.0), 0.0);
        assert_eq!(a.value(1.0), 0.5);
        assert_eq!(a.value(4.0), 1.0);
        assert_eq!(a.value(5.5), 0.5);
        assert_eq!(a.value(9.0), 0.0);
    }
}
