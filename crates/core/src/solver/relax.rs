//! Quasi-static relaxation (PROCEDURES.md §0): dynamic relaxation with fictitious masses and
//! kinetic damping, FIRE on the same masses, or L-BFGS preconditioned by them
//! (`solver/lbfgs.rs`).
//!
//! Fictitious masses: one isotropic mass per node, `m_i = mass_factor·R_i` (Δt = 1), with `R_i` the
//! largest Gershgorin row sum of the node's rows of the tangent stiffness (element/stiffness.rs).
//! Kinetic damping: `v += r/m`, `x += v`; when the kinetic energy drops (a peak was passed between
//! `t − ½` and `t + ½`) the positions go back to the peak, `x −= ½·v_{t−½}`, and the velocities are
//! zeroed. The free nodes and each rigid body have their own peaks (a fitting is the slowest mode
//! of a balloon; see the loop). With self-contact the fictitious masses include the penalty
//! stiffness of the active pairs, and the penalty stiffness stays what the masses at the start of
//! the increment gave (`CONTACT_MASS_FLOOR`). Convergence: `‖r_free‖ ≤ tol·‖f_ref‖` with `f_ref` the applied loads and the reactions
//! of the constrained dofs, and `KE ≤ kinetic_fraction·U`.

use std::time::Instant;

use rayon::prelude::*;

use crate::element::stiffness::gershgorin_rows;
use crate::error::{CoreError, Result};
use crate::observer::{Observer, StepInfo};
use crate::procedure::step::{RelaxSettings, Relaxation, Step};
use crate::rigid::{AxisMotion, BodyState, body_mass, gather_tied_forces, place_tied_nodes};
use crate::solver::assembly::{NODE_CHUNK, forces, internal_forces};
use crate::solver::lbfgs::Lbfgs;
use crate::solver::rigid_modes::RigidModes;
use crate::solver::{Simulation, StepReport};

/// FIRE parameters (Bitzek et al., PRL 97, 170201, 2006), their published defaults.
const FIRE_N_MIN: u64 = 5;
const FIRE_F_INC: f64 = 1.1;
const FIRE_F_DEC: f64 = 0.5;
const FIRE_ALPHA0: f64 = 0.1;
const FIRE_F_ALPHA: f64 = 0.99;
const FIRE_DT_MAX: f64 = 1.0;

/// Within an increment the contact stiffness stays what the masses at its start gave
/// (`k = factor·m₀`): the penalty is part of the potential being minimised, and a stiffness that
/// followed every mass update would move the equilibrium each time (a pressed pair rests at
/// `gap − d = f/k`). Later mass updates keep each node's mass at least this fraction of `m₀`,
/// so `k/m ≤ factor/0.25` stays well inside the stability bound of `Stiffness::MassScaled`.
const CONTACT_MASS_FLOOR: f64 = 0.25;

fn update_masses(sim: &mut Simulation, factor: f64, contact_stiffness: bool) {
    let Simulation {
        model,
        state,
        fields,
        ws,
        ..
    } = sim;
    for (s, o) in ws.stress_tmp.iter_mut().zip(&fields.tri) {
        *s = o.stress;
    }
    for (s, o) in ws.axial_tmp.iter_mut().zip(&fields.bar) {
        *s = o.axial;
    }
    gershgorin_rows(
        model,
        &state.x,
        &ws.stress_tmp,
        &ws.axial_tmp,
        &mut ws.rows,
        &mut ws.gersh,
    );
    // The penalty stiffness of the active contact pairs is part of the stiffness the
    // masses must bound (else a node pressed by many pairs oscillates at the stability limit:
    // seen on nasa-b1's seed as a period-2 cycle of kinetic-energy peaks).
    if let Some(c) = sim.contact.as_ref() {
        c.add_stiffness_rows(&mut ws.gersh);
    }
    let mut rmax: f64 = 0.0;
    for &r in &ws.gersh {
        rmax = rmax.max(r);
    }
    for (m, &r) in ws.mass.iter_mut().zip(&ws.gersh) {
        // a node without stiffness never moves (zero force); keep its mass finite
        *m = factor * r.max(1e-12 * rmax).max(1e-300);
    }
    if let Some(c) = sim.contact.as_mut() {
        if contact_stiffness {
            // Δt = 1 and sanitised masses: cannot fail.
            let _ = c.set_masses(&sim.ws.mass, 1.0);
        } else {
            c.floor_masses(&mut sim.ws.mass, CONTACT_MASS_FLOOR);
        }
    }
}

