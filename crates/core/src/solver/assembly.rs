//! Deterministic parallel force assembly.
//!
//! Elements are evaluated in parallel into per-element buffers (`par_chunks_mut` over fixed-size
//! chunks, each chunk also writing its energy partial sums into a preallocated slot); then each
//! node sums its incident element contributions in the fixed order of
//! [`crate::model::NodeIncidence`] (parallel over node chunks). No element writes into a shared
//! node array, so the result is the same bits for any thread count, and nothing is allocated.

use std::time::Instant;

use rayon::prelude::*;

use crate::element::{BarOut, bar_kernel, film_kernel};
use crate::external::LoadContext;
use crate::loads::TrianglePressure;
use crate::model::Model;
use crate::rigid::BodyLoad;
use crate::solver::{Fields, LoadEntry, Workspace};
use crate::state::State;

/// Elements per parallel chunk (fixed, so the energy partial sums do not depend on the threads).
pub const ELEMENT_CHUNK: usize = 256;
/// Nodes per parallel chunk.
pub const NODE_CHUNK: usize = 512;

/// Energy sums of one internal-force evaluation.
#[derive(Clone, Copy, Debug, Default)]
pub struct InternalSums {
    /// Film strain energy, J.
    pub film: f64,
    /// Bar strain energy, J.
    pub bar: f64,
    /// Viscous dissipation rate, W.
    pub viscous_power: f64,
}

/// Evaluate every element and gather the internal forces into `fields.f_int`. With
/// `viscous = true` the bulk viscosity uses `state.v` and the per-triangle coefficients in
/// `ws.viscosity` (and `ws.b1` for bars). The wall time of the call (the element force stage)
/// is added to `ws.element_time`, which the methods report per step
/// ([`crate::StepReport::element_force_s`]), so the contact stage can be compared with it.
pub fn internal_forces(
    model: &Model,
    state: &State,
    fields: &mut Fields,
    ws: &mut Workspace,
    viscous: bool,
) -> InternalSums {
    internal_and_pressure_forces(model, state, fields, ws, viscous, None)
}

