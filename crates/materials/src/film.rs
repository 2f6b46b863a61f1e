//! `FilmLaw`: every film law behind one concrete type, so the solver can store one per material
//! and call it per element without generics or dynamic dispatch.
//!
//! NOTE (bootstrap): only the isotropic law with the mixed criterion and Miller–Hedgepeth is
//! implemented here so far; the materials work (issue 2) adds the other criteria, Kang–Im and
//! StratoFilm 420 as further variants and moves each formula into its own file.

use crate::law::{FilmState, LawInput, MembraneLaw, MembraneResponse, Voigt};

/// A film constitutive law.
#[derive(Clone, Debug, PartialEq)]
pub enum FilmLaw {
    /// Isotropic plane stress, Miller–Hedgepeth when wrinkled, mixed criterion.
    Isotropic {
        /// Young's modulus, Pa.
        young: f64,
        /// Poisson's ratio.
        poisson: f64,
    },
}

impl FilmLaw {
    /// Isotropic linear-elastic film with wrinkling (mixed criterion).
    pub fn isotropic(young: f64, poisson: f64) -> Self {
        FilmLaw::Isotropic { young, poisson }
    }
}

impl MembraneLaw for FilmLaw {
    fn respond(&self, input: &LawInput<'_>) -> MembraneResponse {
        match *self {
            FilmLaw::Isotropic { young, poisson } => isotropic_mixed(young, poisson, &input.strain),
        }
    }
}

fn isotropic_mixed(e: f64, nu: f64, strain: &Voigt) -> MembraneResponse {
    let [e11, e22, g12] = *strain;
    let f = e / (1.0 - nu * nu);
    let s = [f * (e11 + nu * e22), f * (nu * e11 + e22), f * 0.5 * (1.0 - nu) * g12];
    let (s_mean, s_rad) = (0.5 * (s[0] + s[1]), (0.25 * (s[0] - s[1]).powi(2) + s[2] * s[2]).sqrt());
    if s_mean - s_rad > 0.0 {
        let angle = 0.5 * f64::atan2(2.0 * s[2], s[0] - s[1]);
        return MembraneResponse { stress: s, state: FilmState::Taut, wrinkle_angle: angle.rem_euclid(std::f64::consts::PI) };
    }
    let e12 = 0.5 * g12;
    let eps1 = 0.5 * (e11 + e22) + (0.25 * (e11 - e22).powi(2) + e12 * e12).sqrt();
    if eps1 <= 0.0 {
        return MembraneResponse { stress: [0.0; 3], state: FilmState::Slack, wrinkle_angle: 0.0 };
    }
    let phi = 0.5 * f64::atan2(2.0 * e12, e11 - e22);
    let (sn, cs) = phi.sin_cos();
    let t = e * eps1;
    MembraneResponse {
        stress: [t * cs * cs, t * sn * sn, t * sn * cs],
        state: FilmState::Wrinkled,
        wrinkle_angle: phi.rem_euclid(std::f64::consts::PI),
    }
}

/// A tendon: a bar that carries no compression (PHYSICS.md §5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cable {
    /// Axial stiffness EA, N.
    pub ea: f64,
}

impl Cable {
    /// Axial force `N = EA·ε` for `ε > 0`, else 0 (engineering strain from the unstressed length).
    #[inline]
    pub fn axial_force(&self, strain: f64) -> f64 {
        if strain > 0.0 { self.ea * strain } else { 0.0 }
    }
}
