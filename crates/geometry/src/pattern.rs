//! Lobe patterns: the bulge angle `α(s)` of the circular arc a lobe forms over the chord between
//! two neighbouring tendons (PHYSICS.md §2.2).
//!
//! At a station with tendon radius `R(s)` the chord is `c = 2R(s)·sin(π/n)`; the arc has bulge
//! radius `ρ = c/(2 sin(α/2))` and length (flat gore width) `d = α·ρ`.

use std::f64::consts::PI;

/// Smallest bulge angle used for an arc (rad). A tabulated width equal to the chord would mean a
/// straight lobe with infinite radius; we keep `α ≥ 1e-6` so that `ρ` stays finite (the shape
/// differs from the straight chord by `c·α/8 ≈ 1e-7 c`).
pub const MIN_BULGE_ANGLE: f64 = 1e-6;

/// How the bulge angle varies along the gore.
#[derive(Debug, Clone, PartialEq)]
pub enum LobePattern {
    /// Constant angle (CA): `α(s) = α_eq`.
    ConstantAngle {
        /// Bulge angle (rad).
        alpha_eq: f64,
    },
    /// Constant radius (CR): `ρ(s) = ρ_eq`, so `α(s) = 2·asin(c/(2ρ_eq))`.
    ConstantRadius {
        /// Bulge radius (m).
        rho_eq: f64,
    },
    /// Flat facet: `α = θ = 2π/n`, the lobe follows the smooth surface (`ρ = R(s)`).
    FlatFacet,
    /// CR–CA hybrid with a polar angle floor. Our reading of NASA's "CA+CR hybrid": constant
    /// radius `ρ_eq` over the wide middle of the gore, but since CR lobes flatten towards the
    /// poles (`α → 0` as `c → 0`), the angle is never allowed below `α_floor` there:
    /// `α(s) = max(2·asin(c/(2ρ_eq)), α_floor)`, i.e. `ρ(s) = min(ρ_eq, c/(2 sin(α_floor/2)))`.
    /// With `α_floor` above the CR equatorial angle the pattern is pure CA at `α_floor`.
    Hybrid {
        /// Bulge radius of the CR part (m).
        rho_eq: f64,
        /// Smallest bulge angle (rad), reached near the poles.
        alpha_floor: f64,
    },
    /// Tabulated gore width `d(s)` (what a manufacturer supplies), linearly interpolated in `s`
    /// (arc length along the tendon from the nadir). `α` solves `(α/2)/sin(α/2) = d/c`.
    Tabulated {
        /// Stations `s` (m), strictly increasing.
        s: Vec<f64>,
        /// Flat gore width `d` at each station (m).
        width: Vec<f64>,
    },
}

/// Chord between neighbouring tendons at tendon radius `r`: `c = 2r·sin(π/n)`.
pub fn chord(r: f64, lobes: usize) -> f64 {
    2.0 * r * (PI / lobes as f64).sin()
}

/// Bulge radius of an arc over `chord` with bulge angle `alpha`: `ρ = c/(2 sin(α/2))`.
pub fn bulge_radius(chord: f64, alpha: f64) -> f64 {
    chord / (2.0 * (0.5 * alpha).sin())
}

/// Arc length (flat gore width) of the lobe: `d = α·ρ`.
pub fn arc_width(chord: f64, alpha: f64) -> f64 {
    alpha * bulge_radius(chord, alpha)
}

