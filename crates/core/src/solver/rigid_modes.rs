//! A coarse correction of kinetic damping along the six rigid motions of the free nodes
//! (`RelaxSettings::rigid_mode_interval`).
//!
//! **Why.** Kinetic damping takes a mode of stiffness `k` and fictitious mass `m` in about
//! `1/√(k/m)` iterations. A rigid motion of the whole film is resisted only where the film
//! meets what holds it (a fitting's rim, a pinned patch), while its mass is every node's: it is
//! the slowest mode there is. On the thesis nasa-b1 clefting test's release, 96–100% of the
//! motion through one 18 000-iteration plateau of the residual was a rigid rotation of the whole
//! hull about its axis (the top fitting's rotations are free), at the same rate at every height
//! (docs/PERFORMANCE.md, "The release's twist").
//!
//! **What.** Every `interval` iterations, when at least [`RIGID_SHARE`] of the kinetic energy is
//! in the rigid motions, with `Φ` the six rigid motions about the free nodes' centroid `c` —
//! translations `e_k`, rotations `e_k × (x − c)`; a body axis left free by its constraint takes
//! the same motion at the body's reference point and its tied nodes follow; a constrained node
//! or axis does not move —
//! 1. `g = Φᵀr`, the residual's generalised forces (force and torque about `c`);
//! 2. `K_c = −∂(Φᵀr)/∂q` by forward differences, one force evaluation per motion, each moving
//!    no node further than [`FD_STEP`];
//! 3. `δq = K_s⁺ g` over the eigenpairs of the symmetric part `K_s` whose eigenvalue is
//!    positive (a motion the loads push on without stiffness, or one that is unstable, is left
//!    to kinetic damping); if it would move a node further than a tenth of the shortest
//!    reference edge at a free node (the step cap of L-BFGS), nothing is done: a large rigid
//!    motion is one kinetic damping's momentum is making (nasa-b1's seed tilting about `F`),
//!    and a step cut down to the cap only interrupted it (the 12×2 seed took 32 807 iterations
//!    against 22 360);
//! 4. the finite rigid move (rotations exact, not to first order) is kept if it lowers `‖g‖`
//!    (translations in N, rotations in N·m over the free nodes' largest distance from `c`, so
//!    both count alike) and does not raise the whole free residual's norm more than
//!    [`RESIDUAL_GROWTH`]-fold, else undone (positions and bodies restored bit for bit, so an
//!    undone correction leaves the relaxation's path as it was);
//! 5. when kept, the velocities lose their component along `Φ` in the mass
//!    metric (the motion the correction has just made would otherwise carry on past the
//!    equilibrium), and the kinetic-energy peak search starts again.
//!
//! The correction is a Galerkin (Rayleigh–Ritz) step on a six-dimensional subspace: on a linear
//! problem with symmetric positive stiffness it lowers the potential. It costs eight force
//! evaluations when tried and one pass over the nodes when not, so with an interval of 1 000
//! iterations under 1% of a step. It allocates only in [`RigidModes::new`], at the start of a
//! step. It is deterministic, so the bits do not depend on the thread count.

use nalgebra::{Matrix3, Matrix6, SymmetricEigen, Vector3, Vector6};
use rayon::prelude::*;

use crate::rigid::{AxisMotion, BodyState, body_mass, place_tied_nodes};
use crate::solver::assembly::NODE_CHUNK;
use crate::solver::relax::rotate;
use crate::solver::{RigidCorrections, Simulation};
use crate::vec3::{cross, dot};

/// Largest node displacement of one finite-difference probe, m. 10 µm: far below the film's
/// element sizes (≥ 7 mm at the fittings at thesis resolution) and the contact gaps (≥ 1 mm),
/// so the probe stays in the linear range, and far above the round-off of positions of tens of
/// metres (1e-14 m).
pub const FD_STEP: f64 = 1e-5;

