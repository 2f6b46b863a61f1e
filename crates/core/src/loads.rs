//! Balloon loads (PHYSICS.md §7): the hydrostatic follower pressure of the lifting gas on the film
//! and on the fitting discs, with region masks. Gravity is [`crate::Gravity`] (film, tendon and
//! fitting masses).
//!
//! `Δp(z) = Δp_D + b·(z − z_D)`, `z_D` the current height of the bottom fitting's centre. A film
//! triangle of current area vector `a = ½(x2 − x1)×(x3 − x1)` (outward) gets `Δp(z_c)·a/3` on each
//! node (`z_c` its centroid height). A fitting disc is the fan of triangles `(c, x_a, x_b)` from the
//! body centre `c` over consecutive rim nodes; each gets `Δp(z_c)·a` on the rigid body, with the
//! torque `(centroid − c) × F`.
//!
//! Potential (for the relaxation's bookkeeping): `Π = −∫_V Δp dV`; with `F = (0, 0, φ(z))`,
//! `φ = Δp_D z + b(z²/2 − z_D z)`, `div F = Δp`, the divergence theorem gives
//! `∫_V Δp dV = Σ_tri a_z·⟨φ⟩` with the exact triangle mean `⟨z²⟩ = (Σz_i² + Σ_{i<j} z_i z_j)/6`.
//! It is exact for a closed surface (a sector's mirror planes have horizontal normals and add
//! nothing) and ignores masked triangles; `z_D` is taken as fixed (it is, in the symmetric
//! inflation).
//!
//! Parallel and deterministic: per-triangle forces are computed in parallel into a buffer owned by
//! the load (no allocation per call) and gathered per node in the model's fixed incidence order.

use rayon::prelude::*;

use crate::external::{ExternalLoad, LoadContext};
use crate::geometry::{BalloonMesh, Fitting};
use crate::rigid::BodyLoad;
use crate::solver::assembly::{ELEMENT_CHUNK, NODE_CHUNK};

/// The gas pressure on a balloon.
#[derive(Clone, Debug)]
pub struct HydrostaticPressure {
    /// Differential pressure at the bottom fitting `Δp_D` (Pa), times the load's amplitude.
    pub dp_bottom: f64,
    /// Specific buoyancy `b` (Pa/m), times the load's amplitude.
    pub gradient: f64,
    /// Body whose reference point gives `z_D` (the bottom fitting).
    pub datum_body: usize,
    /// Per film triangle: pressure on (true) or off.
    pub film_active: Vec<bool>,
    /// If set, no pressure on film or disc triangles whose centroid is below this height.
    pub off_below: Option<f64>,
    /// Fitting discs: (body index, fan edges (rim node pairs, outward)).
    pub discs: Vec<(usize, Vec<[u32; 2]>)>,
    tri_force: Vec<[f64; 3]>,
}

impl HydrostaticPressure {
    /// Pressure on every film triangle of `mesh` and on both fitting discs (bodies `bottom`, `top`).
    pub fn new(
        mesh: &BalloonMesh,
        bottom: usize,
        top: usize,
        dp_bottom: f64,
        gradient: f64,
    ) -> Self {
        HydrostaticPressure {
            dp_bottom,
            gradient,
            datum_body: bottom,
            film_active: vec![true; mesh.triangles.len()],
            off_below: None,
            discs: vec![
                (bottom, mesh.fitting_fan(Fitting::Bottom)),
                (top, mesh.fitting_fan(Fitting::Top)),
            ],
            tri_force: vec![[0.0; 3]; mesh.triangles.len()],
        }
    }

    /// The same load with pressure switched off on the listed film triangles.
    pub fn without_triangles(mut self, triangles: &[u32]) -> Self {
        for &t in triangles {
            self.film_active[t as usize] = false;
        }
        self
    }

    /// The same load with pressure switched off below `height` (film and discs, by centroid).
    pub fn off_below(mut self, height: f64) -> Self {
        self.off_below = Some(height);
        self
    }

    #[inline]
    fn pressure(&self, factor: f64, z: f64, z_d: f64) -> f64 {
        factor * (self.dp_bottom + self.gradient * (z - z_d))
    }

    #[inline]
    fn on(&self, zc: f64) -> bool {
        self.off_below.is_none_or(|h| zc >= h)
    }
}

