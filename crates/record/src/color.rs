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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_hits_its_anchors_and_clamps() {
        assert_eq!(viridis(0.0), VIRIDIS[0].1);
        assert_eq!(viridis(1.0), VIRIDIS[9].1);
        assert_eq!(viridis(-5.0), VIRIDIS[0].1);
        assert_eq!(viridis(0.5), VIRIDIS[4].1);
        assert_eq!(viridis(f64::NAN), NAN_COLOR);
    }
}
