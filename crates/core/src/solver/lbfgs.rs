//! Preconditioned L-BFGS on the total potential, with a line search on the residual alone
//! (PROCEDURES.md §0, "L-BFGS / nonlinear CG on the total potential"): the third quasi-static
//! algorithm beside kinetic damping and FIRE (`--relaxation lbfgs`).
//!
//! Unknowns: the free nodes' positions and each rigid body's translation and rotation vector;
//! the gradient of the potential is minus the residual `r` of `relax::residual` (zero at
//! constrained dofs, projected on planes, bodies' constrained axes zeroed).
//!
//! - **Direction** (Nocedal & Wright, Algorithm 7.4): the two-loop recursion over the last
//!   [`HISTORY`] pairs `sᵢ = xᵢ₊₁ − xᵢ`, `yᵢ = rᵢ − rᵢ₊₁`, with the initial inverse Hessian
//!   `H₀ = γ·P⁻¹`, `P` the diagonal of the fictitious masses divided by the mass factor (the
//!   Gershgorin row sums: an upper bound of each node's stiffness, so `P⁻¹r` is a safe Jacobi
//!   step), bodies' mass and inertia of the same masses, `γ = sᵀy / yᵀP⁻¹y` of the newest pair.
//!   A direction that is not downhill (`dᵀr ≤ 0`) drops the history and takes `P⁻¹r`.
//! - **Step cap.** `α ≤ 1`, and no free node moves more than [`CAP_FRACTION`] of its shortest
//!   incident reference edge in one step (with self-contact a node's gap is 0.2 × the
//!   smallest altitude of its triangles, a little less than that edge on well-shaped
//!   triangles, so a step crosses about half the gap, and the Verlet list's skin check sees
//!   every approach). A rigid body
//!   moves at most 10 × the smallest node cap and turns at most 0.01 rad per step (a fitting
//!   carries a ring of film and tendon ends; the bounds keep its move of the same order as
//!   theirs).
//! - **Line search without the potential.** The hull's potential with the pressure switched off
//!   below a height is not the integral of the applied forces, so the search uses the slope
//!   only: `σ(α) = dᵀr(x + αd)` (minus the slope of the potential). A step is accepted unless it
//!   overshoots the minimum along `d` badly, `σ(α) < −0.9·σ(0)` (the strong Wolfe curvature
//!   bound on that side); then the secant `α·σ(0)/(σ(0) − σ(α))` moves back, at most
//!   [`MAX_BACKTRACKS`] times. A pair with `sᵀy ≤ 0` (no positive curvature: slack film, a
//!   state flip) is not stored.
//!
//! Each residual evaluation is one iteration of the relaxation loop (so iteration counts compare
//! with kinetic damping's, one force evaluation each). All buffers are sized at the start of a
//! step; nothing is allocated in the loop.

use rayon::prelude::*;

use crate::procedure::step::RelaxSettings;
use crate::rigid::{AxisMotion, body_mass};
use crate::solver::Simulation;

/// Pairs kept: 5–20 is the usual range (Nocedal & Wright §7.2). On the 12×2 nasa-b1 clefting
/// test (contact off) 1, 4, 8 and 20 pairs took 53 600, 23 800, 14 500 and 14 300 seed
/// iterations; 8 is where more pairs stopped paying for their two-loop passes.
pub const HISTORY: usize = 8;

/// Largest move of a free node in one step, as a fraction of its shortest incident reference
/// edge (see the module docs: about half the self-contact gap).
pub const CAP_FRACTION: f64 = 0.1;

/// Secant moves back after an overshoot before the step is taken as it is.
pub const MAX_BACKTRACKS: u32 = 3;

/// Dofs per chunk of the parallel vector operations.
const CHUNK: usize = 4096;

