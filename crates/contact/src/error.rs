//! Errors of the contact crate: each names the offending index or field and how to fix it.

use thiserror::Error;

/// Errors returned by [`crate::SelfContact`] and [`crate::validate_mesh`].
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ContactError {
    /// A triangle names a node that does not exist.
    #[error(
        "triangle {triangle} names node {node}, but there are only {n_nodes} nodes: fix the connectivity"
    )]
    NodeOutOfRange {
        /// Triangle index.
        triangle: usize,
        /// The offending node index.
        node: u32,
        /// Number of nodes.
        n_nodes: usize,
    },
    /// A triangle repeats a node.
    #[error("triangle {triangle} repeats node {node}: a film triangle needs three distinct nodes")]
    RepeatedNode {
        /// Triangle index.
        triangle: usize,
        /// The repeated node.
        node: u32,
    },
    /// The contact gap must be positive and finite.
    #[error(
        "contact gap {0} must be positive and finite (it is the distance the surfaces are kept apart, in m)"
    )]
    BadGap(f64),
    /// An option has an invalid value.
    #[error("contact option `{field}` = {value} is invalid: {why}")]
    BadOption {
        /// Name of the option field.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What is expected.
        why: &'static str,
    },
    /// An input slice has the wrong length.
    #[error("`{what}` has length {got}, expected {expected} (one entry per {per})")]
    LengthMismatch {
        /// Which argument.
        what: &'static str,
        /// What one entry stands for ("node", "triangle").
        per: &'static str,
        /// Expected length.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A nodal mass is not positive and finite.
    #[error(
        "nodal mass of node {node} is {mass}: masses given to the contact stiffness rule must be positive and finite"
    )]
    BadMass {
        /// Node index.
        node: usize,
        /// The offending mass.
        mass: f64,
    },
    /// The time step is not positive and finite.
    #[error("time step {0} must be positive and finite")]
    BadTimeStep(f64),
    /// `Stiffness::MassScaled` needs the nodal masses and the time step.
    #[error(
        "the contact stiffness is mass-scaled but no masses were given: call `set_nodal_masses(masses, dt)` first (or use `Stiffness::Constant`)"
    )]
    MassesNotSet,
    /// A position is NaN or infinite.
    #[error("position of node {node} is not finite: the solution has diverged")]
    NonFinitePosition {
        /// Node index.
        node: usize,
    },
}
