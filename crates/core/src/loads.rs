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
//! When the pressure is the first load to add to the external forces (as in every procedure),
//! the solver loops do not call that path: the force assembly evaluates the same
//! [`TrianglePressure::force`] inside its element pass and sums it in its own gather
//! (`solver::assembly::forces`), which saves a pass over the triangles, a gather and the
//! clearing of the external forces per evaluation, with the same bits.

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

    /// The film part of the load at `ctx`: the per-triangle force `Δp(z_c)·a/3` on each corner
    /// ([`TrianglePressure::force`]).
    pub fn triangle_part(&self, ctx: &LoadContext<'_>) -> TrianglePressure<'_> {
        TrianglePressure {
            factor: ctx.factor,
            dp_bottom: self.dp_bottom,
            gradient: self.gradient,
            z_d: ctx.bodies[self.datum_body].position[2],
            off_below: self.off_below,
            active: &self.film_active,
        }
    }

    /// The fitting discs' part: force and torque on their bodies.
    fn add_disc_forces(&self, ctx: &LoadContext<'_>, x: &[[f64; 3]], body: &mut [BodyLoad]) {
        let tp = self.triangle_part(ctx);
        for (bi, fan) in &self.discs {
            let c = ctx.bodies[*bi].position;
            let mut force = [0.0; 3];
            let mut torque = [0.0; 3];
            for [a, b] in fan {
                let (pa, pb) = (x[*a as usize], x[*b as usize]);
                let zc = (c[2] + pa[2] + pb[2]) / 3.0;
                if !tp.on(zc) {
                    continue;
                }
                let p = tp.dp(zc);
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
}

/// The film part of a [`HydrostaticPressure`] at one evaluation: what a film triangle's corners
/// get, `Δp(z_c)·a/3` each (module docs), as a value the force assembly can evaluate inside its
/// element pass (`solver::assembly`, the fused path: one pass over the triangles and one gather
/// instead of two of each; the same formula and the same order of additions, so the same bits).
#[derive(Clone, Copy, Debug)]
pub struct TrianglePressure<'a> {
    /// The load's amplitude value.
    pub factor: f64,
    /// `Δp_D`, Pa.
    pub dp_bottom: f64,
    /// `b`, Pa/m.
    pub gradient: f64,
    /// Current height of the datum (the bottom fitting's centre), m.
    pub z_d: f64,
    /// No pressure on triangles whose centroid is below this height.
    pub off_below: Option<f64>,
    /// Per film triangle: pressure on (true) or off.
    pub active: &'a [bool],
}

impl TrianglePressure<'_> {
    /// `Δp(z) = factor·(Δp_D + b·(z − z_D))`, Pa.
    #[inline]
    pub fn dp(&self, z: f64) -> f64 {
        self.factor * (self.dp_bottom + self.gradient * (z - self.z_d))
    }

    /// Whether the pressure acts at centroid height `zc` (not below `off_below`).
    #[inline]
    pub fn on(&self, zc: f64) -> bool {
        self.off_below.is_none_or(|h| zc >= h)
    }

    /// The force on each corner of film triangle `t` with corners `[a, b, c]` (zero where the
    /// pressure is off).
    #[inline]
    pub fn force(&self, t: usize, [a, b, c]: [[f64; 3]; 3]) -> [f64; 3] {
        let zc = (a[2] + b[2] + c[2]) / 3.0;
        if !self.active[t] || !self.on(zc) {
            return [0.0; 3];
        }
        let p = self.dp(zc) / 3.0;
        let av = area_vector(a, b, c);
        [p * av[0], p * av[1], p * av[2]]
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
        let mut buf = std::mem::take(&mut self.tri_force);
        let tp = self.triangle_part(ctx);
        let tris = &ctx.model.triangles.nodes;
        buf.par_chunks_mut(ELEMENT_CHUNK)
            .enumerate()
            .for_each(|(ci, chunk)| {
                for (k, out) in chunk.iter_mut().enumerate() {
                    let t = ci * ELEMENT_CHUNK + k;
                    *out = tp.force(t, tris[t].map(|i| x[i as usize]));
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
        self.add_disc_forces(ctx, x, body);
    }

    fn triangle_pressure(&self, ctx: &LoadContext<'_>) -> Option<TrianglePressure<'_>> {
        Some(self.triangle_part(ctx))
    }

    fn add_forces_except_triangles(
        &mut self,
        ctx: &LoadContext<'_>,
        x: &[[f64; 3]],
        _f: &mut [[f64; 3]],
        body: &mut [BodyLoad],
    ) {
        self.add_disc_forces(ctx, x, body);
    }

    fn potential(&self, ctx: &LoadContext<'_>, x: &[[f64; 3]]) -> Option<f64> {
        let tp = self.triangle_part(ctx);
        let z_d = ctx.bodies[self.datum_body].position[2];
        let (p0, b) = (ctx.factor * self.dp_bottom, ctx.factor * self.gradient);
        let tris = &ctx.model.triangles.nodes;
        let film: f64 = (0..tris.len())
            .into_par_iter()
            .map(|t| {
                let [pa, pb, pc] = tris[t].map(|i| x[i as usize]);
                let z = [pa[2], pb[2], pc[2]];
                if !self.film_active[t] || !tp.on((z[0] + z[1] + z[2]) / 3.0) {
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
                if tp.on((z[0] + z[1] + z[2]) / 3.0) {
                    disc += flux(area_vector(c, pa, pb)[2], z, p0, b, z_d);
                }
            }
        }
        Some(-(film + disc))
    }
}