/// [`internal_forces`], and with `pressure` also the film part of a gas-pressure load, fused
/// into the same passes: the element pass evaluates each triangle's pressure force
/// ([`TrianglePressure::force`]) from the corner positions it has just read, into
/// `ws.tri_pressure`, and the gather sums those into `fields.f_ext` (overwritten: the pressure
/// must be the first load to add to it, which [`fusable_pressure`] checks) beside the internal forces into
/// `fields.f_int`. The pressure load's own path costs a second pass over the triangles and a
/// second gather (a quarter of a balloon relaxation's iteration, session 15's timers: 0.50 ms
/// of 2.0 ms at thesis resolution, two threads). Same formula, same order of additions per
/// node: the same bits as that path. The element force stage's time (`ws.element_time`) then
/// includes the pressure's share.
fn internal_and_pressure_forces(
    model: &Model,
    state: &State,
    fields: &mut Fields,
    ws: &mut Workspace,
    viscous: bool,
    pressure: Option<&TrianglePressure<'_>>,
) -> InternalSums {
    let started = Instant::now();
    let tri = &model.triangles;
    let x = &state.x;
    let v = &state.v;
    let time = state.time;
    let hist = &state.history;
    let visc = &ws.viscosity;
    fields
        .tri
        .par_chunks_mut(ELEMENT_CHUNK)
        .zip(fields.tri_force.par_chunks_mut(ELEMENT_CHUNK))
        .zip(ws.tri_partial.par_iter_mut())
        .zip(ws.tri_pressure.par_chunks_mut(ELEMENT_CHUNK))
        .enumerate()
        .for_each(|(ci, (((chunk, forces), part), pressures))| {
            let base = ci * ELEMENT_CHUNK;
            let mut eu = 0.0;
            let mut ep = 0.0;
            for (k, (out, force)) in chunk.iter_mut().zip(forces.iter_mut()).enumerate() {
                let e = base + k;
                let n = tri.nodes[e];
                let xs = [x[n[0] as usize], x[n[1] as usize], x[n[2] as usize]];
                if let Some(p) = pressure {
                    pressures[k] = p.force(e, xs);
                }
                let (vs, c) = if viscous {
                    (
                        [v[n[0] as usize], v[n[1] as usize], v[n[2] as usize]],
                        visc[e],
                    )
                } else {
                    ([[0.0; 3]; 3], 0.0)
                };
                let sec = &model.films[tri.section[e] as usize];
                let dm_inv = &tri.dm_inv[e];
                (*out, *force) = film_kernel(
                    &xs,
                    &vs,
                    dm_inv,
                    &shape_gradients(dm_inv),
                    tri.area0[e],
                    sec,
                    time,
                    &hist[e],
                    c,
                );
                eu += out.energy;
                ep += out.viscous_power;
            }
            *part = [eu, ep];
        });
    let bars = &model.bars;
    let b1 = if viscous { ws.b1 } else { 0.0 };
    fields
        .bar
        .par_chunks_mut(ELEMENT_CHUNK)
        .zip(ws.bar_partial.par_iter_mut())
        .enumerate()
        .for_each(|(ci, (chunk, part))| {
            let base = ci * ELEMENT_CHUNK;
            let mut eu = 0.0;
            let mut ep = 0.0;
            for (k, out) in chunk.iter_mut().enumerate() {
                let e = base + k;
                let [a, b] = bars.nodes[e];
                let (a, b) = (a as usize, b as usize);
                *out = bar_kernel(
                    &x[a],
                    &x[b],
                    &v[a],
                    &v[b],
                    bars.l0[e],
                    &model.tendons[bars.tendon[e] as usize],
                    b1,
                );
                eu += out.energy;
                ep += out.viscous_power;
            }
            *part = [eu, ep];
        });
    if pressure.is_some() {
        gather_with_pressure(
            model,
            &fields.tri_force,
            &fields.bar,
            &ws.tri_pressure,
            (&mut fields.f_int, &mut fields.f_ext),
        );
    } else {
        gather(model, &fields.tri_force, &fields.bar, &mut fields.f_int);
    }
    let mut s = InternalSums::default();
    for p in &ws.tri_partial {
        s.film += p[0];
        s.viscous_power += p[1];
    }
    for p in &ws.bar_partial {
        s.bar += p[0];
        s.viscous_power += p[1];
    }
    ws.element_time += started.elapsed();
    s
}

/// The shape-function gradients `∇N_a` of a triangle from its `Dm⁻¹`: `∇N_2`, `∇N_3` are its
/// rows and `∇N_1 = −(∇N_2 + ∇N_3)`, the formula the model builder stores in
/// `Triangles::grad` (so the same bits). The element pass computes them instead of reading them:
/// two additions against 48 bytes per triangle per iteration from memory.
#[inline(always)]
fn shape_gradients(dm_inv: &[[f64; 2]; 2]) -> [[f64; 2]; 3] {
    let [g2, g3] = *dm_inv;
    [[-(g2[0] + g3[0]), -(g2[1] + g3[1])], g2, g3]
}

/// `s += v`, component by component.
#[inline(always)]
fn add_to(s: &mut [f64; 3], v: &[f64; 3]) {
    s[0] += v[0];
    s[1] += v[1];
    s[2] += v[2];
}

/// One node's internal force: its triangle corners, then its bar ends, in incidence order.
#[inline(always)]
fn node_internal(model: &Model, corner: &[[f64; 3]], bar: &[BarOut], node: usize) -> [f64; 3] {
    let inc = &model.incidence;
    let mut s = [0.0; 3];
    for &c in inc.corners_of(node) {
        add_to(&mut s, &corner[c as usize]);
    }
    for &b in inc.ends_of(node) {
        add_to(&mut s, &bar[(b >> 1) as usize].f[(b & 1) as usize]);
    }
    s
}

/// Node sums in the fixed incidence order (triangle corners by triangle index, then bar ends),
/// reading the contiguous corner-force buffer through the flat corner slots.
fn gather(model: &Model, tri_force: &[[[f64; 3]; 3]], bar: &[BarOut], f: &mut [[f64; 3]]) {
    let corner = tri_force.as_flattened();
    f.par_chunks_mut(NODE_CHUNK)
        .enumerate()
        .for_each(|(ci, chunk)| {
            let base = ci * NODE_CHUNK;
            for (k, fi) in chunk.iter_mut().enumerate() {
                *fi = node_internal(model, corner, bar, base + k);
            }
        });
}

