//! Constitutive laws of cleft: thin-film membranes (taut, wrinkled, slack) and no-compression
//! tendons. Pure functions of strain (and, for the viscoelastic film, of a small per-element
//! history); no mesh, no allocation in any evaluation.
//!
//! Conventions (PHYSICS.md §3–5):
//! - Voigt vectors in the element's **material axes** (axis 1 = machine direction = meridian):
//!   strain `{E} = (E11, E22, γ12)` with engineering shear `γ12 = 2·E12` (Green–Lagrange),
//!   stress `{S} = (S11, S22, S12)` (2nd Piola–Kirchhoff), both in SI (Pa) unless a function
//!   says MPa (the SF420 model works in MPa and seconds, and converts at its boundary).
//! - A membrane stress is never compressive: the minor principal value of every returned stress
//!   is ≥ −1e-9·|σ1|.

// CONTRACT (shared with crates/core — keep these names and signatures):
//   pub type Voigt = [f64; 3];
//   pub enum FilmState { Taut, Wrinkled, Slack }
//   pub struct MembraneResponse { stress: Voigt, state: FilmState, wrinkle_angle: f64 }
//   pub struct StrainHistory (Copy, Default) + LawInput
//   pub trait MembraneLaw: Send + Sync { fn respond(&self, input: &LawInput) -> MembraneResponse; }
//   pub enum FilmLaw (Clone, Debug) implementing MembraneLaw: every film law behind one type
//   pub struct Cable { ea } with fn axial_force(&self, strain) -> f64

pub mod law;

pub use law::{FilmState, LawInput, MembraneLaw, MembraneResponse, StrainHistory, Voigt, MAX_INCREMENTS};
pub mod film;
pub use film::{Cable, FilmLaw};
