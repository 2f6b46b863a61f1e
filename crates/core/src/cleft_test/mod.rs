//! The constraint-shift clefting test (PROCEDURES.md §3) and its measures.

pub mod measures;

pub use measures::{
    CF6_CLEFTED, CylindricalFields, CylindricalFrame, cf6, cylindrical_displacements,
    lobes_ingested, wrap_angle,
};