/// [`gather`], and the per-triangle pressure forces (the same on each corner) into `f_ext`
/// (overwritten), in the same pass over the nodes: each node's sum in incidence order, as the
/// pressure load's own gather adds them.
fn gather_with_pressure(
    model: &Model,
    tri_force: &[[[f64; 3]; 3]],
    bar: &[BarOut],
    tri_pressure: &[[f64; 3]],
    (f_int, f_ext): (&mut [[f64; 3]], &mut [[f64; 3]]),
) {
    let inc = &model.incidence;
    let corner = tri_force.as_flattened();
    f_int
        .par_chunks_mut(NODE_CHUNK)
        .zip(f_ext.par_chunks_mut(NODE_CHUNK))
        .enumerate()
        .for_each(|(ci, (chunk, ext))| {
            let base = ci * NODE_CHUNK;
            for (k, (fi, fe)) in chunk.iter_mut().zip(ext.iter_mut()).enumerate() {
                *fi = node_internal(model, corner, bar, base + k);
                let mut p = [0.0; 3];
                for &c in inc.corners_of(base + k) {
                    add_to(&mut p, &tri_pressure[(c / 3) as usize]);
                }
                *fe = p;
            }
        });
}

/// For load implementers: add per-triangle corner forces `per_tri[e][a]` into the nodal array
/// `f` in the model's fixed incidence order (parallel over nodes, deterministic).
pub fn gather_triangle_forces(model: &Model, per_tri: &[[[f64; 3]; 3]], f: &mut [[f64; 3]]) {
    let inc = &model.incidence;
    let corner = per_tri.as_flattened();
    f.par_chunks_mut(NODE_CHUNK)
        .enumerate()
        .for_each(|(ci, chunk)| {
            let base = ci * NODE_CHUNK;
            for (k, fi) in chunk.iter_mut().enumerate() {
                for &c in inc.corners_of(base + k) {
                    let src = &corner[c as usize];
                    fi[0] += src[0];
                    fi[1] += src[1];
                    fi[2] += src[2];
                }
            }
        });
}

/// Evaluate the external loads at `state.time` into `fields.f_ext` and `body`. Returns the squared
/// norm of the applied part (loads with `is_applied_load()`), nodal and body forces.
pub fn external_forces(
    model: &Model,
    state: &State,
    loads: &mut [LoadEntry],
    fields: &mut Fields,
    body: &mut [BodyLoad],
) -> f64 {
    external_forces_after(model, state, loads, fields, body, None)
}

/// The load that [`forces`] can fuse into the element pass: the first load that adds to
/// `f_ext` (active, applied: applied loads are added first) if it has a triangle part, with
/// that part at the current state. `None` otherwise (then every load takes its own path).
pub fn fusable_pressure<'a>(
    model: &'a Model,
    state: &'a State,
    loads: &'a [LoadEntry],
) -> Option<(usize, TrianglePressure<'a>)> {
    let (i, entry) = loads
        .iter()
        .enumerate()
        .find(|(_, e)| e.active && e.load.is_applied_load())?;
    let ctx = LoadContext {
        model,
        time: state.time,
        factor: entry.amplitude.value(state.time),
        bodies: &state.bodies,
    };
    Some((i, entry.load.triangle_pressure(&ctx)?))
}

/// Every force of one evaluation: the internal forces into `fields.f_int`, the external loads
/// into `fields.f_ext` and `body`, with the gas pressure's film part fused into the element pass
/// when [`fusable_pressure`] finds one. Returns the internal sums and the squared norm of the
/// applied loads (as [`external_forces`]). The relaxation, the explicit loop and
/// `Simulation::evaluate` all call this.
pub fn forces(
    model: &Model,
    state: &State,
    loads: &mut [LoadEntry],
    fields: &mut Fields,
    ws: &mut Workspace,
    viscous: bool,
    body: &mut [BodyLoad],
) -> (InternalSums, f64) {
    let (sums, fused) = {
        let pressure = fusable_pressure(model, state, loads);
        let sums = internal_and_pressure_forces(
            model,
            state,
            fields,
            ws,
            viscous,
            pressure.as_ref().map(|(_, p)| p),
        );
        (sums, pressure.map(|(i, _)| i))
    };
    let applied2 = external_forces_after(model, state, loads, fields, body, fused);
    (sums, applied2)
}

