//! Balloon design geometry for cleft (PHYSICS.md §2, §10): the Taylor curve, lobe patterns,
//! closed-form design criteria, TOML design files and the lobed membrane mesh.
//!
//! Nothing here knows about the solver: the mesh is plain data ([`mesh::BalloonMesh`]).

pub mod jacobi;
pub mod taylor;

pub use taylor::TaylorCurve;
pub mod criteria;
pub mod pattern;

pub use pattern::LobePattern;
pub mod design;
pub mod error;

pub use design::{Design, DesignSummary};
pub use error::{DesignError, MeshError};
pub mod build;
pub mod lobe_surface;
pub mod mesh;
pub mod resolution;

pub use build::{NodeImage, SectorMesh, build_hull, build_sector};
pub use mesh::{BalloonMesh, Fitting};
pub use resolution::Resolution;