/// Put constrained dofs on their targets at time `t`, project plane nodes, move prescribed body
/// axes, and place tied nodes.
fn impose(sim: &mut Simulation, t: f64, t_prev: f64) {
    let Simulation {
        model,
        state,
        constraints,
        ..
    } = sim;
    for p in &constraints.planes {
        for &a in &p.nodes {
            let x = &mut state.x[a as usize];
            let n = p.normal;
            let dist = x[0] * n[0] + x[1] * n[1] + x[2] * n[2] - p.offset;
            for d in 0..3 {
                x[d] -= dist * n[d];
            }
        }
    }
    for c in &constraints.dofs {
        state.x[c.node as usize][c.axis as usize] = constraints.target(c, t);
    }
    for (b, def) in model.bodies.iter().enumerate() {
        let bs = &mut state.bodies[b];
        let con = &constraints.bodies[b];
        let mut w = nalgebra::Vector3::zeros();
        for k in 0..3 {
            if let AxisMotion::Prescribed {
                base,
                magnitude,
                amplitude,
            } = &con.translation[k]
            {
                bs.position[k] = base + magnitude * amplitude.value(t);
            }
            if let AxisMotion::Prescribed {
                magnitude,
                amplitude,
                ..
            } = &con.rotation[k]
            {
                w[k] = magnitude * (amplitude.value(t) - amplitude.value(t_prev));
            }
        }
        if w.norm() > 0.0 {
            rotate(bs, &w);
        }
        bs.velocity = [0.0; 3];
        bs.angular_velocity = [0.0; 3];
        place_tied_nodes(def, bs, &model.x0, &mut state.x, &mut state.v);
    }
}

/// Turn body `bs` by the rotation vector `w` (world axes): `R ← R(w)·R`.
pub(super) fn rotate(bs: &mut BodyState, w: &nalgebra::Vector3<f64>) {
    let r = nalgebra::Rotation3::new(*w).matrix() * bs.rotation_matrix();
    for i in 0..3 {
        for j in 0..3 {
            bs.rotation[i][j] = r[(i, j)];
        }
    }
}

struct IterSums {
    r2: f64,
    reac2: f64,
    applied2: f64,
    strain: f64,
}

/// Forces at the current state → residual in `ws.resid` (zero at constrained dofs, plane
/// normals and tied nodes), reactions in `fields.reaction`, body residual force/torque in
/// `body_r`. Returns the norms.
fn residual(sim: &mut Simulation, body_r: &mut [([f64; 3], [f64; 3])]) -> IterSums {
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
    let mut body_ext = std::mem::take(&mut fields.body_load);
    let (sums, applied2) = forces(model, state, loads, fields, ws, false, &mut body_ext);
    if let Some(c) = contact.as_mut() {
        c.add_forces(&state.x, &mut fields.f_ext);
    }
    let mask = &ws.mask;
    let f_int = &fields.f_int;
    let f_ext = &fields.f_ext;
    ws.resid
        .par_chunks_mut(NODE_CHUNK)
        .zip(ws.node_partial.par_iter_mut())
        .enumerate()
        .for_each(|(ci, (rc, part))| {
            let base = ci * NODE_CHUNK;
            let mut r2 = 0.0;
            for k in 0..rc.len() {
                let a = base + k;
                let r = [
                    f_ext[a][0] - f_int[a][0],
                    f_ext[a][1] - f_int[a][1],
                    f_ext[a][2] - f_int[a][2],
                ];
                if mask[a] == 0 {
                    r2 += r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                }
                rc[k] = r;
            }
            *part = [r2, 0.0, 0.0, 0.0];
        });
    let mut r2: f64 = ws.node_partial.iter().map(|p| p[0]).sum();
    let mut reac2 = 0.0;
    for &a in &ws.masked {
        fields.reaction[a as usize] = [0.0; 3];
    }
    for p in &constraints.planes {
        let n = p.normal;
        for &a in &p.nodes {
            let r = &mut ws.resid[a as usize];
            let rn = r[0] * n[0] + r[1] * n[1] + r[2] * n[2];
            for d in 0..3 {
                r[d] -= rn * n[d];
                fields.reaction[a as usize][d] -= rn * n[d];
            }
        }
    }
    for c in &constraints.dofs {
        let a = c.node as usize;
        let d = c.axis as usize;
        fields.reaction[a][d] = -ws.resid[a][d];
        ws.resid[a][d] = 0.0;
    }
    for &a in &ws.masked {
        let a = a as usize;
        let r = ws.resid[a];
        r2 += r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        let q = fields.reaction[a];
        reac2 += q[0] * q[0] + q[1] * q[1] + q[2] * q[2];
    }
    for (b, def) in model.bodies.iter().enumerate() {
        let bs = &state.bodies[b];
        let g = gather_tied_forces(def, bs, &state.x, &ws.resid);
        let mut f = [
            g.force[0] + body_ext[b].force[0],
            g.force[1] + body_ext[b].force[1],
            g.force[2] + body_ext[b].force[2],
        ];
        let mut t = [
            g.torque[0] + body_ext[b].torque[0],
            g.torque[1] + body_ext[b].torque[1],
            g.torque[2] + body_ext[b].torque[2],
        ];
        let con = &constraints.bodies[b];
        for k in 0..3 {
            if !matches!(con.translation[k], AxisMotion::Free) {
                reac2 += f[k] * f[k];
                f[k] = 0.0;
            }
            if !matches!(con.rotation[k], AxisMotion::Free) {
                t[k] = 0.0;
            }
        }
        r2 += f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
        for &a in &def.tied_nodes {
            ws.resid[a as usize] = [0.0; 3];
        }
        body_r[b] = (f, t);
    }
    fields.body_load = body_ext;
    IterSums {
        r2,
        reac2,
        applied2,
        strain: sums.film + sums.bar,
    }
}