/// A correction is undone if it multiplies the free residual's norm by more than this. 1 000:
/// the thesis release's kept corrections raised the norm 20–66-fold and shortened the release
/// (where that residual sat was not traced; a rigid move of the free film strains the film
/// between it and a held rim, whose stiff local modes kinetic damping settles quickly). With a
/// bound of 2 every one of them was undone (80 747 iterations, as without). The bound only
/// undoes a move that wrecks the state.
pub const RESIDUAL_GROWTH: f64 = 1e3;

/// The correction is tried only when at least this share of the kinetic energy (fictitious
/// masses) is in the rigid motions. 0.5: then the rigid motions are most of what is moving. In the
/// thesis release the share stays at 0.00–0.23 through the deployment and rises past 0.9 in the
/// twist plateau; there kinetic damping's momentum is doing the work, and an earlier build that
/// corrected at every interval (and took the velocities' rigid part out each time) stopped it:
/// that release missed 1e-6 by three orders in 150 000 iterations. Against 0.9 the gate of
/// 0.5 starts on the plateau a few intervals sooner (release 69 604 iterations against 73 304).
pub const RIGID_SHARE: f64 = 0.5;

/// Per-body generalised motion of a mode: `(δp, δω)`.
type BodyMotion = ([f64; 3], [f64; 3]);

/// Scratch and counters of the correction over one relaxation step.
pub(crate) struct RigidModes {
    x_base: Vec<[f64; 3]>,
    bodies_base: Vec<BodyState>,
    /// Largest node displacement of a correction that is tried, m: [`crate::solver::lbfgs::CAP_FRACTION`]
    /// of the shortest reference edge at a free node (film or bar), the step cap of L-BFGS. A
    /// rigid motion distorts only the elements between free and held nodes, and the shortest
    /// of those bounds how far it may go in one step.
    cap: f64,
    /// Corrections kept, undone, and not tried (the motion was not mostly rigid, or at rest).
    kept: u64,
    skipped: u64,
    undone: u64,
}

/// Displacement of point `p` in the rigid motion `q = (t, w)` about `c`: `t + w × (p − c)`.
fn motion_at(q: &Vector6<f64>, p: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let w = [q[3], q[4], q[5]];
    let r = cross(w, [p[0] - c[0], p[1] - c[1], p[2] - c[2]]);
    [q[0] + r[0], q[1] + r[1], q[2] + r[2]]
}

/// Displacement of point `p` in unit mode `k` (0–2 translations, 3–5 rotations) about `c`.
fn mode_at(k: usize, p: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let mut q = Vector6::zeros();
    q[k] = 1.0;
    motion_at(&q, p, c)
}

impl RigidModes {
    /// What the corrections of the step did so far.
    pub(crate) fn report(&self) -> RigidCorrections {
        RigidCorrections {
            kept: self.kept,
            undone: self.undone,
            skipped: self.skipped,
        }
    }

    /// Scratch for `sim`, whose masks must be compiled (`Simulation::compile_masks`).
    pub(crate) fn new(sim: &Simulation) -> Self {
        let h = crate::solver::lbfgs::shortest_incident_edges(&sim.model);
        let shortest = h
            .iter()
            .zip(&sim.ws.mask)
            .filter(|&(_, &m)| m == 0)
            .fold(f64::INFINITY, |s, (&l, _)| s.min(l));
        RigidModes {
            x_base: vec![[0.0; 3]; sim.model.n_nodes()],
            bodies_base: sim.state.bodies.clone(),
            cap: crate::solver::lbfgs::CAP_FRACTION * shortest,
            kept: 0,
            undone: 0,
            skipped: 0,
        }
    }

    /// The free nodes' centroid and their largest distance from it.
    fn centre(sim: &Simulation) -> ([f64; 3], f64, usize) {
        let mask = &sim.ws.mask;
        let mut c = [0.0; 3];
        let mut n = 0usize;
        for (a, x) in sim.state.x.iter().enumerate() {
            if mask[a] == 0 {
                for d in 0..3 {
                    c[d] += x[d];
                }
                n += 1;
            }
        }
        if n == 0 {
            return (c, 0.0, 0);
        }
        for v in &mut c {
            *v /= n as f64;
        }
        let mut l2: f64 = 0.0;
        for (a, x) in sim.state.x.iter().enumerate() {
            if mask[a] == 0 {
                let d = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
                l2 = l2.max(dot(d, d));
            }
        }
        (c, l2.sqrt(), n)
    }

