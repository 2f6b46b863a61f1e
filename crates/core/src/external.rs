//! External loads: anything that adds forces given the current positions — gas pressure with a
//! vertical gradient, gravity, and also penalty self-contact (which reports itself as not an
//! applied load, so it does not enter the reference norm of the convergence test).
//!
//! Each load is attached to a [`crate::Simulation`] with an [`crate::Amplitude`]; the solver
//! passes the amplitude's value at the current time as `ctx.factor`. Implementations should be
//! deterministic for any thread count (see [`crate::solver::assembly::gather_triangle_forces`]
//! for the per-element-buffer + fixed-order gather pattern used by the film itself).

use crate::loads::TrianglePressure;
use crate::model::Model;
use crate::rigid::{BodyLoad, BodyState};

/// What a load sees when it is evaluated.
#[derive(Clone, Copy, Debug)]
pub struct LoadContext<'a> {
    /// The model.
    pub model: &'a Model,
    /// Analysis time, s.
    pub time: f64,
    /// The load's amplitude value at `time`.
    pub factor: f64,
    /// Current rigid-body states (for loads on fittings).
    pub bodies: &'a [BodyState],
}

/// A load contributor.
pub trait ExternalLoad: Send + Sync {
    /// A short name for reports.
    fn name(&self) -> &str;
    /// Add nodal forces (N) to `f` and forces/torques on rigid bodies to `body` (about each
    /// body's reference point). `f` and `body` already hold other loads' contributions: add, do
    /// not overwrite. `&mut self` lets a load keep scratch data (a contact BVH) between calls.
    fn add_forces(
        &mut self,
        ctx: &LoadContext<'_>,
        x: &[[f64; 3]],
        f: &mut [[f64; 3]],
        body: &mut [BodyLoad],
    );
    /// Potential energy of a conservative load (J), `None` if it has none. For a hydrostatic gas
    /// load this is `−∫Δp dV`; for gravity `−Σ m g·x`.
    fn potential(&self, _ctx: &LoadContext<'_>, _x: &[[f64; 3]]) -> Option<f64> {
        None
    }
    /// Whether the forces count as applied load in the reference norm of the relaxation's
    /// out-of-balance test (true for pressure and gravity, false for contact penalties).
    fn is_applied_load(&self) -> bool {
        true
    }
    /// The load's film-triangle part as a [`TrianglePressure`], for the force assembly to
    /// evaluate inside its element pass; `None` (the default) for a load without one. A load
    /// that returns `Some` must implement [`ExternalLoad::add_forces_except_triangles`].
    fn triangle_pressure(&self, _ctx: &LoadContext<'_>) -> Option<TrianglePressure<'_>> {
        None
    }
    /// Everything [`ExternalLoad::add_forces`] adds except the triangle part that
    /// [`ExternalLoad::triangle_pressure`] returned (the assembly has gathered that into `f`
    /// already). Called only for loads whose `triangle_pressure` is `Some`; the default, for
    /// loads without a triangle part, is never called.
    fn add_forces_except_triangles(
        &mut self,
        _ctx: &LoadContext<'_>,
        _x: &[[f64; 3]],
        _f: &mut [[f64; 3]],
        _body: &mut [BodyLoad],
    ) {
        unreachable!("{}: no triangle part to leave out", self.name())
    }
}

/// Gravity on the physical lumped masses of the nodes (film `ρtA0/3`, bars `μL0/2`, point
/// masses — PHYSICS.md §3, §5) and on the own masses of the rigid bodies.
#[derive(Clone, Copy, Debug)]
pub struct Gravity {
    /// Acceleration of gravity, m/s² (default `(0, 0, −9.80665)`).
    pub g: [f64; 3],
}

impl Default for Gravity {
    fn default() -> Self {
        Gravity {
            g: [0.0, 0.0, -9.80665],
        }
    }
}

impl ExternalLoad for Gravity {
    fn name(&self) -> &str {
        "gravity"
    }
    fn add_forces(
        &mut self,
        ctx: &LoadContext<'_>,
        _x: &[[f64; 3]],
        f: &mut [[f64; 3]],
        body: &mut [BodyLoad],
    ) {
        let g = [
            self.g[0] * ctx.factor,
            self.g[1] * ctx.factor,
            self.g[2] * ctx.factor,
        ];
        for (fi, &m) in f.iter_mut().zip(&ctx.model.node_mass) {
            for k in 0..3 {
                fi[k] += m * g[k];
            }
        }
        for (b, def) in body.iter_mut().zip(&ctx.model.bodies) {
            for k in 0..3 {
                b.force[k] += def.mass * g[k];
            }
        }
    }
    fn potential(&self, ctx: &LoadContext<'_>, x: &[[f64; 3]]) -> Option<f64> {
        let mut p = 0.0;
        for (xi, &m) in x.iter().zip(&ctx.model.node_mass) {
            p -= ctx.factor * m * (self.g[0] * xi[0] + self.g[1] * xi[1] + self.g[2] * xi[2]);
        }
        for (s, def) in ctx.bodies.iter().zip(&ctx.model.bodies) {
            let c = s.position;
            p -= ctx.factor * def.mass * (self.g[0] * c[0] + self.g[1] * c[1] + self.g[2] * c[2]);
        }
        Some(p)
    }
}