pub(crate) fn run(
    sim: &mut Simulation,
    step: &Step,
    set: &RelaxSettings,
    obs: &mut dyn Observer,
    index: usize,
) -> Result<StepReport> {
    let wall = Instant::now();
    if !(step.duration >= 0.0)
        || set.increments == 0
        || !(set.tolerance > 0.0)
        || !(set.mass_factor > 0.0)
    {
        return Err(CoreError::BadParameter {
            field: format!(
                "step '{}': duration / increments / tolerance / mass_factor",
                step.name
            ),
            value: step.duration,
            reason: "need duration ≥ 0, increments ≥ 1, tolerance > 0, mass_factor > 0",
        });
    }
    // A frame every `frame_every` iterations: 0 is no interval (the loop once divided by it).
    if set.frame_every == 0 {
        return Err(CoreError::BadParameter {
            field: format!("step '{}': frame_every", step.name),
            value: 0.0,
            reason: "need frame_every ≥ 1 (a frame every this many iterations)",
        });
    }
    sim.compile_masks();
    crate::solver::contact_stage::begin_step(sim, step.contact, 1.0)?;
    sim.ws.element_time = std::time::Duration::ZERO;
    let t0 = sim.state.time;
    let t_end = t0 + step.duration;
    let total_cap = set.max_iterations * set.increments as u64;
    obs.on_step_start(&StepInfo {
        index,
        name: &step.name,
        method: "quasi-static",
        t_start: t0,
        t_end,
        expected_iterations: total_cap,
    });
    let nb = sim.model.bodies.len();
    let mut body_r = vec![([0.0; 3], [0.0; 3]); nb];
    let mut body_v = vec![([0.0; 3], [0.0; 3]); nb];
    let mut body_ke = vec![0.0; nb];
    let mut body_ke_prev = vec![0.0; nb];
    let mut lbfgs = (set.algorithm == Relaxation::Lbfgs).then(|| Lbfgs::new(sim));
    let mut rigid = (set.algorithm == Relaxation::KineticDamping && set.rigid_mode_interval > 0)
        .then(|| RigidModes::new(sim));
    let mut total_iter = 0u64;
    let mut inc_iters = Vec::with_capacity(set.increments);
    let mut rel = f64::INFINITY;
    let mut flips = 0u64;
    let mut t_prev = t0;
    for inc in 1..=set.increments {
        let t = t0 + step.duration * inc as f64 / set.increments as f64;
        sim.state.time = t;
        impose(sim, t, t_prev);
        t_prev = t;
        sim.state.stop();
        body_v.iter_mut().for_each(|b| *b = ([0.0; 3], [0.0; 3]));
        let Simulation {
            model,
            state,
            fields,
            ws,
            ..
        } = sim;
        internal_forces(model, state, fields, ws, false);
        update_masses(sim, set.mass_factor, true);
        if let Some(lb) = lbfgs.as_mut() {
            lb.restart();
            lb.set_preconditioner(sim, set);
        }
        for (p, o) in sim.ws.prev_state.iter_mut().zip(&sim.fields.tri) {
            *p = o.state;
        }
        let mut ke_prev = 0.0;
        body_ke_prev.iter_mut().for_each(|k| *k = 0.0);
        // node part of the kinetic energy of the current velocities when it is known without a
        // pass over the nodes (at rest: 0; after a kinetic-damping move: the sum kd_velocity
        // made); None after a FIRE update
        let mut ke_nodes: Option<f64> = Some(0.0);
        let mut it = 0u64;
        let mut since_mass = 0u64;
        // FIRE state
        let mut fire_dt = 0.1 * FIRE_DT_MAX;
        let mut fire_alpha = FIRE_ALPHA0;
        let mut fire_np = 0u64;
        loop {
            let s = residual(sim, &mut body_r);
            let fref2 = s.applied2 + s.reac2;
            rel = if fref2 > 0.0 {
                (s.r2 / fref2).sqrt()
            } else if s.r2 > 0.0 {
                f64::INFINITY
            } else {
                0.0
            };
            if it.is_multiple_of(100) {
                flips = 0;
                for (p, o) in sim.ws.prev_state.iter_mut().zip(&sim.fields.tri) {
                    if *p != o.state {
                        flips += 1;
                    }
                    *p = o.state;
                }
            }
            // kinetic energy of the current velocities (fictitious masses)
            let ke_now = kinetic(sim, &body_v, ke_nodes);
            if rel <= set.tolerance && ke_now <= set.kinetic_fraction * s.strain.abs().max(1e-300) {
                break;
            }
            if !rel.is_finite() && fref2 > 0.0 {
                return Err(CoreError::Diverged {
                    step: step.name.clone(),
                    time: t,
                    iteration: it,
                });
            }
            if it >= set.max_iterations {
                let report = make_report(
                    sim,
                    step,
                    t0,
                    total_iter + it,
                    inc_iters.clone(),
                    Some(rel),
                    flips,
                    wall,
                    false,
                    rigid.as_ref(),
                );
                obs.on_step_end(&report);
                return Err(CoreError::NotConverged {
                    step: step.name.clone(),
                    residual: rel,
                    tolerance: set.tolerance,
                    iterations: total_iter + it,
                    increment: inc,
                    report: Box::new(report),
                });
            }
            if it.is_multiple_of(set.frame_every) && it > 0 {
                sim.send_frame(
                    obs,
                    index,
                    &step.name,
                    total_iter + it,
                    (inc as f64 - 1.0) / set.increments as f64,
                    Some(rel),
                );
            }
            if it.is_multiple_of(200) {
                obs.on_progress(
                    total_iter + it,
                    (inc as f64 - 1.0 + (it as f64 / set.max_iterations as f64).min(0.99))
                        / set.increments as f64,
                    Some(rel),
                );
                if obs.should_stop() {
                    let report = make_report(
                        sim,
                        step,
                        t0,
                        total_iter + it,
                        inc_iters.clone(),
                        Some(rel),
                        flips,
                        wall,
                        false,
                        rigid.as_ref(),
                    );
                    let mut r = report;
                    r.interrupted = true;
                    obs.on_step_end(&r);
                    return Err(CoreError::Interrupted {
                        step: step.name.clone(),
                        time: t,
                        iterations: total_iter + it,
                    });
                }
            }
            match set.algorithm {
                Relaxation::KineticDamping => {
                    // Nodes and each rigid body have their own kinetic-energy peaks: a
                    // fitting's fictitious mass (the sum of its tied nodes' stiff rows, ~1e8
                    // on the balloons) makes it the slowest mode, and resetting it at every
                    // peak of the film (every few tens of iterations while contact or
                    // wrinkling keep the film busy) left nasa-b1's released bottom fitting
                    // moving 1 µm per 1000 iterations under a 3.6 N out-of-balance force.
                    let ke_new_nodes = kd_velocity(sim, &body_r, &mut body_v, &mut body_ke);
                    for b in 0..nb {
                        if body_ke[b] < body_ke_prev[b] {
                            kd_reset_body(sim, b, &body_r, &mut body_v);
                            body_ke_prev[b] = 0.0;
                        } else {
                            move_body(sim, b, &body_v, 1.0);
                            body_ke_prev[b] = body_ke[b];
                        }
                    }
                    if ke_new_nodes < ke_prev {
                        kd_reset_nodes(sim);
                        ke_prev = 0.0;
                        ke_nodes = Some(0.0);
                        if since_mass >= set.mass_update_interval {
                            update_masses(sim, set.mass_factor, false);
                            since_mass = 0;
                        }
                    } else {
                        move_nodes(sim, 1.0);
                        ke_prev = ke_new_nodes;
                        ke_nodes = Some(ke_new_nodes);
                    }
                    if let Some(rm) = rigid.as_mut()
                        && (it + 1).is_multiple_of(set.rigid_mode_interval)
                        && rm.correct(sim, &mut body_r, &mut body_v, &mut |s, br| {
                            residual(s, br).r2
                        })
                    {
                        // the velocities lost their rigid part: that drop of the kinetic
                        // energy is not a peak, so the search starts again from here
                        ke_prev = 0.0;
                        body_ke_prev.iter_mut().for_each(|k| *k = 0.0);
                        ke_nodes = None;
                    }
                }
                Relaxation::Fire => {
                    // power P = F·v
                    let p = power(sim, &body_r, &body_v);
                    if p > 0.0 {
                        mix_velocity(sim, &body_r, &mut body_v, fire_alpha);
                        fire_np += 1;
                        if fire_np > FIRE_N_MIN {
                            fire_dt = (fire_dt * FIRE_F_INC).min(FIRE_DT_MAX);
                            fire_alpha *= FIRE_F_ALPHA;
                        }
                    } else {
                        fire_dt *= FIRE_F_DEC;
                        fire_alpha = FIRE_ALPHA0;
                        fire_np = 0;
                        kd_reset_no_back(sim, &mut body_v);
                    }
                    // semi-implicit Euler with step fire_dt
                    fire_step(sim, &body_r, &mut body_v, fire_dt);
                    ke_nodes = None;
                    if since_mass >= set.mass_update_interval {
                        update_masses(sim, set.mass_factor, false);
                        since_mass = 0;
                    }
                }
                Relaxation::Lbfgs => {
                    // `state.v` holds the search direction, not a velocity: nothing moves
                    // between iterations, so the kinetic energy is zero
                    let lb = lbfgs.as_mut().expect("built for this algorithm");
                    lb.iterate(sim, &body_r);
                    ke_nodes = Some(0.0);
                    if since_mass >= set.mass_update_interval {
                        update_masses(sim, set.mass_factor, false);
                        lb.set_preconditioner(sim, set);
                        since_mass = 0;
                    }
                }
            }
            since_mass += 1;
            it += 1;
        }
        total_iter += it;
        inc_iters.push(it);
        sim.state.stop();
        sim.send_frame(
            obs,
            index,
            &step.name,
            total_iter,
            inc as f64 / set.increments as f64,
            Some(rel),
        );
    }
    sim.state.time = t_end;
    sim.energies.kinetic = 0.0;
    sim.energies.strain_film = sim.fields.tri.iter().map(|o| o.energy).sum();
    sim.energies.strain_bar = sim.fields.bar.iter().map(|o| o.energy).sum();
    sim.energies.load_potential = sim.load_potential();
    sim.energies.contact = sim.contact.as_ref().map_or(0.0, |c| c.energy());
    let report = make_report(
        sim,
        step,
        t0,
        total_iter,
        inc_iters,
        Some(rel),
        flips,
        wall,
        true,
        rigid.as_ref(),
    );
    obs.on_step_end(&report);
    Ok(report)
}

