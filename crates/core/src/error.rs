//! Errors of the solver core. Every variant names the offending index or field and says how to
//! fix it.

use thiserror::Error;

/// What can go wrong while building a model or running a step.
#[derive(Debug, Error)]
pub enum CoreError {
    /// A film triangle has (near) zero or negative reference area.
    #[error(
        "film triangle {index} is degenerate: reference area {area:e} m² (nodes {nodes:?}); \
         give three distinct, non-collinear reference points in counter-clockwise order"
    )]
    DegenerateTriangle {
        /// Triangle index.
        index: usize,
        /// Its nodes.
        nodes: [u32; 3],
        /// Signed reference area.
        area: f64,
    },
    /// A bar has zero or negative reference length.
    #[error("bar {index} has reference length {l0:e} m; give a positive unstressed length")]
    DegenerateBar {
        /// Bar index.
        index: usize,
        /// Its reference length.
        l0: f64,
    },
    /// An element refers to a node that does not exist.
    #[error("{kind} {index} refers to node {node}, but the model has {n_nodes} nodes")]
    BadNode {
        /// "film triangle", "bar", "node set 'top'", ...
        kind: String,
        /// Element or entry index.
        index: usize,
        /// The bad node.
        node: u32,
        /// How many nodes exist.
        n_nodes: usize,
    },
    /// An index into the film sections or tendons that does not exist.
    #[error("{kind} {index} uses {what} {value}, but only {count} are defined")]
    BadReference {
        /// Which element kind.
        kind: &'static str,
        /// Element index.
        index: usize,
        /// "film section", "tendon", "rigid body".
        what: &'static str,
        /// The value given.
        value: usize,
        /// How many exist.
        count: usize,
    },
    /// A physical parameter out of range.
    #[error("{field} = {value} is invalid: {reason}")]
    BadParameter {
        /// The parameter name, e.g. "film section 0: thickness".
        field: String,
        /// Its value.
        value: f64,
        /// What is allowed.
        reason: &'static str,
    },
    /// A named set that does not exist.
    #[error("no {kind} set named '{name}'; known sets: {known}")]
    UnknownSet {
        /// "node" or "triangle" or "bar".
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// The defined names, comma-separated.
        known: String,
    },
    /// Two constraints act on the same degree of freedom.
    #[error("node {node} is {first} and also {second}; release one of them first")]
    ConflictingConstraint {
        /// The node.
        node: u32,
        /// The first constraint.
        first: String,
        /// The second one.
        second: String,
    },
    /// A node is free but carries no mass (it would accelerate infinitely).
    #[error(
        "node {node} is free but has zero mass (not used by any element with density and no point \
         mass); constrain it or give it mass"
    )]
    MasslessNode {
        /// The node.
        node: u32,
    },
    /// The state diverged (NaN or inf in the positions).
    #[error(
        "step '{step}' diverged at time {time} s (iteration {iteration}): non-finite positions; \
         reduce the time-step safety factor or check the loads"
    )]
    Diverged {
        /// Step name.
        step: String,
        /// Time at divergence.
        time: f64,
        /// Iteration or increment.
        iteration: u64,
    },
    /// A quasi-static step did not reach its tolerance.
    #[error(
        "step '{step}' did not converge: relative out-of-balance force {residual:e} > tolerance \
         {tolerance:e} after {iterations} iterations (load increment {increment}); raise \
         max_iterations or check for a mechanism (unconstrained rigid-body motion, slack regions)"
    )]
    NotConverged {
        /// Step name.
        step: String,
        /// Relative residual reached.
        residual: f64,
        /// The tolerance.
        tolerance: f64,
        /// Iterations used.
        iterations: u64,
        /// Which load increment failed.
        increment: usize,
        /// The report of the step so far (the state is left where the relaxation stopped).
        report: Box<crate::solver::StepReport>,
    },
    /// The run was interrupted by an observer (Ctrl-C, KeyboardInterrupt).
    #[error(
        "interrupted by the user in step '{step}' after {iterations} iterations (step time {time} s); the result is incomplete"
    )]
    Interrupted {
        /// Step name.
        step: String,
        /// Time reached.
        time: f64,
        /// Iterations (relaxation) or time steps (explicit) the step had done.
        iterations: u64,
    },
    /// Writing output failed.
    #[error("output: {0}")]
    Output(String),
    /// Input the user named is unusable: a file that cannot be read, or an output folder that
    /// cannot be made.
    #[error("{file}: {message}")]
    Input {
        /// The file or folder.
        file: String,
        /// What is wrong (names the field / line).
        message: String,
    },
}

/// Result alias of the core crate.
pub type Result<T> = std::result::Result<T, CoreError>;
