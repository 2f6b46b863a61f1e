//! Constitutive laws of cleft: thin-film membranes (taut, wrinkled, slack) and no-compression
//! tendons. Pure functions of strain (and, for the viscoelastic film, of a small per-element
//! history); no mesh, no allocation in any evaluation; every law is `Send + Sync`.
//!
//! Conventions (PHYSICS.md §3–5):
//! - Voigt vectors in the element's **material axes** (axis 1 = machine direction = meridian):
//!   strain `{E} = (E11, E22, γ12)` with engineering shear `γ12 = 2·E12` (Green–Lagrange),
//!   stress `{S} = (S11, S22, S12)` (2nd Piola–Kirchhoff), both in SI (Pa) unless a function
//!   says MPa (the SF420 model works in MPa and seconds, and converts at its boundary).
//! - A membrane stress is never compressive: the minor principal value of every returned stress
//!   is ≥ −1e-9·|σ1|.
//!
//! One idea per module: [`isotropic`] (§4.1), [`criterion`] (§4.2), [`miller_hedgepeth`] (§4.3),
//! [`orthotropic`] and [`kang_im`] (§4.4), [`sf420`] (§4.5), [`cable`] (§5); [`response`] puts
//! criterion and wrinkled stress together; [`film`] is the one type the solver stores.

// CONTRACT (shared with crates/core — keep these names and signatures):
//   pub type Voigt = [f64; 3];
//   pub enum FilmState { Taut, Wrinkled, Slack }
//   pub struct MembraneResponse { stress: Voigt, state: FilmState, wrinkle_angle: f64 }
//   pub struct StrainHistory (Copy, Default) + LawInput
//   pub trait MembraneLaw: Send + Sync { fn respond(&self, input: &LawInput) -> MembraneResponse; }
//   pub enum FilmLaw (Clone, Debug) implementing MembraneLaw: every film law behind one type
//   pub struct Cable { ea } with fn axial_force(&self, strain) -> f64

pub mod law;

pub use law::{
    FilmState, LawInput, MAX_INCREMENTS, MembraneLaw, MembraneResponse, StrainHistory, Voigt,
};
pub mod film;
pub use film::{Cable, FilmLaw};

pub mod cable;
pub mod criterion;
pub mod isotropic;
pub mod kang_im;
pub mod matrix;
pub mod miller_hedgepeth;
pub mod orthotropic;
pub mod principal;
pub mod response;
pub mod sf420;

pub use criterion::WrinklingCriterion;
pub use isotropic::IsotropicElastic;
pub use kang_im::{Wrinkle, kang_im_stress};
pub use miller_hedgepeth::{miller_hedgepeth_stiffness, miller_hedgepeth_stress};
pub use orthotropic::Orthotropic;
pub use response::{isotropic_response, orthotropic_response};
pub use sf420::{Prony, PronyError, Sf420Film, Sf420Report, sf420_pseudoelastic};

#[cfg(test)]
mod thread_safety {
    fn send_sync<T: Send + Sync>() {}

    #[test]
    fn every_law_is_send_and_sync() {
        send_sync::<crate::FilmLaw>();
        send_sync::<crate::Cable>();
        send_sync::<crate::Sf420Film>();
    }
}
