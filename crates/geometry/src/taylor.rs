//! The Taylor (1919) zero-hoop-stress profile on which the tendons lie (PHYSICS.md §2.1).
//!
//! With equatorial radius `R`, arc length `s` from the nadir, `m = k² = ½`:
//!
//! ```text
//! u(s) = K − √2 s / R,   r(s) = R·cn(u),   z(s) = (R/√2)·{2[E − E(am u)] − (K − u)}
//! dr/ds = √2·sn·dn,      dz/ds = 2dn² − 1 = cn²          (a unit tangent)
//! ```
//!
//! `s ∈ [0, S0]`, `S0 = √2·K·R = 2.622058 R`; half-height `R(2E − K)/√2 = 0.599070 R`. The same curve
//! solves `dz/dr = r²/√(R⁴ − r⁴)` on each half, which the tests use as an independent check.

use crate::jacobi::{am, complete_e, complete_k, incomplete_e, incomplete_f, sn_cn_dn};
use std::f64::consts::SQRT_2;

/// Elliptic parameter of the Taylor curve, `m = k² = ½`.
pub const M: f64 = 0.5;

/// The Taylor curve of equatorial (tendon) radius `R`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaylorCurve {
    /// Equatorial radius `R` (m).
    pub radius: f64,
    k: f64,
    e: f64,
}

/// Pole-to-pole length over `R`, `S0/R = √2·K(½)`.
pub fn length_over_radius() -> f64 {
    SQRT_2 * complete_k(M)
}

impl TaylorCurve {
    /// The curve with equatorial radius `radius` (m).
    pub fn from_radius(radius: f64) -> Self {
        Self {
            radius,
            k: complete_k(M),
            e: complete_e(M),
        }
    }

    /// The curve whose pole-to-pole length is `s0` (m): `R = S0/(√2 K)`.
    pub fn from_length(s0: f64) -> Self {
        Self::from_radius(s0 / length_over_radius())
    }

    /// Pole-to-pole meridian length `S0`.
    pub fn length(&self) -> f64 {
        SQRT_2 * self.k * self.radius
    }

    fn u(&self, s: f64) -> f64 {
        self.k - SQRT_2 * s / self.radius
    }

    /// Radius `r(s)`.
    pub fn r(&self, s: f64) -> f64 {
        self.radius * sn_cn_dn(self.u(s), M).1
    }

    /// Height `z(s)` above the nadir.
    pub fn z(&self, s: f64) -> f64 {
        let u = self.u(s);
        let phi = am(u, M);
        self.radius / SQRT_2 * (2.0 * (self.e - incomplete_e(phi, M)) - (self.k - u))
    }

    /// `(r, z)` at `s`.
    pub fn point(&self, s: f64) -> (f64, f64) {
        (self.r(s), self.z(s))
    }

    /// Unit tangent `(dr/ds, dz/ds) = (√2 sn dn, cn²)` at `s`.
    pub fn tangent(&self, s: f64) -> (f64, f64) {
        let (sn, cn, dn) = sn_cn_dn(self.u(s), M);
        (SQRT_2 * sn * dn, cn * cn)
    }

    /// `(r, z, dr/ds, dz/ds)` at `s` with one amplitude evaluation.
    pub fn station(&self, s: f64) -> (f64, f64, f64, f64) {
        let u = self.u(s);
        let phi = am(u, M);
        let (sn, cn) = phi.sin_cos();
        let dn = (1.0 - M * sn * sn).sqrt();
        let z = self.radius / SQRT_2 * (2.0 * (self.e - incomplete_e(phi, M)) - (self.k - u));
        (self.radius * cn, z, SQRT_2 * sn * dn, cn * cn)
    }

    /// Height of the equator above the nadir, `R(2E − K)/√2`.
    pub fn half_height(&self) -> f64 {
        self.radius * (2.0 * self.e - self.k) / SQRT_2
    }

    /// Pole-to-pole height.
    pub fn height(&self) -> f64 {
        2.0 * self.half_height()
    }

    /// Arc length from the nadir at which `r = r0` on the lower half (`0 ≤ r0 ≤ R`):
    /// `cn(u) = r0/R ⇒ u = F(acos(r0/R) | ½)`, `s = (K − u)·R/√2`. The upper-half station is `S0 − s`.
    pub fn s_at_radius(&self, r0: f64) -> f64 {
        let u = incomplete_f((r0 / self.radius).clamp(-1.0, 1.0).acos(), M);
        (self.k - u) * self.radius / SQRT_2
    }

    /// Enclosed volume of the surface of revolution between arc lengths `s_a < s_b`, closed by flat
    /// discs: `π ∫ r² dz = π ∫ r² cn² ds` (composite 5-point Gauss–Legendre, 400 panels).
    pub fn volume_between(&self, s_a: f64, s_b: f64) -> f64 {
        std::f64::consts::PI
            * gauss_legendre(
                |s| {
                    let r = self.r(s);
                    r * r * self.tangent(s).1
                },
                s_a,
                s_b,
                400,
            )
    }

