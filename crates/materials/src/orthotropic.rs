//! Orthotropic plane-stress stiffness `Ĉ` in the material axes and its rotation (PHYSICS.md §4.4).

use crate::law::Voigt;
use crate::matrix::{Mat3, inverse, mul};

/// Orthotropic stiffness in the material axes, no shear coupling:
/// `Ĉ = [[C11, C12, 0], [C12, C22, 0], [0, 0, C66]]` on `{E} = (E11, E22, γ12)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orthotropic {
    /// `C11` (stress unit).
    pub c11: f64,
    /// `C12 = C21`.
    pub c12: f64,
    /// `C22`.
    pub c22: f64,
    /// `C66` (shear modulus G12 for engineering shear).
    pub c66: f64,
}

impl Orthotropic {
    /// From the four stiffness entries.
    pub fn new(c11: f64, c12: f64, c22: f64, c66: f64) -> Self {
        Self { c11, c12, c22, c66 }
    }

    /// The isotropic `D_t` of PHYSICS.md §4.1 written as an orthotropic `Ĉ`.
    pub fn isotropic(young: f64, poisson: f64) -> Self {
        let f = young / (1.0 - poisson * poisson);
        Self {
            c11: f,
            c12: f * poisson,
            c22: f,
            c66: 0.5 * f * (1.0 - poisson),
        }
    }

    /// From engineering constants: `Ĉ` is the inverse of the compliance
    /// `[[1/E1, −ν12/E1, 0], [−ν12/E1, 1/E2, 0], [0, 0, 1/G12]]`. `None` if it is singular.
    pub fn from_engineering(e1: f64, e2: f64, nu12: f64, g12: f64) -> Option<Self> {
        Self::from_compliance(&[
            [1.0 / e1, -nu12 / e1, 0.0],
            [-nu12 / e1, 1.0 / e2, 0.0],
            [0.0, 0.0, 1.0 / g12],
        ])
    }

    /// The inverse of an orthotropic compliance (its shear-coupling entries must be zero);
    /// `None` when singular.
    pub fn from_compliance(d: &Mat3) -> Option<Self> {
        let c = inverse(d)?;
        Some(Self {
            c11: c[0][0],
            c12: 0.5 * (c[0][1] + c[1][0]),
            c22: c[1][1],
            c66: c[2][2],
        })
    }

    /// `Ĉ` as a matrix.
    #[inline]
    pub fn matrix(&self) -> Mat3 {
        [
            [self.c11, self.c12, 0.0],
            [self.c12, self.c22, 0.0],
            [0.0, 0.0, self.c66],
        ]
    }

    /// Trial (taut) stress `Ĉ·{E}`.
    #[inline]
    pub fn stress(&self, e: &Voigt) -> Voigt {
        [
            self.c11 * e[0] + self.c12 * e[1],
            self.c12 * e[0] + self.c22 * e[1],
            self.c66 * e[2],
        ]
    }

    /// Taut strain energy density `W = ½·{E}·Ĉ·{E}`.
    #[inline]
    pub fn energy(&self, e: &Voigt) -> f64 {
        let s = self.stress(e);
        0.5 * (s[0] * e[0] + s[1] * e[1] + s[2] * e[2])
    }

    /// The stiffness in a frame `x` rotated by `α` from material axis 1:
    /// `C(α) = T(α)·Ĉ·R·T(α)⁻¹·R⁻¹`, `R = diag(1, 1, 2)`,
    /// `T(α) = [[c², s², 2sc], [s², c², −2sc], [−sc, sc, c²−s²]]` (`T⁻¹ = T(−α)`).
    /// It maps the rotated engineering strain ([`rotate_strain`]) to the rotated stress.
    ///
    /// Evaluated in closed form (the classical laminate `Q̄` with the material axis at `−α` from
    /// `x`, so the 16/26 terms change sign), ~3× cheaper than the two matrix products; the unit
    /// test checks it against the product of the definition.
    #[inline]
    pub fn rotated(&self, alpha: f64) -> Mat3 {
        let (s, c) = alpha.sin_cos();
        self.rotated_cs(c, s)
    }

    /// [`Orthotropic::rotated`] from `c = cos α`, `s = sin α`.
    #[inline]
    pub fn rotated_cs(&self, c: f64, s: f64) -> Mat3 {
        let (c2, s2, sc) = (c * c, s * s, s * c);
        let (c4, s4, s2c2) = (c2 * c2, s2 * s2, s2 * c2);
        let (q11, q12, q22, q66) = (self.c11, self.c12, self.c22, self.c66);
        let a = q11 - q12 - 2.0 * q66;
        let b = q12 - q22 + 2.0 * q66;
        let m11 = q11 * c4 + 2.0 * (q12 + 2.0 * q66) * s2c2 + q22 * s4;
        let m12 = (q11 + q22 - 4.0 * q66) * s2c2 + q12 * (s4 + c4);
        let m22 = q11 * s4 + 2.0 * (q12 + 2.0 * q66) * s2c2 + q22 * c4;
        let m16 = -(a * sc * c2 + b * sc * s2);
        let m26 = -(a * sc * s2 + b * sc * c2);
        let m66 = (q11 + q22 - 2.0 * q12 - 2.0 * q66) * s2c2 + q66 * (s4 + c4);
        [[m11, m12, m16], [m12, m22, m26], [m16, m26, m66]]
    }