fn make_report(
    sim: &Simulation,
    step: &Step,
    t0: f64,
    iterations: u64,
    inc_iters: Vec<u64>,
    residual: Option<f64>,
    flips: u64,
    wall: Instant,
    converged: bool,
    rigid: Option<&RigidModes>,
) -> StepReport {
    StepReport {
        name: step.name.clone(),
        method: "quasi-static",
        converged,
        interrupted: false,
        iterations,
        increment_iterations: inc_iters,
        t_start: t0,
        t_end: sim.state.time,
        dt: None,
        residual,
        energies: sim.energies,
        energy_balance_error: None,
        state_flips: flips,
        wall_s: wall.elapsed().as_secs_f64(),
        element_force_s: sim.ws.element_time.as_secs_f64(),
        contact: crate::solver::contact_stage::report(sim),
        residual_hotspots: if converged {
            Vec::new()
        } else {
            residual_hotspots(sim)
        },
        rigid_corrections: rigid.map(RigidModes::report),
    }
}

/// [`StepReport::residual_hotspots`] from the last residual evaluation (`Workspace::resid`:
/// free axes only, tied nodes zeroed) and the contact stage's last forces. Once per step that
/// stops short: it allocates.
fn residual_hotspots(sim: &Simulation) -> Vec<crate::solver::ResidualHotspot> {
    let r = &sim.ws.resid;
    let norm2 = |v: &[f64; 3]| v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    let total: f64 = r.iter().map(norm2).sum();
    if total.is_nan() || total <= 0.0 {
        return Vec::new();
    }
    let mut idx: Vec<u32> = (0..r.len() as u32)
        .filter(|&a| norm2(&r[a as usize]) > 0.0)
        .collect();
    // largest first; ties by node index, so the list does not depend on the sort
    idx.sort_unstable_by(|&a, &b| {
        norm2(&r[b as usize])
            .total_cmp(&norm2(&r[a as usize]))
            .then(a.cmp(&b))
    });
    idx.truncate(crate::solver::RESIDUAL_HOTSPOTS);
    let contact = sim.contact.as_ref().map(|c| c.forces());
    idx.into_iter()
        .map(|a| {
            let ra = r[a as usize];
            let m2 = norm2(&ra);
            crate::solver::ResidualHotspot {
                node: a,
                position: sim.state.x[a as usize],
                residual_n: ra,
                magnitude_n: m2.sqrt(),
                share: m2 / total,
                contact_n: contact
                    .and_then(|f| f.get(a as usize))
                    .map_or(0.0, |f| norm2(f).sqrt()),
            }
        })
        .collect()
}

