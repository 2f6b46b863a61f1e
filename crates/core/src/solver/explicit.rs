//! Explicit central differences with lumped masses (PROCEDURES.md §0).
//!
//! Per time step `n → n+1` (uniform `Δt` = step duration / ⌈duration/Δt_stable⌉):
//! 1. internal forces at `x_n` (bulk viscosity with `v_{n−½}`), external loads at `t_n`;
//! 2. `v_{n+½} = v_{n−½} + Δt·(f_ext − f_int)/m` for free nodes; constrained dofs get the
//!    velocity that lands them on their target at `t_{n+1}`, planes lose the normal component;
//!    the velocity change a constraint imposes defines its reaction `r = m·Δv/Δt`;
//! 3. rigid bodies from the forces of their tied nodes; tied nodes placed rigidly;
//! 4. `x_{n+1} = x_n + Δt·v_{n+½}`.
//!
//! Energies at `t_n`: kinetic with `v_n = ½(v_{n−½} + v_{n+½})`, strain at `x_n`, viscous
//! `Σ P_v·Δt`, external work `Σ (f_ext + r)·½(Δx_{n−½} + Δx_{n+½})` (central in time).

use std::time::Instant;

use rayon::prelude::*;

use crate::error::{CoreError, Result};
use crate::observer::{Frame, Observer, StepInfo};
use crate::procedure::step::{ExplicitSettings, Step};
use crate::rigid::{advance_body, body_mass, gather_tied_forces, place_tied_nodes};
use crate::solver::assembly::{NODE_CHUNK, forces, internal_forces};
use crate::solver::stable::stable_time_step;
use crate::solver::{Simulation, StepReport};

