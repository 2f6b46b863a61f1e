//! Global measures of a balloon state (PHYSICS.md §9): enclosed volume, height, largest radius,
//! meridional/hoop stress fields, tendon forces, strain energy split film/tendon.
//!
//! All take the [`crate::balloon::Balloon`] and the current [`crate::State`]; figures for a
//! half-lobe sector are scaled to the whole hull (× `mesh.copies`) where they are extensive.

pub mod fields;
pub mod overclosed;
pub mod shape;

pub use fields::{
    StrainEnergy, strain_energy, strain_energy_density, strain_energy_density_into, stress_fields,
    tendon_forces, tendon_stations,
};
pub use overclosed::{CountedOnce, counted_once_of_triangles, counted_once_volume};
pub use shape::{Shape, cyclic_asymmetry, enclosed_volume, shape};