/// The L-BFGS state of one quasi-static step (buffers sized once, in [`Lbfgs::new`]).
pub(crate) struct Lbfgs {
    n_node_dofs: usize,
    s: Vec<Vec<f64>>,
    y: Vec<Vec<f64>>,
    rho: Vec<f64>,
    a: Vec<f64>,
    len: usize,
    head: usize,
    /// Search direction.
    d: Vec<f64>,
    /// Residual at the point the current step started from.
    r0: Vec<f64>,
    /// Residual at the current point.
    r: Vec<f64>,
    /// Preconditioner of the node dofs, `1/P` per node.
    p_inv: Vec<f64>,
    /// Largest move per node in one step, m (0: tied or fixed).
    cap: Vec<f64>,
    /// Largest translation of a rigid body in one step: 10 × the smallest node cap, m.
    body_cap: f64,
    /// Per body: inverse mass and inverse inertia of the fictitious masses.
    body_p_inv: Vec<(f64, nalgebra::Matrix3<f64>)>,
    /// Per body: its 6 dofs' constrained flags.
    body_fixed: Vec<[bool; 6]>,
    /// Scratch for the body part of a move.
    body_d: Vec<([f64; 3], [f64; 3])>,
    /// Step length taken along `d` so far, and the slope `dᵀr₀` at its start.
    alpha: f64,
    sigma0: f64,
    backtracks: u32,
    pending: bool,
    /// One partial sum per chunk of the vector operations.
    partials: Vec<f64>,
}

/// Vectors shorter than this are handled on the calling thread: below it a parallel pass
/// costs more in thread hand-offs than it saves (measured on the 12×2 hull, 15 000 dofs,
/// where forty parallel passes per iteration doubled its time).
const PARALLEL_MIN: usize = 1 << 15;

/// `aᵀb`, summed per chunk into `partials` and then in order (the same bits for any thread
/// count, in either branch).
fn dot(a: &[f64], b: &[f64], partials: &mut [f64]) -> f64 {
    let chunk = |(p, (x, y)): (&mut f64, (&[f64], &[f64]))| *p = dot_lanes(x, y);
    if a.len() < PARALLEL_MIN {
        partials
            .iter_mut()
            .zip(a.chunks(CHUNK).zip(b.chunks(CHUNK)))
            .for_each(chunk);
    } else {
        partials
            .par_iter_mut()
            .zip(a.par_chunks(CHUNK).zip(b.par_chunks(CHUNK)))
            .for_each(chunk);
    }
    partials.iter().sum()
}

