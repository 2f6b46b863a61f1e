//! Procedures (PROCEDURES.md): sequences of [`step::Step`]s on a [`crate::Simulation`].

pub mod inflate;
pub mod shear;
pub mod step;