/// Bulge angle of an arc of length `width` over `chord`: solves `x/sin x = d/c`, `x = α/2`
/// (monotone on `(0, π/2]`, bisection to 1e-15). Returns `None` if `d/c` is outside
/// `[1, π/2)` (shorter than the chord, or a bulge of 180° or more).
pub fn bulge_angle_from_width(chord: f64, width: f64) -> Option<f64> {
    let ratio = width / chord;
    if !(1.0..PI / 2.0).contains(&ratio) {
        return None;
    }
    let (mut lo, mut hi) = (0.0_f64, PI / 2.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let g = if mid == 0.0 { 1.0 } else { mid / mid.sin() };
        if g < ratio {
            lo = mid
        } else {
            hi = mid
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    Some((lo + hi).max(MIN_BULGE_ANGLE))
}

/// Linear interpolation in a table (clamped to its end values).
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if x <= xs[0] {
        return ys[0];
    }
    let last = xs.len() - 1;
    if x >= xs[last] {
        return ys[last];
    }
    let i = xs.partition_point(|&v| v <= x) - 1;
    let t = (x - xs[i]) / (xs[i + 1] - xs[i]);
    ys[i] + t * (ys[i + 1] - ys[i])
}

impl LobePattern {
    /// Bulge angle at station `s` where the chord is `chord`, for `lobes` lobes. `None` when the
    /// pattern cannot make an arc there (CR radius below half the chord, a tabulated width outside
    /// `[c, πc/2)`); design validation reports that with the field's name.
    pub fn bulge_angle(&self, s: f64, chord: f64, lobes: usize) -> Option<f64> {
        let a = match self {
            Self::ConstantAngle { alpha_eq } => *alpha_eq,
            Self::ConstantRadius { rho_eq } => cr_angle(chord, *rho_eq)?,
            Self::FlatFacet => 2.0 * PI / lobes as f64,
            Self::Hybrid {
                rho_eq,
                alpha_floor,
            } => match cr_angle(chord, *rho_eq) {
                Some(a) => a.max(*alpha_floor),
                None => return None,
            },
            Self::Tabulated { s: ss, width } => {
                bulge_angle_from_width(chord, interpolate(ss, width, s))?
            }
        };
        Some(a.max(MIN_BULGE_ANGLE))
    }

    /// Short name for messages and summaries.
    pub fn name(&self) -> &'static str {
        match self {
            Self::ConstantAngle { .. } => "constant-angle",
            Self::ConstantRadius { .. } => "constant-radius",
            Self::FlatFacet => "flat-facet",
            Self::Hybrid { .. } => "hybrid",
            Self::Tabulated { .. } => "tabulated",
        }
    }
}

/// CR angle `2·asin(c/(2ρ))`, `None` when `ρ ≤ c/2` (no arc below 180°).
fn cr_angle(chord: f64, rho: f64) -> Option<f64> {
    let x = chord / (2.0 * rho);
    (x < 1.0 && x > 0.0).then(|| 2.0 * x.asin())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn reference_bulge_radius_at_equator_n200_alpha98_1_r13_64() {
        let c = chord(13.64, 200);
        assert_relative_eq!(
            bulge_radius(c, 98.1f64.to_radians()),
            0.2837,
            max_relative = 2e-3
        );
    }

    #[test]
    fn reference_note_cr_0_284_at_tendon_radius_13_52_is_96_8_degrees() {
        // REFERENCE.md note: with R = 13.52 m, ρ = 0.284 m means α = 96.8°, α = 98.1° means ρ = 0.2812 m.
        let c = chord(13.52, 200);
        let p = LobePattern::ConstantRadius { rho_eq: 0.284 };
        assert!((p.bulge_angle(0.0, c, 200).unwrap().to_degrees() - 96.8).abs() < 0.05);
        assert!((bulge_radius(c, 98.1f64.to_radians()) - 0.2812).abs() < 5e-4);
    }

    #[test]
    fn width_inversion_round_trips() {
        for i in 1..60 {
            let a = i as f64 * 3.0f64.to_radians();
            let back = bulge_angle_from_width(0.4, arc_width(0.4, a)).unwrap();
            assert!((back - a).abs() < 1e-10, "{a} {back}");
        }
        assert!(bulge_angle_from_width(1.0, 0.99).is_none());
        assert!(bulge_angle_from_width(1.0, PI / 2.0).is_none());
    }

    #[test]
    fn flat_facet_radius_is_tendon_radius() {
        let c = chord(7.0, 48);
        let a = LobePattern::FlatFacet.bulge_angle(0.0, c, 48).unwrap();
        assert_relative_eq!(bulge_radius(c, a), 7.0, max_relative = 1e-12);
    }

    #[test]
    fn hybrid_is_cr_in_the_middle_and_floored_at_the_poles() {
        let p = LobePattern::Hybrid {
            rho_eq: 0.284,
            alpha_floor: 60f64.to_radians(),
        };
        let c_eq = chord(13.52, 200);
        let a_eq = p.bulge_angle(0.0, c_eq, 200).unwrap();
        assert_relative_eq!(bulge_radius(c_eq, a_eq), 0.284, max_relative = 1e-12);
        let c_pole = chord(1.0, 200);
        assert_relative_eq!(p.bulge_angle(0.0, c_pole, 200).unwrap(), 60f64.to_radians());
    }
}
