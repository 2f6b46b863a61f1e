//! cleft-core: the model, loads, constraints, solvers, procedures, measures and recording of the
//! cleft solver. The CLI and the Python module depend on this crate only; it re-exports the
//! crates below it so that they need nothing else.

// Input checks are written `!(x > 0.0)` on purpose: the negated comparison also rejects NaN,
// which `x <= 0.0` would let through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub use cleft_contact as contact;
pub use cleft_geometry as geometry;
pub use cleft_materials as materials;
pub use cleft_record as record;

pub mod amplitude;
pub mod balloon;
pub mod cleft_test;
pub mod constraint;
pub mod element;
pub mod error;
pub mod external;
pub mod loads;
pub mod measure;
pub mod model;
pub mod observer;
pub mod procedure;
pub mod record_observer;
pub mod rigid;
pub mod solver;
pub mod state;
pub mod summary;
mod vec3;

pub use amplitude::{Amplitude, smooth_step};
pub use constraint::{Constraints, DofConstraint, DofMotion, PlaneConstraint};
pub use error::{CoreError, Result};
pub use external::{ExternalLoad, Gravity, LoadContext};
pub use model::{FilmSection, Model, ModelBuilder, Tendon};
pub use observer::{Frame, NoObserver, Observer, Observers, StepInfo};
pub use procedure::step::{ExplicitSettings, Method, RelaxSettings, Relaxation, Step};
pub use rigid::{AxisMotion, BodyConstraint, BodyLoad, BodyState, RigidBody};
pub use solver::{
    Energies, Fields, RESIDUAL_HOTSPOTS, ResidualHotspot, RigidCorrections, Simulation, StepReport,
};
pub use state::State;
