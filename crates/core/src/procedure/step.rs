//! The step primitive every procedure is built from: a named interval of analysis time solved
//! either by explicit dynamics or by quasi-static relaxation. Loads and constraints live in the
//! [`crate::Simulation`] and can be changed between steps.

/// Settings of the explicit central-difference method (PROCEDURES.md §0).
#[derive(Clone, Debug, PartialEq)]
pub struct ExplicitSettings {
    /// Linear bulk-viscosity coefficient `b1` of this step (PROCEDURES.md §0 default 0.06; 0 for
    /// an undamped run). Also taken as the fraction of critical damping `ξ` of the highest mode
    /// in the stable step.
    pub bulk_viscosity: f64,
    /// Time-step safety factor on the element estimate `L_e/c_d·(√(1+ξ²) − ξ)`. 0.8: the
    /// element-by-element estimate is not a strict bound for a distorted mesh or for nodes
    /// shared by stiff bars and soft film; 0.8 left a margin in every run we made.
    pub safety: f64,
    /// Density (mass) scaling factor `s ≥ 1` on every nodal mass; raises the stable step by `√s`.
    /// Acceptable while the loading stays slow compared with the lowest period (the shear
    /// procedure chooses it so; see [`crate::procedure::shear`]).
    pub mass_scaling: f64,
    /// Use this time step instead of the stable estimate (it is not checked).
    pub dt: Option<f64>,
    /// Frames to emit over the step (evenly in time), plus the final one.
    pub frames: usize,
}

impl Default for ExplicitSettings {
    fn default() -> Self {
        ExplicitSettings {
            bulk_viscosity: 0.06,
            safety: 0.8,
            mass_scaling: 1.0,
            dt: None,
            frames: 20,
        }
    }
}

/// Which relaxation algorithm a quasi-static step uses. Serialised (summaries) and named
/// (CLI `--relaxation`, Python `relaxation=`) in kebab case: `"kinetic-damping"`, `"fire"`, `"lbfgs"`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Relaxation {
    /// Dynamic relaxation with fictitious masses and kinetic damping (velocities reset at each
    /// kinetic-energy peak, positions moved back to the peak).
    #[default]
    KineticDamping,
    /// FIRE (Bitzek et al. 2006) on the same fictitious masses.
    Fire,
    /// Preconditioned L-BFGS on the total potential with a line search on the residual's
    /// slope (`solver::lbfgs`); the preconditioner is the same fictitious masses.
    Lbfgs,
}

impl Relaxation {
    /// Every algorithm (the values the CLI's `--relaxation` and Python's `relaxation=` accept).
    pub const ALL: [Relaxation; 3] = [
        Relaxation::KineticDamping,
        Relaxation::Fire,
        Relaxation::Lbfgs,
    ];

    /// `"kinetic-damping"`, `"fire"` or `"lbfgs"` (the serialised name).
    pub fn name(self) -> &'static str {
        match self {
            Relaxation::KineticDamping => "kinetic-damping",
            Relaxation::Fire => "fire",
            Relaxation::Lbfgs => "lbfgs",
        }
    }

    /// The algorithm called `name` (see [`Relaxation::name`]), if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == name)
    }
}

