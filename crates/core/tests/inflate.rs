//! Symmetric inflation (PROCEDURES.md §2) of the 48-lobe test balloon (data/designs/test-48.toml):
//! the full hull and the half-lobe sector agree, the hull result is cyclically symmetric, and it
//! stays put over three constant-load restarts. Coarse meshes so CI stays quick.

use cleft_core::NoObserver;
use cleft_core::geometry::{Design, Resolution};
use cleft_core::loads::HydrostaticPressure;
use cleft_core::procedure::inflate::{InflateConfig, Symmetry, inflate, prepare};
use cleft_core::{Amplitude, external::LoadContext};
use std::path::PathBuf;

fn test48() -> Design {
    Design::load(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/designs/test-48.toml"))
        .unwrap()
}

#[test]
fn test48_hull_matches_sector_is_cyclic_and_stays_put_over_three_constant_load_steps() {
    let d = test48();
    let res = Resolution::new(8, 2).unwrap();
    let mut cfg = InflateConfig::for_design(&d, res, Symmetry::FullHull);
    cfg.hold_steps = 3;
    let hull = inflate(&d, &cfg, &mut NoObserver).unwrap();
    let s = &hull.summary;
    assert!(s.converged, "{s:?}");
    assert_eq!(s.steps.len(), 5);
    // it inflated: volume above the unstrained lobed volume under 10 Pa, tendons in tension
    let v0 = hull.balloon.mesh.initial_volume();
    assert!(
        s.steps[0].volume_m3 > v0,
        "{} vs unstrained {v0}",
        s.steps[0].volume_m3
    );
    assert!(s.equator_tendon_force_n > 0.0);
    // stays put: the three restarts change the volume by < 1e-9 relative and move no node far
    let after_gradient = s.steps[1].volume_m3;
    for h in &s.steps[2..] {
        assert!(h.converged);
        assert!((h.volume_m3 / after_gradient - 1.0).abs() < 1e-9, "{h:?}");
    }
    // cyclic symmetry: lobe k rotated back by 2πk/n matches lobe 0 to 1e-6 of the radius
    let m = &hull.balloon.mesh;
    let x = &hull.sim.state.x;
    let theta = 2.0 * std::f64::consts::PI / d.lobes as f64;
    let per = 2 * m.half_lobe_intervals;
    let mut worst: f64 = 0.0;
    for (n, p) in x.iter().enumerate() {
        let (l, base) = (m.node_lobe[n] as usize, n - m.node_lobe[n] as usize * per);
        let (sn, cs) = (-(l as f64) * theta).sin_cos();
        let q = [cs * p[0] - sn * p[1], sn * p[0] + cs * p[1], p[2]];
        let r = x[base];
        worst = worst
            .max(((q[0] - r[0]).powi(2) + (q[1] - r[1]).powi(2) + (q[2] - r[2]).powi(2)).sqrt());
    }
    assert!(worst < 1e-6 * d.curve.radius, "cyclic asymmetry {worst} m");
    assert_eq!(s.cyclic_asymmetry_m, Some(worst));
    // the sector gives the same volume (1e-4) and, replicated, the same shape
    let cfg_s = InflateConfig {
        symmetry: Symmetry::HalfLobeSector,
        hold_steps: 0,
        ..cfg.clone()
    };
    let sec = inflate(&d, &cfg_s, &mut NoObserver).unwrap();
    assert!(sec.summary.converged);
    let (vh, vs) = (s.shape.volume_m3, sec.summary.shape.volume_m3);
    assert!((vs / vh - 1.0).abs() < 1e-4, "sector {vs} vs hull {vh}");
    let (eh, es) = (s.strain.total_j, sec.summary.strain.total_j);
    assert!(
        (es / eh - 1.0).abs() < 1e-3,
        "strain energy sector {es} vs hull {eh}"
    );
    let rep = sec.hull_positions();
    let dmax = rep
        .iter()
        .zip(x)
        .map(|(a, b)| {
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
        })
        .fold(0.0, f64::max);
    assert!(
        dmax < 1e-4 * d.curve.radius,
        "replicated sector differs from hull by {dmax} m"
    );
}

#[test]
fn closed_hull_pressure_has_zero_resultant_and_the_hydrostatic_potential() {
    // A closed hull under uniform pressure: the resultant of the pressure on film + discs is zero
    // (Σ p·a over a closed surface vanishes) — an independent check of the disc fans' orientation.
    let d = test48();
    let cfg = InflateConfig::for_design(&d, Resolution::new(8, 2).unwrap(), Symmetry::FullHull);
    let (b, sim, _) = prepare(&d, &cfg).unwrap();
    let mut p = HydrostaticPressure::new(&b.mesh, b.bottom, b.top, 10.0, 0.0);
    let mut f = vec![[0.0; 3]; b.model.n_nodes()];
    let mut body = vec![Default::default(); b.model.bodies.len()];
    let ctx = LoadContext {
        model: &b.model,
        time: 0.0,
        factor: Amplitude::Constant(1.0).value(0.0),
        bodies: &sim.state.bodies,
    };
    use cleft_core::ExternalLoad;
    p.add_forces(&ctx, &sim.state.x, &mut f, &mut body);
    let mut total = [0.0; 3];
    for fi in &f {
        for k in 0..3 {
            total[k] += fi[k];
        }
    }
    for bl in &body {
        let bl: &cleft_core::rigid::BodyLoad = bl;
        for k in 0..3 {
            total[k] += bl.force[k];
        }
    }
    let scale = 10.0 * b.mesh.reference_area();
    for k in 0..3 {
        assert!(total[k].abs() < 1e-12 * scale, "resultant {total:?}");
    }
    // and the potential is −Δp·V for a uniform pressure
    let v = b
        .mesh
        .enclosed_volume(&sim.state.x, b.mesh.bottom_centre, b.mesh.top_centre);
    let pot = p.potential(&ctx, &sim.state.x).unwrap();
    assert!(
        (pot / (-10.0 * v) - 1.0).abs() < 1e-12,
        "{pot} vs {}",
        -10.0 * v
    );
    // with a gradient b = 1: −Π = ∫(z − z_D) dV = V·(z̄ − z_D), and the mesh is mirror-symmetric
    // about the equator, so its centroid is midway between the fitting centres
    let g = HydrostaticPressure::new(&b.mesh, b.bottom, b.top, 0.0, 1.0);
    let pg = -g.potential(&ctx, &sim.state.x).unwrap();
    let zd = b.mesh.bottom_centre[2];
    let zmid = 0.5 * (b.mesh.bottom_centre[2] + b.mesh.top_centre[2]);
    assert!(
        (pg / (v * (zmid - zd)) - 1.0).abs() < 1e-10,
        "{pg} vs {}",
        v * (zmid - zd)
    );
}

/// `InflateConfig::contact` (`cleft inflate --contact on`): the symmetric inflation folds
/// nothing, so no contact pair is ever active and the result has the same bits as without;
/// the summary says contact was on and counts no intersecting film triangles either way.
#[test]
fn test48_hull_inflates_the_same_with_contact_on() {
    let d = test48();
    let mut cfg = InflateConfig::for_design(&d, Resolution::new(8, 2).unwrap(), Symmetry::FullHull);
    let off = inflate(&d, &cfg, &mut NoObserver).unwrap();
    cfg.contact = true;
    let on = inflate(&d, &cfg, &mut NoObserver).unwrap();
    let (a, b) = (&off.summary, &on.summary);
    assert!(a.converged && b.converged);
    assert!(!a.contact && b.contact);
    assert_eq!((a.intersections, b.intersections), (0, 0));
    for st in &b.steps {
        let c = st
            .contact
            .as_ref()
            .expect("contact statistics of a step with contact");
        assert_eq!(c.max_active_pairs, 0, "{}: {c:?}", st.name);
    }
    assert!(a.steps.iter().all(|s| s.contact.is_none()));
    assert_eq!(a.iterations, b.iterations);
    assert_eq!(a.shape.volume_m3.to_bits(), b.shape.volume_m3.to_bits());
    let json = on.summary_json(&cfg, &b.strain);
    assert_eq!(json["contact"], true);
    assert_eq!(json["intersections"], 0);
}

/// Regression (session 14): a uniform suction has no inflated equilibrium. The test-48 hull
/// inflated at Δp_D = −1 Pa collapsed through itself to an inverted shape (V = −26.5 m³, the
/// sector's relaxation "converged" there) and a clefting test from it reported CF6 = −93%; now
/// the inflation refuses a Δp_D that is not positive, naming the field, before any work.
#[test]
fn a_symmetric_inflation_at_zero_or_negative_dp_bottom_is_refused() {
    let d = test48();
    for dp in [-1.0, 0.0, f64::NAN] {
        let mut cfg =
            InflateConfig::for_design(&d, Resolution::new(8, 2).unwrap(), Symmetry::HalfLobeSector);
        cfg.dp_bottom = dp;
        match inflate(&d, &cfg, &mut NoObserver) {
            Err(cleft_core::CoreError::BadParameter { field, .. }) => {
                assert!(field.contains("dp_bottom"), "{field}")
            }
            other => panic!(
                "Δp_D = {dp}: expected BadParameter, got {:?}",
                other.map(|i| i.summary.shape.volume_m3)
            ),
        }
    }
}

#[test]
fn the_fused_gas_pressure_gives_the_bits_of_the_pressure_loads_own_path() {
    // `Simulation::evaluate` (as every solver loop) evaluates the film part of the gas pressure
    // inside the element pass when it is the first load. Reference: the loads' own
    // `add_forces`, called by `external_forces` with nothing fused. A deformed hull (so the
    // area vectors are not the reference ones), a gradient, an amplitude, a height below which
    // the pressure is off and three triangles switched off, then gravity.
    use cleft_core::Gravity;
    use cleft_core::solver::assembly::{external_forces, fusable_pressure};
    let d = test48();
    let cfg = InflateConfig::for_design(&d, Resolution::new(8, 2).unwrap(), Symmetry::FullHull);
    let (b, mut sim, _) = prepare(&d, &cfg).unwrap();
    for (n, p) in sim.state.x.iter_mut().enumerate() {
        let s = (n as f64 * 0.37).sin();
        p[0] *= 1.0 + 0.02 * s;
        p[2] += 0.05 * (n as f64 * 0.11).cos();
    }
    let z_mid = 0.5 * (b.mesh.bottom_centre[2] + b.mesh.top_centre[2]);
    let pressure = HydrostaticPressure::new(&b.mesh, b.bottom, b.top, 10.0, 0.1)
        .off_below(0.3 * z_mid)
        .without_triangles(&[0, 5, 17]);
    sim.add_load(Box::new(pressure), Amplitude::Constant(0.7));
    sim.add_load(Box::new(Gravity::default()), Amplitude::Constant(1.0));
    assert!(fusable_pressure(&sim.model, &sim.state, &sim.loads).is_some());
    // twice: the fused gather must overwrite the last evaluation's forces, not add to them
    sim.evaluate();
    sim.evaluate();
    let (fused_f, fused_body) = (sim.fields.f_ext.clone(), sim.fields.body_load.clone());
    assert!(fused_f.iter().any(|f| f[0] != 0.0), "the pressure acts");
    let mut body = fused_body.clone();
    external_forces(
        &sim.model,
        &sim.state,
        &mut sim.loads,
        &mut sim.fields,
        &mut body,
    );
    for (n, (a, r)) in fused_f.iter().zip(&sim.fields.f_ext).enumerate() {
        assert_eq!(
            a.map(f64::to_bits),
            r.map(f64::to_bits),
            "node {n}: {a:?} vs {r:?}"
        );
    }
    for (a, r) in fused_body.iter().zip(&body) {
        assert_eq!(a.force, r.force);
        assert_eq!(a.torque, r.torque);
    }
    // Gravity first: nothing fused (the pressure is no longer the first load to add), the same
    // forces to round-off.
    sim.loads.swap(0, 1);
    assert!(fusable_pressure(&sim.model, &sim.state, &sim.loads).is_none());
    sim.evaluate();
    let scale = fused_f
        .iter()
        .map(|f| f[0].abs().max(f[1].abs()).max(f[2].abs()))
        .fold(0.0, f64::max);
    for (a, r) in fused_f.iter().zip(&sim.fields.f_ext) {
        for k in 0..3 {
            assert!((a[k] - r[k]).abs() <= 1e-12 * scale, "{a:?} vs {r:?}");
        }
    }
}

#[test]
fn tendon_stations_run_bar_midpoint_by_midpoint_over_the_taylor_arc_between_the_rims() {
    // The x axis of the tendon-force figure: each bar's middle, in unstressed length from the
    // tendon's bottom end. Independent figure: the tendon runs along the Taylor curve between
    // the fitting rims, so its bars (chords of that arc) add up to just under the arc length:
    // m chords of an arc turning through Θ fall short by about (Θ/m)²/24, 0.6% for Θ = π and
    // the 8 bars here (0.78% measured: the Taylor curve bends most at the equator).
    let d = test48();
    let cfg = InflateConfig::for_design(&d, Resolution::new(8, 2).unwrap(), Symmetry::FullHull);
    let (balloon, sim, _) = prepare(&d, &cfg).unwrap();
    let stations = cleft_core::measure::tendon_stations(&balloon);
    let forces = cleft_core::measure::tendon_forces(&balloon, &sim);
    assert_eq!(stations.len(), d.lobes);
    let (sb, st) = d.film_range();
    let arc = st - sb;
    for (seam, s) in stations.iter().enumerate() {
        assert_eq!(s.len(), forces[seam].len(), "seam {seam}");
        let l0: Vec<f64> = (balloon.model.bars.l0.iter().zip(&balloon.mesh.bar_seam))
            .filter(|(_, k)| **k == seam as u32)
            .map(|(l, _)| *l)
            .collect();
        let mut before = 0.0;
        for (k, (&sk, &lk)) in s.iter().zip(&l0).enumerate() {
            assert!(
                (sk - (before + lk / 2.0)).abs() < 1e-12,
                "seam {seam} bar {k}"
            );
            before += lk;
        }
        let total = s[s.len() - 1] + l0[l0.len() - 1] / 2.0;
        let short = (arc - total) / arc;
        assert!(
            (0.0..1e-2).contains(&short),
            "seam {seam}: bars {total} m, Taylor arc between the rims {arc} m"
        );
    }
}
