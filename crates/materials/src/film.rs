//! `FilmLaw`: every film law behind one concrete type, so the solver can store one per material
//! and call it per element without generics or dynamic dispatch.

use crate::criterion::WrinklingCriterion;
use crate::isotropic::IsotropicElastic;
use crate::law::{LawInput, MembraneLaw, MembraneResponse};
use crate::orthotropic::Orthotropic;
use crate::response::{isotropic_response, isotropic_stress, orthotropic_response};
use crate::sf420::Sf420Film;

pub use crate::cable::Cable;

/// A film constitutive law. Stresses in Pa for strains (dimensionless) in the material axes.
#[derive(Clone, Debug, PartialEq)]
pub enum FilmLaw {
    /// Isotropic plane stress, Miller–Hedgepeth when wrinkled, mixed criterion.
    Isotropic {
        /// Young's modulus, Pa.
        young: f64,
        /// Poisson's ratio.
        poisson: f64,
    },
    /// Isotropic plane stress, Miller–Hedgepeth when wrinkled, with a chosen criterion.
    IsotropicCriterion {
        /// Young's modulus, Pa.
        young: f64,
        /// Poisson's ratio.
        poisson: f64,
        /// Wrinkling criterion.
        criterion: WrinklingCriterion,
    },
    /// Orthotropic `Ĉ` (Pa), Kang–Im angle search when wrinkled, with a chosen criterion.
    KangIm {
        /// Stiffness in the material axes, Pa.
        stiffness: Orthotropic,
        /// Wrinkling criterion.
        criterion: WrinklingCriterion,
    },
    /// StratoFilm 420, pseudoelastic with superposition of increments, Kang–Im when wrinkled.
    /// Boxed (its Prony table is ~0.5 kB) so that the enum stays small; the box is made once at
    /// construction, never in an evaluation.
    Sf420(Box<Sf420Film>),
}

impl FilmLaw {
    /// Isotropic linear-elastic film with wrinkling (mixed criterion, Miller–Hedgepeth).
    pub fn isotropic(young: f64, poisson: f64) -> Self {
        FilmLaw::Isotropic { young, poisson }
    }

    /// Isotropic film with a chosen wrinkling criterion.
    pub fn isotropic_with(young: f64, poisson: f64, criterion: WrinklingCriterion) -> Self {
        FilmLaw::IsotropicCriterion {
            young,
            poisson,
            criterion,
        }
    }

    /// Orthotropic Kang–Im film.
    pub fn kang_im(stiffness: Orthotropic, criterion: WrinklingCriterion) -> Self {
        FilmLaw::KangIm {
            stiffness,
            criterion,
        }
    }

    /// StratoFilm 420 at a temperature (K), mixed criterion.
    pub fn sf420(temperature_k: f64) -> Self {
        FilmLaw::Sf420(Box::new(Sf420Film::new(temperature_k)))
    }

    /// StratoFilm 420 at a temperature (K) with a chosen criterion.
    pub fn sf420_with(temperature_k: f64, criterion: WrinklingCriterion) -> Self {
        FilmLaw::Sf420(Box::new(Sf420Film::with_criterion(
            temperature_k,
            criterion,
        )))
    }

    /// The largest plane-wave modulus `M` (Pa) of the taut film over all directions, for the
    /// explicit stable time step `Δt ≤ h/√(M/ρ)`: `E/(1−ν²)` for isotropic films, `max_α C(α)11`
    /// for orthotropic ones, the instantaneous (`D11 = D0`) value for SF420. Not for the step
    /// loop (the orthotropic value samples 360 directions).
    pub fn wave_modulus(&self) -> f64 {
        match self {
            FilmLaw::Isotropic { young, poisson }
            | FilmLaw::IsotropicCriterion { young, poisson, .. } => {
                young / (1.0 - poisson * poisson)
            }
            FilmLaw::KangIm { stiffness, .. } => stiffness.max_wave_modulus(),
            FilmLaw::Sf420(f) => f.instantaneous_stiffness_pa().max_wave_modulus(),
        }
    }
}