    /// Body `b`'s motion in the rigid motion `q` about `c`, its constrained axes left out.
    fn body_motion(
        sim: &Simulation,
        b: usize,
        base: &BodyState,
        q: &Vector6<f64>,
        c: [f64; 3],
    ) -> BodyMotion {
        let con = &sim.constraints.bodies[b];
        let mut dp = motion_at(q, base.position, c);
        let mut dw = [q[3], q[4], q[5]];
        for k in 0..3 {
            if !matches!(con.translation[k], AxisMotion::Free) {
                dp[k] = 0.0;
            }
            if !matches!(con.rotation[k], AxisMotion::Free) {
                dw[k] = 0.0;
            }
        }
        (dp, dw)
    }

    /// Positions = the base moved by the finite rigid motion `q`: `p ↦ c + t + R(w)(p − c)` for
    /// the free nodes (exactly, not to first order: a taut film strained by the second-order
    /// error of `w × (p − c)` over a metre would carry forces larger than the residual being
    /// corrected), the bodies likewise on their free axes (rotation `R(w)` on the free rotation
    /// axes), tied nodes placed.
    fn apply(&self, sim: &mut Simulation, q: &Vector6<f64>, c: [f64; 3]) {
        let rot = *nalgebra::Rotation3::new(Vector3::new(q[3], q[4], q[5])).matrix();
        let t = [q[0], q[1], q[2]];
        let moved = |p: [f64; 3]| {
            let y = rot * Vector3::new(p[0] - c[0], p[1] - c[1], p[2] - c[2]);
            [c[0] + t[0] + y[0], c[1] + t[1] + y[1], c[2] + t[2] + y[2]]
        };
        let Simulation { state, ws, .. } = sim;
        let mask = &ws.mask;
        let base = &self.x_base;
        state
            .x
            .par_chunks_mut(NODE_CHUNK)
            .enumerate()
            .for_each(|(ci, xc)| {
                let first = ci * NODE_CHUNK;
                for (k, x) in xc.iter_mut().enumerate() {
                    let a = first + k;
                    if mask[a] == 0 {
                        *x = moved(base[a]);
                    }
                }
            });
        for b in 0..sim.model.bodies.len() {
            let base = self.bodies_base[b];
            let con = sim.constraints.bodies[b].clone();
            let p = moved(base.position);
            let mut w = [q[3], q[4], q[5]];
            let bs = &mut sim.state.bodies[b];
            *bs = base;
            for k in 0..3 {
                if matches!(con.translation[k], AxisMotion::Free) {
                    bs.position[k] = p[k];
                }
                if !matches!(con.rotation[k], AxisMotion::Free) {
                    w[k] = 0.0;
                }
            }
            rotate(bs, &Vector3::from(w));
            let Simulation { model, state, .. } = sim;
            place_tied_nodes(
                &model.bodies[b],
                &state.bodies[b],
                &model.x0,
                &mut state.x,
                &mut state.v,
            );
        }
    }

    /// `g_k = Φ_kᵀ r`: the free nodes' residual and the bodies' force and torque (constrained
    /// axes already zero in `body_r`) against each unit motion about `c` at the base positions.
    fn generalised(&self, sim: &Simulation, body_r: &[BodyMotion], c: [f64; 3]) -> Vector6<f64> {
        let mask = &sim.ws.mask;
        let resid = &sim.ws.resid;
        let base = &self.x_base;
        let mut g = [0.0f64; 6];
        // f = Σ r_i, t = Σ (x_i − c) × r_i: the generalised forces of translations and rotations
        for (a, r) in resid.iter().enumerate() {
            if mask[a] == 0 {
                let p = base[a];
                let t = cross([p[0] - c[0], p[1] - c[1], p[2] - c[2]], *r);
                for d in 0..3 {
                    g[d] += r[d];
                    g[3 + d] += t[d];
                }
            }
        }
        let mut g = Vector6::from(g);
        for (b, (f, t)) in body_r.iter().enumerate() {
            let base = &self.bodies_base[b];
            for k in 0..6 {
                let (dp, dw) = Self::body_motion(sim, b, base, &unit(k), c);
                g[k] += dot(*f, dp) + dot(*t, dw);
            }
        }
        g
    }