    /// `C(α)` by its definition `T(α)·Ĉ·R·T(α)⁻¹·R⁻¹` (two matrix products; for tests).
    pub fn rotated_by_definition(&self, alpha: f64) -> Mat3 {
        let (s, c) = alpha.sin_cos();
        let t = stress_rotation(c, s);
        // R·T(−α)·R⁻¹: the strain rotation back to the material axes.
        let back = [
            [c * c, s * s, -s * c],
            [s * s, c * c, s * c],
            [2.0 * s * c, -2.0 * s * c, c * c - s * s],
        ];
        mul(&mul(&t, &self.matrix()), &back)
    }

    /// Largest plane-wave (P-wave) modulus over all in-plane directions, `max_α C(α)11`: the
    /// modulus to use in a stable explicit time step `Δt ≤ h/√(M/ρ)`. Sampled every 0.5°
    /// (exact for isotropic, where it is `E/(1−ν²)`), not meant for the step loop.
    pub fn max_wave_modulus(&self) -> f64 {
        (0..360)
            .map(|k| self.rotated(k as f64 * std::f64::consts::PI / 360.0)[0][0])
            .fold(0.0, f64::max)
    }
}

/// The stress rotation `T(α)` with `c = cos α`, `s = sin α`.
#[inline]
pub fn stress_rotation(c: f64, s: f64) -> Mat3 {
    [
        [c * c, s * s, 2.0 * s * c],
        [s * s, c * c, -2.0 * s * c],
        [-s * c, s * c, c * c - s * s],
    ]
}

/// Engineering strain `(E11, E22, γ12)` expressed in the frame rotated by `α`:
/// `εx = c²E11 + s²E22 + sc·γ12`, `εy = s²E11 + c²E22 − sc·γ12`,
/// `γxy = 2sc·(E22 − E11) + (c² − s²)·γ12`.
#[inline]
pub fn rotate_strain(e: &Voigt, c: f64, s: f64) -> Voigt {
    let (cc, ss, sc) = (c * c, s * s, s * c);
    [
        cc * e[0] + ss * e[1] + sc * e[2],
        ss * e[0] + cc * e[1] - sc * e[2],
        2.0 * sc * (e[1] - e[0]) + (cc - ss) * e[2],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::mul_vec;

    #[test]
    fn rotated_stiffness_maps_rotated_strain_to_rotated_stress() {
        let c = Orthotropic::new(165.0, 128.0, 221.0, 20.0);
        let e = [1e-3, -4e-4, 7e-4];
        let a = 0.7_f64;
        let (s, co) = a.sin_cos();
        let sigma_rot = mul_vec(&stress_rotation(co, s), &c.stress(&e));
        let via_c = mul_vec(&c.rotated(a), &rotate_strain(&e, co, s));
        for k in 0..3 {
            assert!(
                (sigma_rot[k] - via_c[k]).abs() < 1e-12 * 0.3,
                "{sigma_rot:?} {via_c:?}"
            );
        }
        for k in 0..24 {
            let a = k as f64 * 0.3 - 2.0;
            let (m, d) = (c.rotated(a), c.rotated_by_definition(a));
            for i in 0..3 {
                for j in 0..3 {
                    assert!(
                        (m[i][j] - d[i][j]).abs() < 1e-12 * 221.0,
                        "α={a} C{i}{j}: {m:?} vs {d:?}"
                    );
                }
            }
        }
        // C(α) is symmetric (engineering-shear Voigt form), and isotropic Ĉ is invariant.
        let m = c.rotated(a);
        assert!((m[0][2] - m[2][0]).abs() < 1e-12 && (m[1][2] - m[2][1]).abs() < 1e-12);
        let iso = Orthotropic::isotropic(10.0, 0.3);
        let r = iso.rotated(1.1);
        assert!(
            (r[0][0] - iso.c11).abs() < 1e-12
                && r[0][2].abs() < 1e-12
                && (r[2][2] - iso.c66).abs() < 1e-12
        );
        assert!((iso.max_wave_modulus() - 10.0 / 0.91).abs() < 1e-12);
    }

    #[test]
    fn engineering_constants_round_trip() {
        let c = Orthotropic::from_engineering(200.0, 150.0, 0.4, 30.0).unwrap();
        // Uniaxial stress along 1: ε = (1/E1, −ν12/E1, 0) gives S = (1, 0, 0).
        let s = c.stress(&[1.0 / 200.0, -0.4 / 200.0, 0.0]);
        assert!((s[0] - 1.0).abs() < 1e-12 && s[1].abs() < 1e-12);
        assert!((c.c66 - 30.0).abs() < 1e-12);
    }
}