/// Kinetic energy of the current velocities (fictitious masses): the free nodes' part `nodes`
/// if the caller knows it, else summed here, plus the rigid bodies at the current positions.
fn kinetic(sim: &Simulation, body_v: &[([f64; 3], [f64; 3])], nodes: Option<f64>) -> f64 {
    let ws = &sim.ws;
    let mut ke = 0.0;
    if let Some(k) = nodes {
        ke = k;
    } else {
        for (a, v) in sim.state.v.iter().enumerate() {
            if ws.mask[a] & 16 == 0 {
                ke += 0.5 * ws.mass[a] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            }
        }
    }
    for (b, def) in sim.model.bodies.iter().enumerate() {
        let bm = body_mass(def, &sim.state.bodies[b], &sim.state.x, &ws.mass, 0.0);
        let (v, w) = body_v[b];
        let iw = bm.inertia * nalgebra::Vector3::from(w);
        ke += 0.5 * bm.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
            + 0.5 * (iw[0] * w[0] + iw[1] * w[1] + iw[2] * w[2]);
    }
    ke
}

/// `v += r/m` (Δt = 1); returns the free nodes' new kinetic energy and writes each body's
/// into `body_ke`.
fn kd_velocity(
    sim: &mut Simulation,
    body_r: &[([f64; 3], [f64; 3])],
    body_v: &mut [([f64; 3], [f64; 3])],
    body_ke: &mut [f64],
) -> f64 {
    let Simulation {
        model, state, ws, ..
    } = sim;
    let mass = &ws.mass;
    let resid = &ws.resid;
    let mask = &ws.mask;
    state
        .v
        .par_chunks_mut(NODE_CHUNK)
        .zip(ws.node_partial.par_iter_mut())
        .enumerate()
        .for_each(|(ci, (vc, part))| {
            let base = ci * NODE_CHUNK;
            let mut ke = 0.0;
            for k in 0..vc.len() {
                let a = base + k;
                if mask[a] & 16 != 0 {
                    continue;
                }
                let inv = 1.0 / mass[a];
                let v = &mut vc[k];
                for d in 0..3 {
                    v[d] += resid[a][d] * inv;
                }
                ke += 0.5 * mass[a] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            }
            *part = [ke, 0.0, 0.0, 0.0];
        });
    let ke_nodes: f64 = ws.node_partial.iter().map(|p| p[0]).sum();
    for (b, def) in model.bodies.iter().enumerate() {
        let bm = body_mass(def, &state.bodies[b], &state.x, mass, 0.0);
        let (dv, dw) = body_increment(&bm, body_r[b]);
        let (v, w) = &mut body_v[b];
        for k in 0..3 {
            v[k] += dv[k];
            w[k] += dw[k];
        }
        let iw = bm.inertia * nalgebra::Vector3::from(*w);
        body_ke[b] = 0.5 * bm.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
            + 0.5 * (iw[0] * w[0] + iw[1] * w[1] + iw[2] * w[2]);
    }
    ke_nodes
}

