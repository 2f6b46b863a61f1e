//! The constraint-shift clefting test (PROCEDURES.md §3) and its measures.

pub mod figures;
pub mod measures;
pub mod procedure;

pub use measures::{
    CF6_CLEFTED, CylindricalFields, CylindricalFrame, cf6, cylindrical_displacements,
    lobes_ingested, wrap_angle,
};
pub use procedure::{
    CleftFields, CleftMethod, CleftTest, CleftTestConfig, CleftTestSummary, MCAP_SUMMARY_KEYS,
    SymmetricStart, TopFitting, cleft_from_symmetric, cleft_test, seed_patch, symmetric_start,
};
