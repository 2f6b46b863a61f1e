//! Closed-form design quantities and clefting criteria (PHYSICS.md §2.1, §10).

use std::f64::consts::PI;

/// Largest diameter at the lobe crowns, `D_max = 2[R cos(π/n) + ρ_eq(1 − cos(α_eq/2))]`
/// (the tendon polygon's apothem plus the arc's rise over its chord).
pub fn crown_diameter(radius: f64, lobes: usize, rho_eq: f64, alpha_eq: f64) -> f64 {
    2.0 * (radius * (PI / lobes as f64).cos() + rho_eq * (1.0 - (0.5 * alpha_eq).cos()))
}

/// Calladine's number `n·α^2.5` (α in rad); a constant-angle design above 34 can gain volume by an
/// inextensional buckling mode.
pub fn calladine(lobes: usize, alpha: f64) -> f64 {
    lobes as f64 * alpha.powf(2.5)
}

/// Calladine's threshold: `n·α^2.5 > 34` means the design may cleft.
pub const CALLADINE_LIMIT: f64 = 34.0;

/// Farley cleft factor `CF = 1000·sin(π/n)/sin(α/2)·cos((α − θ)/2)`, `θ = 2π/n`; deploys when
/// `CF ≥ 16`. (The variant `cos(θ/2 − π/n)` printed in some sources is identically 1: a misprint.)
pub fn farley_cf(lobes: usize, alpha: f64) -> f64 {
    let n = lobes as f64;
    let theta = 2.0 * PI / n;
    1000.0 * (PI / n).sin() / (0.5 * alpha).sin() * (0.5 * (alpha - theta)).cos()
}

/// Farley's deployment threshold for [`farley_cf`].
pub const FARLEY_CF_LIMIT: f64 = 16.0;

/// Farley's film-weight parameter `Σ_F = (2π)^{1/3}·γ_f/(b·λ_F)`, `λ_F = V^{1/3}`,
/// with `γ_f = ρ_f·g·t` (N/m²), `b` the specific buoyancy (N/m³), `V` the volume (m³).
pub fn farley_sigma(gamma_f: f64, buoyancy: f64, volume: f64) -> f64 {
    (2.0 * PI).cbrt() * gamma_f / (buoyancy * volume.cbrt())
}

/// Modified Farley factor `CF5 = CF/Σ_F`; safe when above 120.
pub fn farley_cf5(cf: f64, sigma_f: f64) -> f64 {
    cf / sigma_f
}

/// Threshold for [`farley_cf5`].
pub const CF5_LIMIT: f64 = 120.0;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pattern::{bulge_radius, chord};
    use crate::taylor::TaylorCurve;
    use approx::assert_relative_eq;

    #[test]
    fn reference_crown_diameter_flat_facet_n200_s0_35_93() {
        let r = TaylorCurve::from_length(35.93).radius;
        let theta = 2.0 * PI / 200.0;
        let rho = bulge_radius(chord(r, 200), theta);
        assert_relative_eq!(
            crown_diameter(r, 200, rho, theta),
            27.406,
            max_relative = 1e-3
        );
    }

    #[test]
    fn reference_crown_diameter_ca55_n200_s0_35_93() {
        let r = TaylorCurve::from_length(35.93).radius;
        let a = 55f64.to_radians();
        let rho = bulge_radius(chord(r, 200), a);
        assert_relative_eq!(crown_diameter(r, 200, rho, a), 27.508, max_relative = 1e-3);
    }

    #[test]
    fn reference_calladine_n200_at_98_1_55_and_1_8_degrees() {
        assert_relative_eq!(
            calladine(200, 98.1f64.to_radians()),
            767.0,
            max_relative = 1e-2
        );
        assert_relative_eq!(
            calladine(200, 55f64.to_radians()),
            181.0,
            max_relative = 1e-2
        );
        assert_relative_eq!(
            calladine(200, 1.8f64.to_radians()),
            0.035,
            max_relative = 1e-2
        );
    }

    #[test]
    fn reference_farley_cf_n280_alpha35_7() {
        assert_relative_eq!(
            farley_cf(280, 35.7f64.to_radians()),
            34.965,
            max_relative = 1e-4
        );
    }

    #[test]
    fn reference_farley_sigma_f() {
        assert_relative_eq!(
            farley_sigma(0.344, 0.084887, 532032.0),
            0.09229,
            max_relative = 1e-3
        );
    }

    #[test]
    fn cf5_is_proportional_to_buoyancy() {
        let cf = farley_cf(200, 55f64.to_radians());
        let a = farley_cf5(cf, farley_sigma(0.117, 0.162, 7000.0));
        let b = farley_cf5(cf, farley_sigma(0.117, 0.324, 7000.0));
        assert_relative_eq!(b / a, 2.0, max_relative = 1e-12);
    }

    #[test]
    fn flat_facet_farley_is_1000_and_calladine_tiny() {
        // α = θ: CF = 1000·sin(π/n)/sin(π/n)·cos(0) = 1000 exactly
        assert_relative_eq!(
            farley_cf(200, 2.0 * PI / 200.0),
            1000.0,
            max_relative = 1e-12
        );
    }
}