/// A body's velocity increment of one iteration, `(F/M, I⁻¹T)`.
fn body_increment(bm: &crate::rigid::BodyMass, r: ([f64; 3], [f64; 3])) -> ([f64; 3], [f64; 3]) {
    let (f, t) = r;
    let inv = bm
        .inertia
        .try_inverse()
        .unwrap_or_else(nalgebra::Matrix3::zeros);
    let dw = inv * nalgebra::Vector3::from(t);
    (
        [f[0] / bm.mass, f[1] / bm.mass, f[2] / bm.mass],
        [dw[0], dw[1], dw[2]],
    )
}

/// Kinetic-energy peak of the free nodes: move them back to the peak, `x −= ½(v − r/m)`, and
/// stop them.
fn kd_reset_nodes(sim: &mut Simulation) {
    let Simulation { state, ws, .. } = sim;
    let mass = &ws.mass;
    let resid = &ws.resid;
    let mask = &ws.mask;
    state
        .x
        .par_chunks_mut(NODE_CHUNK)
        .zip(state.v.par_chunks_mut(NODE_CHUNK))
        .enumerate()
        .for_each(|(ci, (xc, vc))| {
            let base = ci * NODE_CHUNK;
            for k in 0..xc.len() {
                let a = base + k;
                if mask[a] & 16 != 0 {
                    continue;
                }
                let inv = 1.0 / mass[a];
                for d in 0..3 {
                    let v_old = vc[k][d] - resid[a][d] * inv;
                    xc[k][d] -= 0.5 * v_old;
                    vc[k][d] = 0.0;
                }
            }
        });
}

