//! Frictionless self-contact of a triangulated membrane, and an exact triangle–triangle
//! intersection check (PHYSICS.md §8, DESIGN.md `crates/contact`).
//!
//! Positions are `&[[f64; 3]]` (one per node), triangles `&[[u32; 3]]`; glam/parry types stay
//! inside the crate. Nothing here depends on the rest of cleft.
//!
//! # Self-contact: wiring it into a force stage
//! ```
//! use cleft_contact::{ContactOptions, SelfContact, Stiffness};
//! # let positions = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
//! # let triangles = vec![[0u32, 1, 2]];
//! # let masses = vec![1.0; 3];
//! # let dt = 1e-3;
//! // Once per mesh: gap (m) = the distance the film surfaces are kept apart.
//! let mut contact = SelfContact::new(positions.len(), &triangles, 1e-3, ContactOptions::default())?;
//! // The default stiffness rule is k = 0.05·m/Δt² (see `Stiffness`): give masses and Δt.
//! contact.set_nodal_masses(&masses, dt)?;
//! // Every step, after the element forces (contact *adds* to the force array):
//! let mut forces = vec![[0.0; 3]; positions.len()];
//! let stats = contact.compute(&positions, &mut forces)?;
//! println!("{} pairs, deepest {:.3e} m, energy {:.3e} J", stats.active_pairs(), stats.max_penetration, stats.energy);
//! # Ok::<(), cleft_contact::ContactError>(())
//! ```
//! - A gap per node: [`SelfContact::set_node_gaps`], e.g. from [`gaps_from_altitudes`]
//!   (a fraction of the altitudes round each node; a vertex–triangle pair's gap and stiffness
//!   are the triangle's node values interpolated at the closest point, capped by the vertex's).
//! - Contact off for a step = don't call `compute`.
//! - Masks: [`SelfContact::set_triangle_active`] (per triangle), [`SelfContact::set_node_excluded`]
//!   (per node); both trigger a new broad phase.
//! - After a jump in positions nothing is needed (the skin check sees it); after replacing the
//!   positions wholesale [`SelfContact::invalidate`] is harmless.
//! - Cost: one O(n) skin check plus the narrow phase over the inner candidate list (pairs
//!   provably beyond the gap skipped without closest points); the broad phase (BVH refit or
//!   rebuild, and queries) runs only when a node has moved more than the margin since the last
//!   list. The
//!   margin starts at `0.5·gap` and adapts to the motion and the mesh (counted work, so
//!   deterministic; `ContactOptions::adaptive_margin`). None of this changes which pairs carry
//!   force (`tests/adaptive_margin.rs` compares the force bits with a fresh broad phase per
//!   step). See docs/PERFORMANCE.md.
//!
//! The energy in [`ContactStats::energy`] is the exact potential of the forces (a relaxation
//! that monitors total energy can add it).
//!
//! # Intersection check
//! [`intersections`] / [`count_intersections`]: every pair of non-adjacent triangles that
//! intersect, by exact orientation predicates (module [`intersect`] documents the policy).

pub mod distance;
pub mod edge_weight;
mod error;
mod gap;
pub mod intersect;
mod options;
mod self_contact;
mod topology;

pub use error::ContactError;
pub use gap::gaps_from_altitudes;
pub use intersect::{
    count_intersections, degenerate_triangles, intersections, triangles_intersect,
};
pub use options::{ContactOptions, Stiffness, VertexRule};
pub use self_contact::{BEND_REFRESH, CandidatePairs, ContactStats, SelfContact};
pub use topology::validate_mesh;