impl FilmLaw {
    /// The isotropic elastic part and criterion of the two isotropic variants (`Isotropic` is
    /// `IsotropicCriterion` with the mixed criterion); `None` for the others.
    #[inline]
    fn isotropic_parts(&self) -> Option<(IsotropicElastic, WrinklingCriterion)> {
        match *self {
            FilmLaw::Isotropic { young, poisson } => Some((
                IsotropicElastic { young, poisson },
                WrinklingCriterion::Mixed,
            )),
            FilmLaw::IsotropicCriterion {
                young,
                poisson,
                criterion,
            } => Some((IsotropicElastic { young, poisson }, criterion)),
            _ => None,
        }
    }
}

impl MembraneLaw for FilmLaw {
    #[inline]
    fn respond(&self, input: &LawInput<'_>) -> MembraneResponse {
        if let Some((law, criterion)) = self.isotropic_parts() {
            return isotropic_response(&law, criterion, &input.strain);
        }
        match self {
            FilmLaw::KangIm {
                stiffness,
                criterion,
            } => orthotropic_response(stiffness, *criterion, &input.strain),
            FilmLaw::Sf420(f) => f.respond(input),
            FilmLaw::Isotropic { .. } | FilmLaw::IsotropicCriterion { .. } => unreachable!(),
        }
    }

    /// The isotropic laws skip the angle (their one `atan2`); the others return it anyway.
    #[inline]
    fn respond_stress(&self, input: &LawInput<'_>) -> MembraneResponse {
        match self.isotropic_parts() {
            Some((law, criterion)) => isotropic_stress(&law, criterion, &input.strain),
            None => self.respond(input),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::{FilmState, StrainHistory};
    use crate::principal::stress_angle;
    use std::f64::consts::PI;

    /// `respond_stress` gives the stress and state of `respond`, and the angle `respond` reports
    /// is the major principal direction of that stress (what a solver recomputes for output).
    #[test]
    fn respond_stress_matches_respond_and_angle_is_the_stress_direction() {
        let laws = [
            FilmLaw::isotropic(250e6, 0.5),
            FilmLaw::isotropic_with(250e6, 0.5, WrinklingCriterion::Strain),
            FilmLaw::kang_im(
                Orthotropic::from_engineering(300e6, 150e6, 0.4, 60e6).unwrap(),
                WrinklingCriterion::Mixed,
            ),
            FilmLaw::sf420(273.0),
        ];
        let hist = StrainHistory::default();
        let mut wrinkled = 0;
        for law in &laws {
            for k in 0..48 {
                let phi = k as f64 * PI / 48.0 + 0.013;
                let (s, c) = phi.sin_cos();
                for (e1, e2) in [(2e-3, 1e-3), (2e-3, -3e-3), (-1e-3, -2e-3), (1e-3, -0.3e-3)] {
                    let e = [
                        e1 * c * c + e2 * s * s,
                        e1 * s * s + e2 * c * c,
                        2.0 * (e1 - e2) * s * c,
                    ];
                    let input = LawInput {
                        strain: e,
                        time: 10.0,
                        history: &hist,
                    };
                    let full = law.respond(&input);
                    let fast = law.respond_stress(&input);
                    assert_eq!(full.stress, fast.stress, "{law:?} {e:?}");
                    assert_eq!(full.state, fast.state);
                    let d = (stress_angle(&full.stress) - full.wrinkle_angle).abs();
                    assert!(d.min(PI - d) < 1e-9, "{law:?} {e:?}: {full:?}");
                    wrinkled += usize::from(full.state == FilmState::Wrinkled);
                }
            }
        }
        assert!(
            wrinkled > 100,
            "the cases must include wrinkled states: {wrinkled}"
        );
    }
}