/// Kinetic-energy peak of body `b`: back to the peak, `x −= ½(v − F/M)` (and the rotation),
/// stopped, tied nodes placed.
fn kd_reset_body(
    sim: &mut Simulation,
    b: usize,
    body_r: &[([f64; 3], [f64; 3])],
    body_v: &mut [([f64; 3], [f64; 3])],
) {
    let Simulation {
        model, state, ws, ..
    } = sim;
    let def = &model.bodies[b];
    let bm = body_mass(def, &state.bodies[b], &state.x, &ws.mass, 0.0);
    let (dv, dw) = body_increment(&bm, body_r[b]);
    let (v, w) = body_v[b];
    let bs = &mut state.bodies[b];
    let mut w_old = nalgebra::Vector3::zeros();
    for k in 0..3 {
        bs.position[k] -= 0.5 * (v[k] - dv[k]);
        w_old[k] = w[k] - dw[k];
    }
    rotate(bs, &(-0.5 * w_old));
    place_tied_nodes(def, bs, &model.x0, &mut state.x, &mut state.v);
    body_v[b] = ([0.0; 3], [0.0; 3]);
}

fn kd_reset_no_back(sim: &mut Simulation, body_v: &mut [([f64; 3], [f64; 3])]) {
    sim.state.v.par_iter_mut().for_each(|v| *v = [0.0; 3]);
    body_v.iter_mut().for_each(|b| *b = ([0.0; 3], [0.0; 3]));
}

/// `x += h·v` for the free nodes.
fn move_nodes(sim: &mut Simulation, h: f64) {
    let Simulation { state, ws, .. } = sim;
    let mask = &ws.mask;
    state
        .x
        .par_chunks_mut(NODE_CHUNK)
        .zip(state.v.par_chunks(NODE_CHUNK))
        .enumerate()
        .for_each(|(ci, (xc, vc))| {
            let base = ci * NODE_CHUNK;
            for k in 0..xc.len() {
                if mask[base + k] & 16 != 0 {
                    continue;
                }
                for d in 0..3 {
                    xc[k][d] += h * vc[k][d];
                }
            }
        });
}