/// [`external_forces`] after [`internal_and_pressure_forces`] has gathered the triangle part of
/// load `fused` (the index [`fusable_pressure`] gave) into `f_ext`: `f_ext` is not cleared and
/// that load adds only the rest ([`crate::ExternalLoad::add_forces_except_triangles`]).
fn external_forces_after(
    model: &Model,
    state: &State,
    loads: &mut [LoadEntry],
    fields: &mut Fields,
    body: &mut [BodyLoad],
    fused: Option<usize>,
) -> f64 {
    if fused.is_none() {
        fields.f_ext.par_iter_mut().for_each(|f| *f = [0.0; 3]);
    }
    body.iter_mut().for_each(|b| *b = BodyLoad::default());
    let mut applied2 = 0.0;
    for pass in 0..2 {
        for (i, entry) in loads.iter_mut().enumerate() {
            if !entry.active || entry.load.is_applied_load() != (pass == 0) {
                continue;
            }
            let ctx = LoadContext {
                model,
                time: state.time,
                factor: entry.amplitude.value(state.time),
                bodies: &state.bodies,
            };
            if fused == Some(i) {
                entry
                    .load
                    .add_forces_except_triangles(&ctx, &state.x, &mut fields.f_ext, body);
            } else {
                entry
                    .load
                    .add_forces(&ctx, &state.x, &mut fields.f_ext, body);
            }
        }
        if pass == 0 {
            applied2 = norm2(&fields.f_ext)
                + body
                    .iter()
                    .map(|b| b.force.iter().map(|f| f * f).sum::<f64>())
                    .sum::<f64>();
        }
    }
    applied2
}

/// Squared Euclidean norm of a nodal vector field, summed in index order (deterministic; a
/// serial pass costs ~1 ns per node, far below one force evaluation).
pub fn norm2(f: &[[f64; 3]]) -> f64 {
    let mut s = 0.0;
    for v in f {
        s += v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    }
    s
}

#[cfg(test)]
mod tests {
    use super::shape_gradients;
    use crate::model::{FilmSection, ModelBuilder};
    use cleft_materials::FilmLaw;

    /// The element pass's gradients are the stored ones bit for bit, on triangles of every
    /// shape and orientation (the pass no longer reads `Triangles::grad`).
    #[test]
    fn shape_gradients_from_dm_inv_are_the_stored_ones_bit_for_bit() {
        let mut b = ModelBuilder::new();
        let film = b.add_film(FilmSection::new(
            FilmLaw::Isotropic {
                young: 1e9,
                poisson: 0.3,
            },
            1e-5,
            1e3,
        ));
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..200 {
            let r: [[f64; 2]; 3] = [[rnd(), rnd()], [rnd(), rnd()], [rnd(), rnd()]];
            // counter-clockwise, so the area is positive
            let det = (r[1][0] - r[0][0]) * (r[2][1] - r[0][1])
                - (r[2][0] - r[0][0]) * (r[1][1] - r[0][1]);
            let r = if det > 0.0 { r } else { [r[0], r[2], r[1]] };
            if det.abs() < 1e-3 {
                continue;
            }
            let n = [r[0], r[1], r[2]].map(|p| b.add_node([p[0], p[1], 0.0]));
            b.add_triangle(n, r, film);
        }
        let model = b.build().unwrap();
        let t = &model.triangles;
        assert!(t.dm_inv.len() > 150);
        for (d, g) in t.dm_inv.iter().zip(&t.grad) {
            let c = shape_gradients(d);
            for a in 0..3 {
                assert_eq!(c[a][0].to_bits(), g[a][0].to_bits());
                assert_eq!(c[a][1].to_bits(), g[a][1].to_bits());
            }
        }
    }
}