    /// One correction (module docs). `residual` evaluates the forces at the current positions
    /// into `ws.resid` and `body_r` and returns the free residual's squared norm. Returns
    /// whether the move was kept.
    pub(crate) fn correct(
        &mut self,
        sim: &mut Simulation,
        body_r: &mut [BodyMotion],
        body_v: &mut [BodyMotion],
        residual: &mut dyn FnMut(&mut Simulation, &mut [BodyMotion]) -> f64,
    ) -> bool {
        let (c, reach, n_free) = Self::centre(sim);
        let cap = self.cap;
        let share = if n_free == 0 || !(reach > 0.0) || !(cap > 0.0 && cap.is_finite()) {
            None
        } else {
            Self::rigid_velocity(sim, body_v, c)
        };
        // at rest (just after a kinetic-energy peak) there is no motion to judge
        let Some((v_rigid, _)) = share.filter(|&(_, share)| share >= RIGID_SHARE) else {
            self.skipped += 1;
            return false;
        };
        self.x_base.copy_from_slice(&sim.state.x);
        self.bodies_base.copy_from_slice(&sim.state.bodies);
        let r2_base = residual(sim, body_r);
        let g = self.generalised(sim, body_r, c);
        // unit motions scaled so that no node moves further than FD_STEP
        let scale = |k: usize| if k < 3 { FD_STEP } else { FD_STEP / reach };
        let mut kc = Matrix6::zeros();
        for k in 0..6 {
            let h = scale(k);
            self.apply(sim, &(h * unit(k)), c);
            residual(sim, body_r);
            let gk = self.generalised(sim, body_r, c);
            kc.set_column(k, &(-(gk - g) / h));
        }
        let ks = 0.5 * (kc + kc.transpose());
        let eig = SymmetricEigen::new(ks);
        let lmax = eig.eigenvalues.iter().fold(0.0f64, |m, &l| m.max(l.abs()));
        let mut dq = Vector6::zeros();
        for (i, &l) in eig.eigenvalues.iter().enumerate() {
            if l > 1e-12 * lmax {
                let v = eig.eigenvectors.column(i);
                dq += v * (v.dot(&g) / l);
            }
        }
        // largest node displacement of the move ≤ |t| + |w|·reach
        let t = Vector3::new(dq[0], dq[1], dq[2]).norm();
        let w = Vector3::new(dq[3], dq[4], dq[5]).norm();
        let largest = t + w * reach;
        if !(largest.is_finite()) || largest == 0.0 {
            self.restore(sim);
            self.undone += 1;
            return false;
        }
        if largest > cap {
            // a large rigid motion is one kinetic damping's momentum is making (the seed's tilt):
            // a capped step would only interrupt it
            self.restore(sim);
            self.undone += 1;
            return false;
        }
        self.apply(sim, &dq, c);
        let r2_new = residual(sim, body_r);
        let g_new = self.generalised(sim, body_r, c);
        let weigh = |g: &Vector6<f64>| {
            (g[0] * g[0] + g[1] * g[1] + g[2] * g[2])
                + (g[3] * g[3] + g[4] * g[4] + g[5] * g[5]) / (reach * reach)
        };
        if weigh(&g_new) < weigh(&g) && r2_new <= RESIDUAL_GROWTH * RESIDUAL_GROWTH * r2_base {
            Self::remove_velocity(sim, body_v, c, &v_rigid);
            self.kept += 1;
            true
        } else {
            self.restore(sim);
            self.undone += 1;
            false
        }
    }