/// `xᵀy` in eight independent sums (a single running sum waits on each addition's latency;
/// eight let the additions overlap and vectorise), combined in a fixed order.
fn dot_lanes(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let xs = x.chunks_exact(8);
    let ys = y.chunks_exact(8);
    let (xr, yr) = (xs.remainder(), ys.remainder());
    for (a, b) in xs.zip(ys) {
        for l in 0..8 {
            acc[l] += a[l] * b[l];
        }
    }
    let mut tail = 0.0;
    for (a, b) in xr.iter().zip(yr) {
        tail += a * b;
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + tail
}

/// `y += c·x`.
fn axpy(c: f64, x: &[f64], y: &mut [f64]) {
    let chunk = |(yc, xc): (&mut [f64], &[f64])| {
        for (p, q) in yc.iter_mut().zip(xc) {
            *p += c * q;
        }
    };
    if y.len() < PARALLEL_MIN {
        y.chunks_mut(CHUNK).zip(x.chunks(CHUNK)).for_each(chunk);
    } else {
        y.par_chunks_mut(CHUNK)
            .zip(x.par_chunks(CHUNK))
            .for_each(chunk);
    }
}

/// The shortest reference edge (film triangle edge or bar) at each node; infinite at a node
/// with none. The step caps of L-BFGS and of the rigid-mode correction are a fraction of it.
pub(crate) fn shortest_incident_edges(model: &crate::model::Model) -> Vec<f64> {
    let mut h = vec![f64::INFINITY; model.n_nodes()];
    let tri = &model.triangles;
    for (c, xy) in tri.nodes.iter().zip(&tri.ref_xy) {
        for k in 0..3 {
            let (i, j) = (c[k] as usize, c[(k + 1) % 3] as usize);
            let (p, q) = (xy[k], xy[(k + 1) % 3]);
            let l = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
            h[i] = h[i].min(l);
            h[j] = h[j].min(l);
        }
    }
    for (c, &l) in model.bars.nodes.iter().zip(&model.bars.l0) {
        for &i in c {
            h[i as usize] = h[i as usize].min(l);
        }
    }
    h
}

impl Lbfgs {
    pub(crate) fn new(sim: &Simulation) -> Lbfgs {
        let nn = sim.model.n_nodes();
        let nb = sim.model.bodies.len();
        let n = 3 * nn + 6 * nb;
        let h = shortest_incident_edges(&sim.model);
        let cap: Vec<f64> = h
            .iter()
            .enumerate()
            .map(|(a, &l)| {
                if sim.ws.mask[a] & 16 != 0 || !l.is_finite() {
                    0.0
                } else {
                    CAP_FRACTION * l
                }
            })
            .collect();
        let body_cap = 10.0
            * cap
                .iter()
                .copied()
                .filter(|&c| c > 0.0)
                .fold(f64::INFINITY, f64::min);
        let body_fixed = sim
            .constraints
            .bodies
            .iter()
            .map(|c| {
                let mut f = [false; 6];
                for k in 0..3 {
                    f[k] = !matches!(c.translation[k], AxisMotion::Free);
                    f[3 + k] = !matches!(c.rotation[k], AxisMotion::Free);
                }
                f
            })
            .collect();
        Lbfgs {
            n_node_dofs: 3 * nn,
            s: vec![vec![0.0; n]; HISTORY],
            y: vec![vec![0.0; n]; HISTORY],
            rho: vec![0.0; HISTORY],
            a: vec![0.0; HISTORY],
            len: 0,
            head: 0,
            d: vec![0.0; n],
            r0: vec![0.0; n],
            r: vec![0.0; n],
            p_inv: vec![0.0; nn],
            cap,
            body_cap,
            body_p_inv: vec![(0.0, nalgebra::Matrix3::zeros()); nb],
            body_fixed,
            body_d: vec![([0.0; 3], [0.0; 3]); nb],
            alpha: 0.0,
            sigma0: 0.0,
            backtracks: 0,
            pending: false,
            partials: vec![0.0; n.div_ceil(CHUNK)],
        }
    }

    /// Forget the history and any step in progress (a new load increment moved the targets).
    pub(crate) fn restart(&mut self) {
        self.len = 0;
        self.head = 0;
        self.pending = false;
    }

    /// Take the preconditioner from the current fictitious masses (`ws.mass / mass_factor`).
    pub(crate) fn set_preconditioner(&mut self, sim: &Simulation, set: &RelaxSettings) {
        for (p, &m) in self.p_inv.iter_mut().zip(&sim.ws.mass) {
            *p = set.mass_factor / m;
        }
        for (b, def) in sim.model.bodies.iter().enumerate() {
            let bm = body_mass(def, &sim.state.bodies[b], &sim.state.x, &sim.ws.mass, 0.0);
            let inv_i = bm
                .inertia
                .try_inverse()
                .unwrap_or_else(nalgebra::Matrix3::zeros);
            self.body_p_inv[b] = (set.mass_factor / bm.mass, set.mass_factor * inv_i);
        }
    }

    /// `out = P⁻¹·v` (nodes diagonal, bodies their inverse mass and inertia, constrained body
    /// axes zero).
    fn precondition(&self, v: &[f64], out: &mut [f64], scale: f64) {
        let nd = self.n_node_dofs;
        let p_inv = &self.p_inv;
        out[..nd]
            .par_chunks_mut(3 * 1024)
            .zip(v[..nd].par_chunks(3 * 1024))
            .enumerate()
            .for_each(|(ci, (oc, vc))| {
                let base = ci * 1024;
                for k in 0..oc.len() {
                    oc[k] = scale * p_inv[base + k / 3] * vc[k];
                }
            });
        for (b, (im, ii)) in self.body_p_inv.iter().enumerate() {
            let o = nd + 6 * b;
            let t = nalgebra::Vector3::new(v[o + 3], v[o + 4], v[o + 5]);
            let w = ii * t;
            for k in 0..3 {
                out[o + k] = scale * im * v[o + k];
                out[o + 3 + k] = scale * w[k];
            }
            for k in 0..6 {
                if self.body_fixed[b][k] {
                    out[o + k] = 0.0;
                }
            }
        }
    }

    /// The flat residual: `relax::residual` has already zeroed the constrained dofs, the tied
    /// nodes and the bodies' constrained axes, so this is a copy.
    fn load_residual(&mut self, sim: &Simulation, body_r: &[([f64; 3], [f64; 3])]) {
        let nd = self.n_node_dofs;
        self.r[..nd].copy_from_slice(sim.ws.resid.as_flattened());
        for (b, (f, t)) in body_r.iter().enumerate() {
            let o = nd + 6 * b;
            self.r[o..o + 3].copy_from_slice(f);
            self.r[o + 3..o + 6].copy_from_slice(t);
        }
    }

    /// Move by `h·d`: nodes through `state.v` (used as the direction's slot; the relaxation
    /// stops the state at the end of an increment), bodies rigidly with their tied nodes.
    fn move_by(&mut self, sim: &mut Simulation, h: f64) {
        let nd = self.n_node_dofs;
        let d = &self.d;
        sim.state.v.as_flattened_mut().copy_from_slice(&d[..nd]);
        for (b, (v, w)) in self.body_d.iter_mut().enumerate() {
            let o = nd + 6 * b;
            v.copy_from_slice(&d[o..o + 3]);
            w.copy_from_slice(&d[o + 3..o + 6]);
        }
        super::relax::move_all(sim, &self.body_d, h);
    }

    /// One iteration, given the residual `ws.resid`/`body_r` at the current state: either a
    /// move back along the current step (overshoot), or the step accepted, the history
    /// updated and the next step taken.
    pub(crate) fn iterate(&mut self, sim: &mut Simulation, body_r: &[([f64; 3], [f64; 3])]) {
        self.load_residual(sim, body_r);
        if self.pending {
            let sigma = dot(&self.d, &self.r, &mut self.partials);
            if sigma < -0.9 * self.sigma0 && self.backtracks < MAX_BACKTRACKS {
                let a_new = self.alpha * self.sigma0 / (self.sigma0 - sigma);
                let back = a_new - self.alpha;
                self.alpha = a_new;
                self.backtracks += 1;
                self.move_by(sim, back);
                return;
            }
            // accept: s = α·d, y = r₀ − r
            let slot = self.head;
            let alpha = self.alpha;
            {
                let (s, y) = (&mut self.s[slot], &mut self.y[slot]);
                let (d, r0, r) = (&self.d, &self.r0, &self.r);
                s.par_chunks_mut(CHUNK)
                    .zip(y.par_chunks_mut(CHUNK))
                    .enumerate()
                    .for_each(|(ci, (sc, yc))| {
                        let base = ci * CHUNK;
                        for k in 0..sc.len() {
                            sc[k] = alpha * d[base + k];
                            yc[k] = r0[base + k] - r[base + k];
                        }
                    });
            }
            let sy = dot(&self.s[slot], &self.y[slot], &mut self.partials);
            if sy > 0.0 {
                self.rho[slot] = 1.0 / sy;
                self.head = (self.head + 1) % HISTORY;
                self.len = (self.len + 1).min(HISTORY);
            }
        }
        self.pending = false;
        self.direction();
        let mut sigma0 = dot(&self.d, &self.r, &mut self.partials);
        if !(sigma0 > 0.0) {
            // not downhill: forget the history, take the preconditioned residual
            self.len = 0;
            self.head = 0;
            let (r, mut d) = (std::mem::take(&mut self.r), std::mem::take(&mut self.d));
            self.precondition(&r, &mut d, 1.0);
            self.r = r;
            self.d = d;
            sigma0 = dot(&self.d, &self.r, &mut self.partials);
            if !(sigma0 > 0.0) {
                return;
            }
        }
        // α = 1, capped so no free node moves more than its cap
        let nd = self.n_node_dofs;
        let (d, cap) = (&self.d, &self.cap);
        let ratio = d[..nd]
            .par_chunks(3 * 1024)
            .enumerate()
            .map(|(ci, dc)| {
                let base = ci * 1024;
                let mut worst: f64 = 0.0;
                for k in 0..dc.len() / 3 {
                    let c = cap[base + k];
                    if c > 0.0 {
                        let l = (dc[3 * k].powi(2) + dc[3 * k + 1].powi(2) + dc[3 * k + 2].powi(2))
                            .sqrt();
                        worst = worst.max(l / c);
                    }
                }
                worst
            })
            .reduce(|| 0.0, f64::max);
        let mut alpha: f64 = if ratio > 1.0 { 1.0 / ratio } else { 1.0 };
        // bodies: translation within `body_cap`, rotation within 0.01 rad
        for b in 0..self.body_d.len() {
            let o = nd + 6 * b;
            let t = (d[o].powi(2) + d[o + 1].powi(2) + d[o + 2].powi(2)).sqrt();
            if alpha * t > self.body_cap {
                alpha = self.body_cap / t;
            }
            let w = (d[o + 3].powi(2) + d[o + 4].powi(2) + d[o + 5].powi(2)).sqrt();
            if alpha * w > 0.01 {
                alpha = 0.01 / w;
            }
        }
        self.r0.copy_from_slice(&self.r);
        self.sigma0 = sigma0;
        self.alpha = alpha;
        self.backtracks = 0;
        self.pending = true;
        self.move_by(sim, alpha);
    }

    /// `d = H·r` by the two-loop recursion.
    fn direction(&mut self) {
        let mut q = std::mem::take(&mut self.d);
        q.copy_from_slice(&self.r);
        let newest = (self.head + HISTORY - 1) % HISTORY;
        for k in 0..self.len {
            let i = (self.head + HISTORY - 1 - k) % HISTORY;
            self.a[i] = self.rho[i] * dot(&self.s[i], &q, &mut self.partials);
            axpy(-self.a[i], &self.y[i], &mut q);
        }
        // γ = sᵀy / yᵀP⁻¹y of the newest pair (1 without history)
        let mut z = std::mem::take(&mut self.r0);
        let gamma = if self.len > 0 {
            self.precondition(&self.y[newest], &mut z, 1.0);
            let ypy = dot(&self.y[newest], &z, &mut self.partials);
            if ypy > 0.0 {
                1.0 / (self.rho[newest] * ypy)
            } else {
                1.0
            }
        } else {
            1.0
        };
        self.precondition(&q, &mut z, gamma);
        for k in (0..self.len).rev() {
            let i = (self.head + HISTORY - 1 - k) % HISTORY;
            let b = self.rho[i] * dot(&self.y[i], &z, &mut self.partials);
            axpy(self.a[i] - b, &self.s[i], &mut z);
        }
        // z is the direction; q's buffer becomes r0's (overwritten before the next use)
        self.d = z;
        self.r0 = q;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vectors(n: usize) -> (Vec<f64>, Vec<f64>) {
        let a = (0..n)
            .map(|i| ((i * 7919) % 1013) as f64 * 1e-3 - 0.5)
            .collect();
        let b = (0..n)
            .map(|i| ((i * 104_729) % 997) as f64 * 1e-2 - 4.0)
            .collect();
        (a, b)
    }

    /// Both branches (short vectors on the calling thread, long ones in parallel) give the
    /// same bits for one and two threads, and the dot product of a naive sum to rounding.
    #[test]
    fn vector_operations_give_the_same_bits_for_any_thread_count() {
        for n in [1000, 3 * PARALLEL_MIN + 17] {
            let (a, b) = vectors(n);
            let naive: f64 = a.iter().zip(&b).map(|(x, y)| x * y).sum();
            let run = |threads: usize| {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                pool.install(|| {
                    let mut partials = vec![0.0; n.div_ceil(CHUNK)];
                    let d = dot(&a, &b, &mut partials);
                    let mut y = b.clone();
                    axpy(0.37, &a, &mut y);
                    (d, y)
                })
            };
            let (d1, y1) = run(1);
            let (d2, y2) = run(2);
            assert_eq!(d1.to_bits(), d2.to_bits(), "n = {n}");
            assert!(y1.iter().zip(&y2).all(|(p, q)| p.to_bits() == q.to_bits()));
            assert!((d1 - naive).abs() <= 1e-12 * a.len() as f64 * naive.abs().max(1.0));
            assert!((y1[5] - (b[5] + 0.37 * a[5])).abs() < 1e-15 * b[5].abs().max(1.0));
        }
    }
}
