//! Miller–Hedgepeth wrinkled stiffness of an isotropic film (PHYSICS.md §4.3).

use crate::law::Voigt;
use crate::matrix::Mat3;
use crate::principal::{PrincipalFrame, principal_strain, principal_strain_frame, strain_angle};

/// Wrinkled stress: a uniaxial stress `E·ε1` along the major principal strain direction `φ`,
/// `{S} = E·ε1·(cos²φ, sin²φ, sinφ·cosφ)`. Returns the stress and `φ` in [0, π).
///
/// This is the closed form of `{S} = D_w·{E}` with the Miller–Hedgepeth matrix
/// ([`miller_hedgepeth_stiffness`]); it needs no division by `ε1 − ε2`, so it is also defined
/// for equal principal strains.
#[inline]
pub fn miller_hedgepeth_stress(young: f64, strain: &Voigt) -> (Voigt, f64) {
    (
        miller_hedgepeth_stress_in(young, &principal_strain_frame(strain)),
        strain_angle(strain),
    )
}

/// [`miller_hedgepeth_stress`] from the principal frame of the strain (no trigonometric call):
/// `cos²φ = ½(1 + cos 2φ)`, `sin²φ = ½(1 − cos 2φ)`, `sinφ·cosφ = ½·sin 2φ`.
#[inline]
pub fn miller_hedgepeth_stress_in(young: f64, p: &PrincipalFrame) -> Voigt {
    let h = 0.5 * young * p.major;
    [h * (1.0 + p.cos2), h * (1.0 - p.cos2), h * p.sin2]
}

/// The Miller–Hedgepeth matrix `D_w = E/4·[[2(1+P), 0, Q], [0, 2(1−P), Q], [Q, Q, 1]]` with
/// `P = (E11 − E22)/(ε1 − ε2)`, `Q = γ12/(ε1 − ε2)`; `None` when `ε1 = ε2` (no direction).
pub fn miller_hedgepeth_stiffness(young: f64, strain: &Voigt) -> Option<Mat3> {
    let p = principal_strain(strain);
    let d = p.major - p.minor;
    if d == 0.0 {
        return None;
    }
    let (pp, q) = ((strain[0] - strain[1]) / d, strain[2] / d);
    let f = 0.25 * young;
    Some([
        [f * 2.0 * (1.0 + pp), 0.0, f * q],
        [0.0, f * 2.0 * (1.0 - pp), f * q],
        [f * q, f * q, f],
    ])
}

/// Strain energy density of the wrinkled film, `W = ½·E·ε1²`.
#[inline]
pub fn miller_hedgepeth_energy(young: f64, strain: &Voigt) -> f64 {
    let e1 = principal_strain(strain).major;
    0.5 * young * e1 * e1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::mul_vec;

    #[test]
    fn matrix_form_equals_uniaxial_form() {
        let e = [2e-3, -1.5e-3, 1.2e-3];
        let (s, _) = miller_hedgepeth_stress(100e6, &e);
        let s2 = mul_vec(&miller_hedgepeth_stiffness(100e6, &e).unwrap(), &e);
        for k in 0..3 {
            assert!((s[k] - s2[k]).abs() < 1e-12 * 100e6 * 2e-3, "{s:?} {s2:?}");
        }
    }
}
