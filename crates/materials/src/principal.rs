//! Principal values and directions of a Voigt stress or strain.

use crate::law::Voigt;

/// Principal values `major ≥ minor` and the angle (rad, in (−π/2, π/2]) from material axis 1 to
/// the major principal direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Principal {
    /// Major principal value.
    pub major: f64,
    /// Minor principal value.
    pub minor: f64,
    /// Direction of the major value from axis 1, rad.
    pub angle: f64,
}

/// Principal values of a tensor given by its components `(a11, a22, a12)` (tensor shear).
#[inline]
fn principal(a11: f64, a22: f64, a12: f64) -> Principal {
    let f = frame(a11, a22, a12);
    Principal {
        major: f.major,
        minor: f.minor,
        angle: 0.5 * f64::atan2(2.0 * a12, a11 - a22),
    }
}

/// Principal values and the direction of the major one as `cos 2θ`, `sin 2θ`, without any
/// trigonometric call: with `h = ½(a11 − a22)` and Mohr's radius `r = √(h² + a12²)`,
/// `cos 2θ = h/r`, `sin 2θ = a12/r`; `(1, 0)` when `r = 0` (θ = 0, as `atan2(0, 0) = 0` gives
/// in [`Principal::angle`]). The radius uses `sqrt(h² + a12²)`, not `hypot`: strains and
/// stresses are far from the overflow range, and `hypot` costs several times a `sqrt`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrincipalFrame {
    /// Major principal value.
    pub major: f64,
    /// Minor principal value.
    pub minor: f64,
    /// `cos 2θ` of the major direction.
    pub cos2: f64,
    /// `sin 2θ` of the major direction.
    pub sin2: f64,
}

#[inline]
fn frame(a11: f64, a22: f64, a12: f64) -> PrincipalFrame {
    let mean = 0.5 * (a11 + a22);
    let h = 0.5 * (a11 - a22);
    let radius = (h * h + a12 * a12).sqrt();
    let (cos2, sin2) = if radius > 0.0 {
        let inv = 1.0 / radius;
        (h * inv, a12 * inv)
    } else {
        (1.0, 0.0)
    };
    PrincipalFrame {
        major: mean + radius,
        minor: mean - radius,
        cos2,
        sin2,
    }
}

/// [`PrincipalFrame`] of a stress `(S11, S22, S12)`.
#[inline]
pub fn principal_stress_frame(s: &Voigt) -> PrincipalFrame {
    frame(s[0], s[1], s[2])
}

/// [`PrincipalFrame`] of a strain `(E11, E22, γ12)` (tensor shear `γ12/2`).
#[inline]
pub fn principal_strain_frame(e: &Voigt) -> PrincipalFrame {
    frame(e[0], e[1], 0.5 * e[2])
}

/// The angle (rad) from axis 1 to the major principal direction folded into `[0, π)`: the
/// [`Principal::angle`] of `(a11, a22, a12)` (in (−π/2, π/2]) plus π when negative, which is
/// `rem_euclid(π)` bit for bit without the `fmod`.
#[inline]
fn folded_angle(a11: f64, a22: f64, a12: f64) -> f64 {
    let a = 0.5 * f64::atan2(2.0 * a12, a11 - a22);
    if a < 0.0 { a + std::f64::consts::PI } else { a }
}

/// Major principal stress direction in `[0, π)` (`principal_stress(s).angle.rem_euclid(π)`).
#[inline]
pub fn stress_angle(s: &Voigt) -> f64 {
    folded_angle(s[0], s[1], s[2])
}

/// Major principal strain direction in `[0, π)` (`principal_strain(e).angle.rem_euclid(π)`).
#[inline]
pub fn strain_angle(e: &Voigt) -> f64 {
    folded_angle(e[0], e[1], 0.5 * e[2])
}

/// Principal stresses of `(S11, S22, S12)`.
#[inline]
pub fn principal_stress(s: &Voigt) -> Principal {
    principal(s[0], s[1], s[2])
}

/// Principal strains of `(E11, E22, γ12)` (engineering shear: the tensor shear is `γ12/2`).
#[inline]
pub fn principal_strain(e: &Voigt) -> Principal {
    principal(e[0], e[1], 0.5 * e[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotated_uniaxial_state_has_its_direction_back() {
        let (t, a) = (3.0_f64, 0.4_f64);
        let (s, c) = a.sin_cos();
        let p = principal_stress(&[t * c * c, t * s * s, t * s * c]);
        assert!(
            (p.major - t).abs() < 1e-14 && p.minor.abs() < 1e-14 && (p.angle - a).abs() < 1e-14
        );
        let q = principal_strain(&[t * c * c, t * s * s, 2.0 * t * s * c]);
        assert!((q.major - t).abs() < 1e-14 && (q.angle - a).abs() < 1e-14);
    }

    #[test]
    fn frame_and_folded_angle_agree_with_the_angle() {
        for k in 0..360 {
            let a = (k as f64).to_radians() - 1.0;
            let (s, c) = a.sin_cos();
            let e = [2.0 + 3.0 * c * c, 2.0 + 3.0 * s * s, 2.0 * 3.0 * s * c];
            let f = principal_strain_frame(&e);
            let p = principal_strain(&e);
            assert!((f.major - p.major).abs() < 1e-14 && (f.minor - p.minor).abs() < 1e-14);
            let (s2, c2) = (2.0 * p.angle).sin_cos();
            assert!((f.cos2 - c2).abs() < 1e-14 && (f.sin2 - s2).abs() < 1e-14);
            assert_eq!(strain_angle(&e), p.angle.rem_euclid(std::f64::consts::PI));
            let st = [e[0], e[1], 0.5 * e[2]];
            assert_eq!(
                stress_angle(&st),
                principal_stress(&st).angle.rem_euclid(std::f64::consts::PI)
            );
        }
        // no direction: θ = 0
        let f = principal_stress_frame(&[1.0, 1.0, 0.0]);
        assert_eq!((f.major, f.minor, f.cos2, f.sin2), (1.0, 1.0, 1.0, 0.0));
    }
}
