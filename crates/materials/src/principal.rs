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
    let mean = 0.5 * (a11 + a22);
    let radius = (0.5 * (a11 - a22)).hypot(a12);
    Principal {
        major: mean + radius,
        minor: mean - radius,
        angle: 0.5 * f64::atan2(2.0 * a12, a11 - a22),
    }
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
}