#[inline]
fn area_vector(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> [f64; 3] {
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    [
        0.5 * (u[1] * v[2] - u[2] * v[1]),
        0.5 * (u[2] * v[0] - u[0] * v[2]),
        0.5 * (u[0] * v[1] - u[1] * v[0]),
    ]
}

/// `∫ φ n_z dA` over a triangle for `φ = p0 z + b(z²/2 − z_D z)`.
#[inline]
fn flux(az: f64, z: [f64; 3], p0: f64, b: f64, z_d: f64) -> f64 {
    let zm = (z[0] + z[1] + z[2]) / 3.0;
    let z2 =
        (z[0] * z[0] + z[1] * z[1] + z[2] * z[2] + z[0] * z[1] + z[1] * z[2] + z[0] * z[2]) / 6.0;
    az * (p0 * zm + b * (0.5 * z2 - z_d * zm))
}

impl ExternalLoad for HydrostaticPressure {
    fn name(&self) -> &str {
        "gas pressure"
    }

    fn add_forces(
        &mut self,
        ctx: &LoadContext<'_>,
        x: &[[f64; 3]],
        f: &mut [[f64; 3]],
        body: &mut [BodyLoad],
    ) {
        let z_d = ctx.bodies[self.datum_body].position[2];
        let factor = ctx.factor;
        let tris = &ctx.model.triangles.nodes;
        let mut buf = std::mem::take(&mut self.tri_force);
        buf.par_chunks_mut(ELEMENT_CHUNK)
            .enumerate()
            .for_each(|(ci, chunk)| {
                for (k, out) in chunk.iter_mut().enumerate() {
                    let t = ci * ELEMENT_CHUNK + k;
                    let [a, b, c] = tris[t].map(|i| x[i as usize]);
                    let zc = (a[2] + b[2] + c[2]) / 3.0;
                    if !self.film_active[t] || !self.on(zc) {
                        *out = [0.0; 3];
                        continue;
                    }
                    let p = self.pressure(factor, zc, z_d) / 3.0;
                    let av = area_vector(a, b, c);
                    *out = [p * av[0], p * av[1], p * av[2]];
                }
            });
        // every corner of a triangle gets the same force: corner slot `3·t + a` reads `buf[t]`
        let inc = &ctx.model.incidence;
        f.par_chunks_mut(NODE_CHUNK)
            .enumerate()
            .for_each(|(ci, chunk)| {
                for (k, fi) in chunk.iter_mut().enumerate() {
                    for &c in inc.corners_of(ci * NODE_CHUNK + k) {
                        let t = &buf[(c / 3) as usize];
                        fi[0] += t[0];
                        fi[1] += t[1];
                        fi[2] += t[2];
                    }
                }
            });
        self.tri_force = buf;
        for (bi, fan) in &self.discs {
            let c = ctx.bodies[*bi].position;
            let mut force = [0.0; 3];
            let mut torque = [0.0; 3];
            for [a, b] in fan {
                let (pa, pb) = (x[*a as usize], x[*b as usize]);
                let zc = (c[2] + pa[2] + pb[2]) / 3.0;
                if !self.on(zc) {
                    continue;
                }
                let p = self.pressure(factor, zc, z_d);
                let av = area_vector(c, pa, pb);
                let fr = [p * av[0], p * av[1], p * av[2]];
                let arm = [
                    (pa[0] + pb[0] - 2.0 * c[0]) / 3.0,
                    (pa[1] + pb[1] - 2.0 * c[1]) / 3.0,
                    (pa[2] + pb[2] - 2.0 * c[2]) / 3.0,
                ];
                for k in 0..3 {
                    force[k] += fr[k];
                }
                torque[0] += arm[1] * fr[2] - arm[2] * fr[1];
                torque[1] += arm[2] * fr[0] - arm[0] * fr[2];
                torque[2] += arm[0] * fr[1] - arm[1] * fr[0];
            }
            for k in 0..3 {
                body[*bi].force[k] += force[k];
                body[*bi].torque[k] += torque[k];
            }
        }
    }

    fn potential(&self, ctx: &LoadContext<'_>, x: &[[f64; 3]]) -> Option<f64> {
        let z_d = ctx.bodies[self.datum_body].position[2];
        let (p0, b) = (ctx.factor * self.dp_bottom, ctx.factor * self.gradient);
        let tris = &ctx.model.triangles.nodes;
        let film: f64 = (0..tris.len())
            .into_par_iter()
            .map(|t| {
                let [pa, pb, pc] = tris[t].map(|i| x[i as usize]);
                let z = [pa[2], pb[2], pc[2]];
                if !self.film_active[t] || !self.on((z[0] + z[1] + z[2]) / 3.0) {
                    return 0.0;
                }
                flux(area_vector(pa, pb, pc)[2], z, p0, b, z_d)
            })
            .collect::<Vec<f64>>()
            .iter()
            .sum();
        let mut disc = 0.0;
        for (bi, fan) in &self.discs {
            let c = ctx.bodies[*bi].position;
            for [a, bb] in fan {
                let (pa, pb) = (x[*a as usize], x[*bb as usize]);
                let z = [c[2], pa[2], pb[2]];
                if self.on((z[0] + z[1] + z[2]) / 3.0) {
                    disc += flux(area_vector(c, pa, pb)[2], z, p0, b, z_d);
                }
            }
        }
        Some(-(film + disc))
    }
}
