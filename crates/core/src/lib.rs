//! cleft-core: the model, loads, constraints, solvers, procedures, measures and recording of the
//! cleft solver. The CLI and the Python module depend on this crate only; it re-exports the
//! crates below it so that they need nothing else.

pub use cleft_contact as contact;
pub use cleft_geometry as geometry;
pub use cleft_materials as materials;
pub use cleft_record as record;