    fn restore(&self, sim: &mut Simulation) {
        sim.state.x.copy_from_slice(&self.x_base);
        sim.state.bodies.copy_from_slice(&self.bodies_base);
    }

    /// The rigid part of the velocities: `a` with `(ΦᵀMΦ) a = ΦᵀM v` over the free nodes
    /// (fictitious masses) and the bodies (their mass and inertia), `Φ` at the current
    /// positions, and its share of the kinetic energy, `½ aᵀΦᵀMv / KE`. `None` without kinetic
    /// energy or with a singular `ΦᵀMΦ`.
    fn rigid_velocity(
        sim: &Simulation,
        body_v: &[BodyMotion],
        c: [f64; 3],
    ) -> Option<(Vector6<f64>, f64)> {
        let mask = &sim.ws.mask;
        let mass = &sim.ws.mass;
        let mut mm = Matrix6::zeros();
        let mut mv = Vector6::zeros();
        let mut ke = 0.0;
        for (a, x) in sim.state.x.iter().enumerate() {
            if mask[a] != 0 {
                continue;
            }
            let phi: [[f64; 3]; 6] = std::array::from_fn(|k| mode_at(k, *x, c));
            let v = sim.state.v[a];
            ke += 0.5 * mass[a] * dot(v, v);
            for j in 0..6 {
                mv[j] += mass[a] * dot(phi[j], v);
                for k in j..6 {
                    mm[(j, k)] += mass[a] * dot(phi[j], phi[k]);
                }
            }
        }
        for (b, def) in sim.model.bodies.iter().enumerate() {
            let bs = sim.state.bodies[b];
            let bm = body_mass(def, &bs, &sim.state.x, mass, 0.0);
            let phi: [BodyMotion; 6] =
                std::array::from_fn(|k| Self::body_motion(sim, b, &bs, &unit(k), c));
            let (v, w) = body_v[b];
            let inertia: Matrix3<f64> = bm.inertia;
            let iw = inertia * Vector3::from(w);
            ke += 0.5 * bm.mass * dot(v, v) + 0.5 * dot(iw.into(), w);
            for j in 0..6 {
                let iw_j = inertia * Vector3::from(phi[j].1);
                mv[j] += bm.mass * dot(phi[j].0, v) + dot(iw_j.into(), w);
                for k in j..6 {
                    mm[(j, k)] += bm.mass * dot(phi[j].0, phi[k].0) + dot(iw_j.into(), phi[k].1);
                }
            }
        }
        for j in 0..6 {
            for k in 0..j {
                mm[(j, k)] = mm[(k, j)];
            }
        }
        if !(ke > 0.0) {
            return None;
        }
        let coef = mm.cholesky()?.solve(&mv);
        Some((coef, 0.5 * coef.dot(&mv) / ke))
    }

    /// `v ← v − Φ a` over the free nodes and the bodies' free axes.
    fn remove_velocity(
        sim: &mut Simulation,
        body_v: &mut [BodyMotion],
        c: [f64; 3],
        coef: &Vector6<f64>,
    ) {
        let Simulation { state, ws, .. } = sim;
        for (a, (x, v)) in state.x.iter().zip(state.v.iter_mut()).enumerate() {
            if ws.mask[a] != 0 {
                continue;
            }
            let u = motion_at(coef, *x, c);
            for d in 0..3 {
                v[d] -= u[d];
            }
        }
        for b in 0..sim.model.bodies.len() {
            let bs = sim.state.bodies[b];
            let (dp, dw) = Self::body_motion(sim, b, &bs, coef, c);
            let (v, w) = &mut body_v[b];
            for k in 0..3 {
                v[k] -= dp[k];
                w[k] -= dw[k];
            }
        }
    }
}

fn unit(k: usize) -> Vector6<f64> {
    let mut q = Vector6::zeros();
    q[k] = 1.0;
    q
}