pub(crate) fn run(
    sim: &mut Simulation,
    step: &Step,
    set: &ExplicitSettings,
    obs: &mut dyn Observer,
    index: usize,
) -> Result<StepReport> {
    let wall = Instant::now();
    if !(step.duration > 0.0) {
        return Err(CoreError::BadParameter {
            field: format!("step '{}': duration", step.name),
            value: step.duration,
            reason: "an explicit step needs a positive duration",
        });
    }
    if !(set.mass_scaling >= 1.0) || !(set.bulk_viscosity >= 0.0) || !(set.safety > 0.0) {
        return Err(CoreError::BadParameter {
            field: format!(
                "step '{}': mass_scaling / bulk_viscosity / safety",
                step.name
            ),
            value: set.mass_scaling,
            reason: "need mass_scaling ≥ 1, bulk_viscosity ≥ 0, safety > 0",
        });
    }
    sim.compile_masks();
    let s = set.mass_scaling;
    let b1 = set.bulk_viscosity;
    {
        let model = &sim.model;
        let ws = &mut sim.ws;
        for (m, &m0) in ws.mass.iter_mut().zip(&model.node_mass) {
            *m = m0 * s;
        }
        for a in 0..model.n_nodes() {
            if ws.mass[a] <= 0.0
                && ws.mask[a] & 16 == 0
                && ws.mask[a] & 7 != 7
                && !model.incidence.of(a).is_empty()
            {
                return Err(CoreError::MasslessNode { node: a as u32 });
            }
        }
        ws.b1 = b1;
        let t = &model.triangles;
        for e in 0..model.n_triangles() {
            let sec = &model.films[t.section[e] as usize];
            let rho = sec.density * s;
            ws.viscosity[e] = b1 * (sec.wave_modulus() * rho).sqrt() * t.height[e];
        }
    }
    let dt_est = stable_time_step(&sim.model, &sim.ws.mass, s, b1);
    let dt0 = set.dt.unwrap_or(set.safety * dt_est);
    if !(dt0 > 0.0) || !dt0.is_finite() {
        return Err(CoreError::BadParameter {
            field: format!("step '{}': time step", step.name),
            value: dt0,
            reason: "no element gives a finite stable step (massless model?)",
        });
    }
    let n_steps = (step.duration / dt0).ceil().max(1.0) as u64;
    let dt = step.duration / n_steps as f64;
    let t0 = sim.state.time;
    let t_end = t0 + step.duration;
    obs.on_step_start(&StepInfo {
        index,
        name: &step.name,
        method: "explicit",
        t_start: t0,
        t_end,
        expected_iterations: n_steps,
    });
    let frame_every = (n_steps / set.frames.max(1) as u64).max(1);
    let progress_every = (n_steps / 200).max(1);
    crate::solver::contact_stage::begin_step(sim, step.contact, dt)?;
    sim.ws.element_time = std::time::Duration::ZERO;

    let mut en = sim.energies;
    let mut balance_start: Option<f64> = None;
    let mut max_dev: f64 = 0.0;
    let mut max_scale: f64 = 0.0;
    let mut interrupted = false;
    // Time steps done: all of them unless an observer stops the step early.
    let mut steps_done = n_steps;

    for i in 0..n_steps {
        let tn = t0 + i as f64 * dt;
        let tn1 = t0 + (i + 1) as f64 * dt;
        sim.state.time = tn;
        let Simulation {
            model,
            state,
            constraints,
            loads,
            fields,
            ws,
            contact,
            ..
        } = sim;
        let dtv = if i == 0 && !state.velocity_half_step {
            0.5 * dt
        } else {
            dt
        };
        let mut body_ext = std::mem::take(&mut fields.body_load);
        let (sums, _) = forces(model, state, loads, fields, ws, b1 > 0.0, &mut body_ext);
        if let Some(c) = contact.as_mut() {
            c.add_forces(&state.x, &mut fields.f_ext);
        }
        // free nodes in parallel
        let mass = &ws.mass;
        let mask = &ws.mask;
        let f_int = &fields.f_int;
        let f_ext = &fields.f_ext;
        state
            .x
            .par_chunks_mut(NODE_CHUNK)
            .zip(state.v.par_chunks_mut(NODE_CHUNK))
            .zip(ws.node_partial.par_iter_mut())
            .enumerate()
            .for_each(|(ci, ((xc, vc), part))| {
                let base = ci * NODE_CHUNK;
                let mut ke = 0.0;
                let mut w = 0.0;
                for k in 0..xc.len() {
                    let a = base + k;
                    if mask[a] != 0 {
                        continue;
                    }
                    let m = mass[a];
                    if m <= 0.0 {
                        continue;
                    }
                    let inv = dtv / m;
                    let mut vbar2 = 0.0;
                    for d in 0..3 {
                        let vo = vc[k][d];
                        let vn = vo + inv * (f_ext[a][d] - f_int[a][d]);
                        let vb = 0.5 * (vo + vn);
                        vbar2 += vb * vb;
                        w += f_ext[a][d] * vb * dt;
                        vc[k][d] = vn;
                        xc[k][d] += vn * dt;
                    }
                    ke += 0.5 * m * vbar2;
                }
                *part = [ke, w, 0.0, 0.0];
            });
        let mut ke = 0.0;
        let mut work = 0.0;
        for p in &ws.node_partial {
            ke += p[0];
            work += p[1];
        }
        // constrained / plane nodes, serially (a small set)
        for &a in &ws.masked {
            let a = a as usize;
            let m = mass[a];
            ws.v_old[a] = state.v[a];
            for d in 0..3 {
                state.v[a][d] += if m > 0.0 {
                    dtv / m * (f_ext[a][d] - f_int[a][d])
                } else {
                    0.0
                };
            }
            fields.reaction[a] = [0.0; 3];
        }
        for p in &constraints.planes {
            let nrm = p.normal;
            for &a in &p.nodes {
                let a = a as usize;
                let x = state.x[a];
                let v = &mut state.v[a];
                let vn = v[0] * nrm[0] + v[1] * nrm[1] + v[2] * nrm[2];
                let dist = x[0] * nrm[0] + x[1] * nrm[1] + x[2] * nrm[2] - p.offset;
                let corr = vn + dist / dt;
                for d in 0..3 {
                    v[d] -= corr * nrm[d];
                    fields.reaction[a][d] -= reaction_of(
                        mass[a],
                        corr * nrm[d],
                        dtv,
                        f_ext[a][d] - f_int[a][d],
                        nrm[d],
                    );
                }
            }
        }
        for c in &constraints.dofs {
            let a = c.node as usize;
            let d = c.axis as usize;
            let target = constraints.target(c, tn1);
            let v_free = state.v[a][d];
            let v_new = (target - state.x[a][d]) / dt;
            state.v[a][d] = v_new;
            let m = mass[a];
            fields.reaction[a][d] = if m > 0.0 {
                m * (v_new - v_free) / dtv
            } else {
                f_int[a][d] - f_ext[a][d]
            };
        }
        for &a in &ws.masked {
            let a = a as usize;
            let m = mass[a];
            let mut vbar2 = 0.0;
            for d in 0..3 {
                let vb = 0.5 * (ws.v_old[a][d] + state.v[a][d]);
                vbar2 += vb * vb;
                work += (f_ext[a][d] + fields.reaction[a][d]) * vb * dt;
                state.x[a][d] += state.v[a][d] * dt;
            }
            ke += 0.5 * m * vbar2;
        }
        // rigid bodies
        for (b, def) in model.bodies.iter().enumerate() {
            let bs = &mut state.bodies[b];
            let bm = body_mass(def, bs, &state.x, mass, s);
            let fi = gather_tied_forces(def, bs, &state.x, f_int);
            let fe = gather_tied_forces(def, bs, &state.x, f_ext);
            let ext_f = [
                fe.force[0] + body_ext[b].force[0],
                fe.force[1] + body_ext[b].force[1],
                fe.force[2] + body_ext[b].force[2],
            ];
            let ext_t = [
                fe.torque[0] + body_ext[b].torque[0],
                fe.torque[1] + body_ext[b].torque[1],
                fe.torque[2] + body_ext[b].torque[2],
            ];
            let force = [
                ext_f[0] - fi.force[0],
                ext_f[1] - fi.force[1],
                ext_f[2] - fi.force[2],
            ];
            let torque = [
                ext_t[0] - fi.torque[0],
                ext_t[1] - fi.torque[1],
                ext_t[2] - fi.torque[2],
            ];
            let (v0, w0) = (bs.velocity, bs.angular_velocity);
            let r = advance_body(
                bs,
                &bm,
                force,
                torque,
                &constraints.bodies[b],
                dtv,
                dt,
                tn1,
                true,
            );
            let mut vb = [0.0; 3];
            let mut wb = [0.0; 3];
            for d in 0..3 {
                vb[d] = 0.5 * (v0[d] + bs.velocity[d]);
                wb[d] = 0.5 * (w0[d] + bs.angular_velocity[d]);
                work += ((ext_f[d] + r.force[d]) * vb[d] + (ext_t[d] + r.torque[d]) * wb[d]) * dt;
            }
            let iw = bm.inertia * nalgebra::Vector3::from(wb);
            ke += 0.5 * bm.mass * (vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2])
                + 0.5 * (iw[0] * wb[0] + iw[1] * wb[1] + iw[2] * wb[2]);
            place_tied_nodes(def, bs, &model.x0, &mut state.x, &mut state.v);
        }
        fields.body_load = body_ext;
        // energies at t_n (work and dissipation accumulate through the step)
        en.kinetic = ke;
        en.strain_film = sums.film;
        en.strain_bar = sums.bar;
        en.viscous += sums.viscous_power * dt;
        en.external_work += work;
        en.balance = en.kinetic + en.strain() + en.viscous - en.external_work;
        let b0 = *balance_start.get_or_insert(en.balance);
        max_dev = max_dev.max((en.balance - b0).abs());
        max_scale = max_scale
            .max(en.strain().abs())
            .max(en.kinetic)
            .max(en.external_work.abs());
        state.time = tn1;
        state.velocity_half_step = true;
        if !ke.is_finite() {
            return Err(CoreError::Diverged {
                step: step.name.clone(),
                time: tn,
                iteration: i,
            });
        }
        if i % progress_every == 0 {
            obs.on_progress(i, (i as f64) / n_steps as f64, None);
            if obs.should_stop() {
                interrupted = true;
                steps_done = i + 1;
                break;
            }
        }
        if i % frame_every == 0 && i > 0 {
            state.time = tn;
            obs.on_frame(&Frame {
                step_index: index,
                step_name: &step.name,
                iteration: i,
                time: tn,
                progress: i as f64 / n_steps as f64,
                model,
                state,
                fields,
                energies: &en,
                residual: None,
                contact_force: contact.as_ref().and_then(|c| c.last_forces()),
            });
            state.time = tn1;
        }
    }
    // final evaluation at the end state (fields consistent with x)
    let sums = internal_forces(&sim.model, &sim.state, &mut sim.fields, &mut sim.ws, false);
    en.strain_film = sums.film;
    en.strain_bar = sums.bar;
    en.load_potential = sim.load_potential();
    en.contact = sim.contact.as_ref().map_or(0.0, |c| c.energy());
    sim.energies = en;
    let report = StepReport {
        name: step.name.clone(),
        method: "explicit",
        converged: !interrupted,
        interrupted,
        iterations: steps_done,
        increment_iterations: vec![],
        t_start: t0,
        t_end: sim.state.time,
        dt: Some(dt),
        residual: None,
        energies: en,
        energy_balance_error: Some(if max_scale > 0.0 {
            max_dev / max_scale
        } else {
            0.0
        }),
        state_flips: 0,
        wall_s: wall.elapsed().as_secs_f64(),
        element_force_s: sim.ws.element_time.as_secs_f64(),
        contact: crate::solver::contact_stage::report(sim),
        residual_hotspots: Vec::new(),
        rigid_corrections: None,
    };
    obs.on_frame(&Frame {
        step_index: index,
        step_name: &step.name,
        iteration: n_steps,
        time: sim.state.time,
        progress: 1.0,
        model: &sim.model,
        state: &sim.state,
        fields: &sim.fields,
        energies: &en,
        residual: None,
        contact_force: sim.contact.as_ref().and_then(|c| c.last_forces()),
    });
    obs.on_step_end(&report);
    if interrupted {
        return Err(CoreError::Interrupted {
            step: step.name.clone(),
            time: sim.state.time,
            iterations: steps_done,
        });
    }
    Ok(report)
}

/// Reaction component of a plane constraint: the force that removed `dv_removed` in one step.
#[inline]
fn reaction_of(m: f64, dv_removed: f64, dt: f64, net: f64, n_d: f64) -> f64 {
    if m > 0.0 {
        m * dv_removed / dt
    } else {
        net * n_d * n_d
    }
}
