//! The membrane shear test (PROCEDURES.md §1). (in progress)
