//! StratoFilm 420: the Rand–Schapery nonlinear viscoelastic film and its pseudoelastic
//! stiffness (PHYSICS.md §4.5). **MPa and seconds inside**; [`Sf420Film`] converts to Pa at the
//! [`MembraneLaw`](crate::MembraneLaw) boundary.
//!
//! - [`prony`]: the creep compliance series `ΔD(ψ)` (bundled `data/sf420_prony.csv`).
//! - [`shift`]: `a_T(T)`, `σ0(T)`, `σ_eff`, `a_σ`, `g2`.
//! - [`compliance`]: `S22(T)`, the biaxial compliance, its exact inverse, `D^p` of an interval.
//! - [`report`]: [`sf420_pseudoelastic`], every quantity at a constant stress.
//! - [`pseudoelastic`]: [`Sf420Film`], superposition of increments with wrinkling.

pub mod compliance;
pub mod prony;
pub mod pseudoelastic;
pub mod report;
pub mod shift;

pub use prony::{Prony, PronyError};
pub use pseudoelastic::{Sf420Film, Superposition};
pub use report::{Sf420Report, sf420_pseudoelastic};
