//! Axis ticks at "nice" values and their labels.

/// Tick values covering `[lo, hi]`: multiples of a step `{1, 2, 2.5, 5}·10^k` chosen so there
/// are about `target` ticks (the classic "nice numbers" rule).
pub fn ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return (vec![lo], 1.0);
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step - 1e-9).ceil();
    let last = (hi / step + 1e-9).floor();
    let v = (first as i64..=last as i64)
        .map(|i| {
            let t = i as f64 * step;
            if t.abs() < step * 1e-9 { 0.0 } else { t }
        })
        .collect();
    (v, step)
}

/// Expands `[lo, hi]` outwards to the nice step, and gives a degenerate range some width.
pub fn nice_limits(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = if !(lo.is_finite() && hi.is_finite()) {
        (0.0, 1.0)
    } else if hi <= lo {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - pad, hi + pad)
    } else {
        (lo, hi)
    };
    let (_, step) = ticks(lo, hi, 5);
    ((lo / step).floor() * step, (hi / step).ceil() * step)
}

/// A label for tick `v` on an axis with tick spacing `step`: fixed-point with as many
/// decimals as the step needs when magnitudes are moderate, otherwise `m.me±k` notation.
pub fn label(v: f64, step: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let big = v.abs().max(step.abs());
    if (1e-3..1e5).contains(&big) {
        let decimals = (-(step.abs().log10()).floor()).max(0.0) as usize;
        // 2.5-type steps need one more decimal
        let decimals = if ((step / 10f64.powi(-(decimals as i32))) * 2.0).round() % 2.0 != 0.0 {
            decimals + 1
        } else {
            decimals
        };
        format!("{v:.decimals$}")
    } else {
        let e = v.abs().log10().floor() as i32;
        let m = v / 10f64.powi(e);
        let s = format!("{m:.2}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        format!("{s}e{e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice_and_cover_the_range() {
        let (t, s) = ticks(0.0, 360.0, 6);
        assert_eq!(s, 100.0);
        assert_eq!(t, vec![0.0, 100.0, 200.0, 300.0]);
        let (t, s) = ticks(-1.0, 1.0, 4);
        assert_eq!(s, 0.5);
        assert_eq!(t, vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
        assert_eq!(label(0.5, 0.5), "0.5");
        assert_eq!(label(0.25, 0.25), "0.25");
        assert_eq!(label(2.0e7, 1e7), "2e7");
        assert_eq!(label(2.5e7, 5e6), "2.5e7");
        assert_eq!(label(120.0, 20.0), "120");
        assert_eq!(nice_limits(0.03, 0.97), (0.0, 1.0));
    }
}