    /// Enclosed volume of the whole surface of revolution, `≈ 2.745812 R³`.
    pub fn volume(&self) -> f64 {
        self.volume_between(0.0, self.length())
    }
}

/// Composite 5-point Gauss–Legendre quadrature of `f` on `[a, b]` with `panels` panels.
pub fn gauss_legendre(f: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683_1,
        0.538_469_310_105_683_1,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
        0.236_926_885_056_189_1,
    ];
    let h = (b - a) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = a + (p as f64 + 0.5) * h;
        for i in 0..5 {
            sum += W[i] * f(mid + 0.5 * h * X[i]);
        }
    }
    0.5 * h * sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    // REFERENCE.md, Geometry table, rel. tol 1e-4.
    #[test]
    fn reference_complete_integrals_k_and_e_at_m_half() {
        assert_relative_eq!(complete_k(M), 1.854075, max_relative = 1e-4);
        assert_relative_eq!(complete_e(M), 1.350644, max_relative = 1e-4);
    }

    #[test]
    fn reference_taylor_half_height_over_r() {
        let c = TaylorCurve::from_radius(1.0);
        assert_relative_eq!(c.half_height(), 0.599070, max_relative = 1e-4);
        // and the parametric z(s) at the equator and at the apex agree with it
        assert_relative_eq!(c.z(0.5 * c.length()), 0.599070, max_relative = 1e-4);
        assert_relative_eq!(c.z(c.length()), 2.0 * 0.599070, max_relative = 1e-4);
    }

    #[test]
    fn reference_taylor_volume_over_r_cubed() {
        let c = TaylorCurve::from_radius(1.0);
        assert_relative_eq!(c.volume(), 2.745812, max_relative = 1e-4);
        let c = TaylorCurve::from_radius(13.5);
        assert_relative_eq!(c.volume() / 13.5f64.powi(3), 2.745812, max_relative = 1e-4);
    }

    #[test]
    fn reference_taylor_length_over_r() {
        assert_relative_eq!(length_over_radius(), 2.622058, max_relative = 1e-4);
        let c = TaylorCurve::from_length(35.45);
        assert_relative_eq!(c.radius, 35.45 / 2.622058, max_relative = 1e-4);
    }

    #[test]
    fn station_agrees_with_the_separate_functions() {
        let c = TaylorCurve::from_radius(3.0);
        for i in 0..=20 {
            let s = c.length() * i as f64 / 20.0;
            let (r, z, dr, dz) = c.station(s);
            let t = c.tangent(s);
            assert!((r - c.r(s)).abs() < 1e-14 && (z - c.z(s)).abs() < 1e-14);
            assert!((dr - t.0).abs() < 1e-14 && (dz - t.1).abs() < 1e-14);
        }
    }

    #[test]
    fn ends_and_equator() {
        let c = TaylorCurve::from_radius(2.0);
        assert!(c.r(0.0).abs() < 1e-12 && c.z(0.0).abs() < 1e-12);
        assert!(c.r(c.length()).abs() < 1e-12);
        assert_relative_eq!(c.r(0.5 * c.length()), 2.0, max_relative = 1e-13);
        let (dr, dz) = c.tangent(0.0);
        assert_relative_eq!(dr, 1.0, max_relative = 1e-12);
        assert!(dz.abs() < 1e-12);
    }

    #[test]
    fn tangent_is_unit_and_matches_finite_differences() {
        let c = TaylorCurve::from_radius(3.0);
        let h = 1e-5;
        for i in 1..40 {
            let s = c.length() * i as f64 / 40.0;
            let (dr, dz) = c.tangent(s);
            assert_relative_eq!(dr * dr + dz * dz, 1.0, max_relative = 1e-12);
            let fr = (c.r(s + h) - c.r(s - h)) / (2.0 * h);
            let fz = (c.z(s + h) - c.z(s - h)) / (2.0 * h);
            assert!((fr - dr).abs() < 1e-8 && (fz - dz).abs() < 1e-8, "s={s}");
        }
    }

    #[test]
    fn profile_satisfies_the_zero_hoop_stress_ode() {
        // dz/dr = r²/√(R⁴ − r⁴) on the lower half (away from the equator where it is singular)
        let rr = 5.0;
        let c = TaylorCurve::from_radius(rr);
        for i in 1..30 {
            let s = 0.45 * c.length() * i as f64 / 30.0;
            let (dr, dz) = c.tangent(s);
            let r = c.r(s);
            let ode = r * r / (rr.powi(4) - r.powi(4)).sqrt();
            assert_relative_eq!(dz / dr, ode, max_relative = 1e-10);
        }
    }

    #[test]
    fn station_at_fitting_radius_is_inverse_of_r() {
        let c = TaylorCurve::from_radius(13.52);
        let s = c.s_at_radius(0.406);
        assert_relative_eq!(c.r(s), 0.406, max_relative = 1e-12);
        assert_relative_eq!(c.r(c.length() - s), 0.406, max_relative = 1e-10);
    }
}
