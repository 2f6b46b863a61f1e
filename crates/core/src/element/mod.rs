//! Element kernels (PHYSICS.md §3, §5): constant-strain total-Lagrangian film triangles and
//! no-compression bars. Each kernel is a pure function of one element's data, so the assembly can
//! run them in parallel into per-element buffers and gather them per node in a fixed order.

pub mod bar;
pub mod film;
pub mod stiffness;
pub mod stress;

pub use bar::{BarOut, bar_kernel};
pub use film::{FilmOut, film_kernel, green_strain};
pub use stress::{ElementStress, element_stress};