/// `x += h·v` for body `b`, its tied nodes placed rigidly.
fn move_body(sim: &mut Simulation, b: usize, body_v: &[([f64; 3], [f64; 3])], h: f64) {
    let Simulation { model, state, .. } = sim;
    let bs = &mut state.bodies[b];
    let (v, w) = body_v[b];
    for k in 0..3 {
        bs.position[k] += h * v[k];
    }
    rotate(bs, &(h * nalgebra::Vector3::from(w)));
    place_tied_nodes(&model.bodies[b], bs, &model.x0, &mut state.x, &mut state.v);
}

/// `x += h·v` for free nodes and bodies (tied nodes placed rigidly).
pub(super) fn move_all(sim: &mut Simulation, body_v: &[([f64; 3], [f64; 3])], h: f64) {
    move_nodes(sim, h);
    for b in 0..sim.model.bodies.len() {
        move_body(sim, b, body_v, h);
    }
}

fn power(
    sim: &Simulation,
    body_r: &[([f64; 3], [f64; 3])],
    body_v: &[([f64; 3], [f64; 3])],
) -> f64 {
    let mut p = 0.0;
    for (a, v) in sim.state.v.iter().enumerate() {
        if sim.ws.mask[a] & 16 == 0 {
            let r = sim.ws.resid[a];
            p += r[0] * v[0] + r[1] * v[1] + r[2] * v[2];
        }
    }
    for (b, (f, t)) in body_r.iter().enumerate() {
        let (v, w) = body_v[b];
        for k in 0..3 {
            p += f[k] * v[k] + t[k] * w[k];
        }
    }
    p
}

/// FIRE mixing `v ← (1−α)v + α|v|·F̂` in the mass-weighted metric.
fn mix_velocity(
    sim: &mut Simulation,
    body_r: &[([f64; 3], [f64; 3])],
    body_v: &mut [([f64; 3], [f64; 3])],
    alpha: f64,
) {
    let mut vn2 = 0.0;
    let mut fn2 = 0.0;
    for (a, v) in sim.state.v.iter().enumerate() {
        if sim.ws.mask[a] & 16 == 0 {
            let m = sim.ws.mass[a];
            let r = sim.ws.resid[a];
            vn2 += m * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            fn2 += (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) / m;
        }
    }
    if fn2 <= 0.0 {
        return;
    }
    let scale = (vn2 / fn2).sqrt();
    let Simulation { state, ws, .. } = sim;
    for (a, v) in state.v.iter_mut().enumerate() {
        if ws.mask[a] & 16 == 0 {
            let m = ws.mass[a];
            for d in 0..3 {
                v[d] = (1.0 - alpha) * v[d] + alpha * scale * ws.resid[a][d] / m;
            }
        }
    }
    for (b, (f, t)) in body_r.iter().enumerate() {
        let _ = (f, t);
        let (v, w) = &mut body_v[b];
        for k in 0..3 {
            v[k] *= 1.0 - alpha;
            w[k] *= 1.0 - alpha;
        }
    }
}

fn fire_step(
    sim: &mut Simulation,
    body_r: &[([f64; 3], [f64; 3])],
    body_v: &mut [([f64; 3], [f64; 3])],
    h: f64,
) {
    {
        let Simulation {
            model, state, ws, ..
        } = sim;
        for (a, v) in state.v.iter_mut().enumerate() {
            if ws.mask[a] & 16 == 0 {
                let inv = h / ws.mass[a];
                for d in 0..3 {
                    v[d] += inv * ws.resid[a][d];
                }
            }
        }
        for (b, def) in model.bodies.iter().enumerate() {
            let bm = body_mass(def, &state.bodies[b], &state.x, &ws.mass, 0.0);
            let (f, t) = body_r[b];
            let inv = bm
                .inertia
                .try_inverse()
                .unwrap_or_else(nalgebra::Matrix3::zeros);
            let dw = inv * nalgebra::Vector3::from(t);
            let (v, w) = &mut body_v[b];
            for k in 0..3 {
                v[k] += h * f[k] / bm.mass;
                w[k] += h * dw[k];
            }
        }
    }
    move_all(sim, body_v, h);
}
