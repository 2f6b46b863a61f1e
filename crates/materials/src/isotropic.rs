//! Isotropic linear-elastic plane stress, the taut film law (PHYSICS.md §4.1).

use crate::law::Voigt;
use crate::matrix::Mat3;

/// Isotropic plane-stress elasticity: `{S} = D_t·{E}`,
/// `D_t = E/(1−ν²)·[[1, ν, 0], [ν, 1, 0], [0, 0, (1−ν)/2]]` on `{E} = (E11, E22, γ12)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsotropicElastic {
    /// Young's modulus (Pa, or any stress unit: the result is in the same unit).
    pub young: f64,
    /// Poisson's ratio ν (−1 < ν < 1/2 … 1 for a membrane; the film values are 0.3–0.7).
    pub poisson: f64,
}

impl IsotropicElastic {
    /// The taut stiffness `D_t`.
    #[inline]
    pub fn stiffness(&self) -> Mat3 {
        let (e, nu) = (self.young, self.poisson);
        let f = e / (1.0 - nu * nu);
        [
            [f, f * nu, 0.0],
            [f * nu, f, 0.0],
            [0.0, 0.0, f * 0.5 * (1.0 - nu)],
        ]
    }

    /// The taut (trial) stress `D_t·{E}`.
    #[inline]
    pub fn stress(&self, strain: &Voigt) -> Voigt {
        let (e, nu) = (self.young, self.poisson);
        let f = e / (1.0 - nu * nu);
        let [e11, e22, g12] = *strain;
        [
            f * (e11 + nu * e22),
            f * (nu * e11 + e22),
            f * 0.5 * (1.0 - nu) * g12,
        ]
    }

    /// Strain energy density of the taut law, `W = ½·{E}·D_t·{E}`.
    #[inline]
    pub fn energy(&self, strain: &Voigt) -> f64 {
        let s = self.stress(strain);
        0.5 * (s[0] * strain[0] + s[1] * strain[1] + s[2] * strain[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniaxial_stress_strain_gives_young_and_poisson() {
        // ε = (1, −ν, 0)·ε0 is the strain of a uniaxial stress E·ε0 along axis 1.
        let law = IsotropicElastic {
            young: 250e6,
            poisson: 0.678,
        };
        let s = law.stress(&[1e-3, -0.678e-3, 0.0]);
        assert!((s[0] - 250e3).abs() < 1e-6 * 250e3 && s[1].abs() < 1e-9 * 250e3);
        // Shear: S12 = G·γ, G = E/(2(1+ν)).
        let g = law.stress(&[0.0, 0.0, 1e-3])[2];
        assert!((g - 250e6 / (2.0 * 1.678) * 1e-3).abs() < 1e-9 * g);
    }
}