/// Settings of the quasi-static relaxation (PROCEDURES.md §0).
#[derive(Clone, Debug, PartialEq)]
pub struct RelaxSettings {
    /// Algorithm.
    pub algorithm: Relaxation,
    /// Tolerance on the out-of-balance force norm relative to the applied-load norm (applied
    /// loads + reactions at constrained dofs); PROCEDURES.md §0 default 1e-6.
    pub tolerance: f64,
    /// Kinetic energy (with the fictitious masses) must also be below this fraction of the
    /// strain energy. 1e-8: at a relative residual of 1e-6 the ratio is ~1e-12, so this only
    /// rejects a state that is passing through equilibrium at speed.
    pub kinetic_fraction: f64,
    /// Iteration cap per load increment; exceeding it is reported as non-convergence.
    pub max_iterations: u64,
    /// Load increments: the step's interval is split into this many equal sub-intervals and
    /// equilibrium found at the end of each (amplitudes and material time evaluated there).
    pub increments: usize,
    /// Fictitious mass per node `m_i = mass_factor·R_i·Δt²` with `R_i` the largest Gershgorin row
    /// sum of the node's three rows and Δt = 1. The strict bound is 0.25; 0.375 = 1.5 × 0.25
    /// (the "one isotropic mass per node, ×1.5" of PROCEDURES.md §0), stable in every run.
    pub mass_factor: f64,
    /// Recompute the fictitious masses every this many iterations (at a velocity reset) so they
    /// follow the geometric stiffness as tension builds up.
    pub mass_update_interval: u64,
    /// Emit a frame every this many iterations (and at the end of each increment); at least 1.
    pub frame_every: u64,
    /// Kinetic damping only: every this many iterations, correct the state along the six rigid
    /// motions of the free nodes (`solver/rigid_modes.rs`); 0 (default): never. The slowest
    /// mode of a hull held at its fittings is a rigid motion of the whole film, which only the
    /// elements at the rims resist.
    pub rigid_mode_interval: u64,
}

impl Default for RelaxSettings {
    fn default() -> Self {
        RelaxSettings {
            algorithm: Relaxation::KineticDamping,
            tolerance: 1e-6,
            kinetic_fraction: 1e-8,
            max_iterations: 500_000,
            increments: 1,
            mass_factor: 0.375,
            mass_update_interval: 1000,
            frame_every: 2000,
            rigid_mode_interval: 0,
        }
    }
}

/// How a step is solved.
#[derive(Clone, Debug, PartialEq)]
pub enum Method {
    /// Explicit dynamics through the step's time.
    Explicit(ExplicitSettings),
    /// Static equilibrium at the end of each load increment.
    QuasiStatic(RelaxSettings),
}

impl Method {
    /// "explicit" or "quasi-static".
    pub fn name(&self) -> &'static str {
        match self {
            Method::Explicit(_) => "explicit",
            Method::QuasiStatic(_) => "quasi-static",
        }
    }
}

/// One analysis step.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Name for reports and recordings.
    pub name: String,
    /// Length of the step in analysis time, s (> 0 for explicit; may be 0 for quasi-static).
    pub duration: f64,
    /// Solution method.
    pub method: Method,
    /// Start a new pseudoelastic strain increment in every film element when the step starts
    /// (PHYSICS.md §4.5).
    pub begin_increment: bool,
    /// Start the step at rest (zero velocities): "converge at constant load" restarts.
    pub start_at_rest: bool,
    /// Self-contact on in this step (default true; only acts if the simulation has a contact
    /// stage, see `Simulation::enable_contact`).
    pub contact: bool,
}

impl Step {
    /// An explicit step.
    pub fn explicit(name: &str, duration: f64, settings: ExplicitSettings) -> Self {
        Step {
            name: name.into(),
            duration,
            method: Method::Explicit(settings),
            begin_increment: false,
            start_at_rest: false,
            contact: true,
        }
    }
    /// A quasi-static step.
    pub fn quasi_static(name: &str, duration: f64, settings: RelaxSettings) -> Self {
        Step {
            name: name.into(),
            duration,
            method: Method::QuasiStatic(settings),
            begin_increment: false,
            start_at_rest: true,
            contact: true,
        }
    }
    /// Builder: self-contact on or off in this step.
    pub fn with_contact(mut self, on: bool) -> Self {
        self.contact = on;
        self
    }
    /// Builder: begin a pseudoelastic increment at the start.
    pub fn with_increment(mut self) -> Self {
        self.begin_increment = true;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::Relaxation;

    #[test]
    fn relaxation_names_are_the_serialised_names_and_parse_back() {
        for r in Relaxation::ALL {
            let json = serde_json::to_value(r).unwrap();
            assert_eq!(json, serde_json::Value::String(r.name().into()));
            assert_eq!(Relaxation::from_name(r.name()), Some(r));
        }
        assert_eq!(Relaxation::from_name("Fire"), None);
    }
}
