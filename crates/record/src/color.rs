//! Colour maps: a continuous map for scalar fields and a discrete palette for wrinkle states.

use crate::mesh::wrinkle_state;

/// Linear RGB in `[0, 1]`.
pub type Rgb = [f64; 3];

/// Anchors of the perceptually uniform "viridis" map (matplotlib), sampled at
/// `0, 1/8, …, 7/8, 15/16, 1`; values between anchors are interpolated linearly, which stays
/// within a few 1/255 of the full 256-entry table.
const VIRIDIS: [(f64, Rgb); 10] = [
    (0.0, [0.267004, 0.004874, 0.329415]),
    (0.125, [0.282623, 0.140926, 0.457517]),
    (0.25, [0.253935, 0.265254, 0.529983]),
    (0.375, [0.206756, 0.371758, 0.553117]),
    (0.5, [0.163625, 0.471133, 0.558148]),
    (0.625, [0.127568, 0.566949, 0.550556]),
    (0.75, [0.134692, 0.658636, 0.517649]),
    (0.875, [0.477504, 0.821444, 0.318195]),
    (0.9375, [0.741388, 0.873449, 0.149561]),
    (1.0, [0.993248, 0.906157, 0.143936]),
];

/// Colour of a non-finite value (NaN): mid grey, so holes in a field are visible.
pub const NAN_COLOR: Rgb = [0.5, 0.5, 0.5];

/// Viridis colour of `u ∈ [0, 1]` (clamped); NaN gives [`NAN_COLOR`].
pub fn viridis(u: f64) -> Rgb {
    if !u.is_finite() {
        return NAN_COLOR;
    }
    let u = u.clamp(0.0, 1.0);
    let mut i = 0;
    while i + 2 < VIRIDIS.len() && u > VIRIDIS[i + 1].0 {
        i += 1;
    }
    let (u0, c0) = VIRIDIS[i];
    let (u1, c1) = VIRIDIS[i + 1];
    let w = (u - u0) / (u1 - u0);
    [
        c0[0] + w * (c1[0] - c0[0]),
        c0[1] + w * (c1[1] - c0[1]),
        c0[2] + w * (c1[2] - c0[2]),
    ]
}

/// Maps `v` over `[min, max]` to viridis; a degenerate range maps everything to the middle.
pub fn map_range(v: f64, min: f64, max: f64) -> Rgb {
    let span = max - min;
    if span > 0.0 && span.is_finite() {
        viridis((v - min) / span)
    } else if v.is_finite() {
        viridis(0.5)
    } else {
        NAN_COLOR
    }
}

/// The discrete wrinkle-state palette: taut blue, wrinkled orange, slack red, unknown grey.
pub fn wrinkle_color(state: u8) -> Rgb {
    match state {
        wrinkle_state::TAUT => [0.22, 0.47, 0.85],
        wrinkle_state::WRINKLED => [0.98, 0.62, 0.10],
        wrinkle_state::SLACK => [0.84, 0.15, 0.16],
        _ => NAN_COLOR,
    }
}

/// Names of the wrinkle states, in code order, for legends.
pub const WRINKLE_STATE_NAMES: [&str; 3] = ["taut", "wrinkled", "slack"];

/// `(min, max)` of the finite values of a slice, or `None` if there are none.
pub fn finite_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let mut r: Option<(f64, f64)> = None;
    for v in values.into_iter().filter(|v| v.is_finite()) {
        r = Some(match r {
            None => (v, v),
            Some((a, b)) => (a.min(v), b.max(v)),
        });
    }
    r
}

/// The values between which the fractions `lower` and `upper` (0 ≤ lower ≤ upper ≤ 1) of the
/// total weight lie: with the finite values sorted and `W(v)` the weight of the values up to
/// `v`, the first value whose `W` reaches `lower·W_total` and the first whose `W` reaches
/// `upper·W_total`. Pairs whose value is not finite, or whose weight is not finite and
/// positive, are left out; `None` if none is left. `scratch` holds the sorted pairs (reused,
/// so a caller drawing many frames allocates once).
///
/// Why weights: a colour range spanning the whole of a balloon's stress field is set by the
/// sliver triangles at the fittings (on nasa-b1 at 12×2, over 5% of the triangles by count
/// carry 1–7 MPa against 0.1–0.4 MPa over the rest of the hull), so min–max or a count
/// quantile paints the hull one colour. Weighted by area, the slivers' share is small and the
/// 1–99% range spans the film (0.12–0.41 MPa there).
pub fn weighted_quantile_range(
    values: &[f64],
    weights: &[f64],
    lower: f64,
    upper: f64,
    scratch: &mut Vec<(f64, f64)>,
) -> Option<(f64, f64)> {
    scratch.clear();
    scratch.extend(
        values
            .iter()
            .zip(weights)
            .filter(|(v, w)| v.is_finite() && w.is_finite() && **w > 0.0)
            .map(|(&v, &w)| (v, w)),
    );
    if scratch.is_empty() {
        return None;
    }
    scratch.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = scratch.iter().map(|p| p.1).sum();
    let at = |q: f64| {
        let target = q.clamp(0.0, 1.0) * total;
        let mut run = 0.0;
        for &(v, w) in scratch.iter() {
            run += w;
            if run >= target {
                return v;
            }
        }
        scratch[scratch.len() - 1].0
    };
    Some((at(lower), at(upper)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weighted_quantiles_leave_out_light_outliers_and_bad_pairs() {
        let mut scratch = Vec::new();
        // 100 equal weights on 1..=100: the 1% and 99% points are 1 and 99.
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        let w = vec![1.0; 100];
        assert_eq!(
            weighted_quantile_range(&v, &w, 0.01, 0.99, &mut scratch),
            Some((1.0, 99.0))
        );
        // Ten huge values of a hundredth of the weight each (0.1% in all) fall outside 1–99%;
        // by count they are 9% of the values and would set the top of the range.
        let mut v2 = v.clone();
        let mut w2 = w.clone();
        v2.extend([1e6; 10]);
        w2.extend([0.01; 10]);
        // Of the total 100.1 the 1% point (1.001) is reached at 2 and the 99% point (99.099)
        // at 100.
        let (lo, hi) = weighted_quantile_range(&v2, &w2, 0.01, 0.99, &mut scratch).unwrap();
        assert_eq!((lo, hi), (2.0, 100.0));
        // The whole range, and NaN values / zero, negative or NaN weights left out.
        let v3 = [3.0, f64::NAN, -2.0, 7.0, 100.0, 50.0];
        let w3 = [1.0, 1.0, 1.0, 1.0, 0.0, -1.0];
        assert_eq!(
            weighted_quantile_range(&v3, &w3, 0.0, 1.0, &mut scratch),
            Some((-2.0, 7.0))
        );
        assert_eq!(
            weighted_quantile_range(&[f64::NAN], &[1.0], 0.0, 1.0, &mut scratch),
            None
        );
    }

    #[test]
    fn viridis_hits_its_anchors_and_clamps() {
        assert_eq!(viridis(0.0), VIRIDIS[0].1);
        assert_eq!(viridis(1.0), VIRIDIS[9].1);
        assert_eq!(viridis(-5.0), VIRIDIS[0].1);
        assert_eq!(viridis(0.5), VIRIDIS[4].1);
        assert_eq!(viridis(f64::NAN), NAN_COLOR);
    }
}
