//! The constraint-shift clefting test end to end on the 48-lobe test balloon (coarse mesh), with
//! checks that hold for any honest implementation: every step converges, the shape has settled
//! (volume unchanged between the last two release sub-steps to the procedure's tolerance), CF6 is
//! the percent volume gain computed from the two volumes, energies are finite, the final mesh has
//! no intersecting film triangles, the seeding step really broke the symmetry (the free bottom
//! fitting moved sideways), and the flat-facet design — which follows the smooth surface and has
//! no excess lobe material to fold (PHYSICS.md §2.2, REFERENCE.md: flat facets redeploy) —
//! deploys (CF6 < 0.8).

use cleft_core::cleft_test::{CleftTestConfig, TopFitting, cf6, cleft_test};
use cleft_core::geometry::{Design, Resolution};
use cleft_core::observer::NoObserver;

fn design() -> Design {
    Design::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/designs/test-48.toml"
    ))
    .unwrap()
}

#[test]
fn clefting_test_of_the_48_lobe_flat_facet_balloon_runs_end_to_end_and_deploys() {
    let d = design();
    let res = Resolution::new(16, 2).unwrap();
    let cfg = CleftTestConfig::for_design(&d, res);
    let t = cleft_test(&d, &cfg, &mut NoObserver).unwrap();
    let s = &t.summary;
    assert!(s.converged, "steps: {:#?}", s.steps);
    let names: Vec<&str> = s.steps.iter().map(|st| st.name.as_str()).collect();
    assert!(names.contains(&"seed cleft"), "{names:?}");
    // settled: the last two release sub-steps agree in volume to the tolerance
    let rel: Vec<f64> = s
        .steps
        .iter()
        .filter(|st| st.name.starts_with("release"))
        .map(|st| st.volume_m3)
        .collect();
    assert!(rel.len() >= 2, "{rel:?}");
    let (a, b) = (rel[rel.len() - 2], rel[rel.len() - 1]);
    assert!(
        ((b - a) / b).abs() < cfg.volume_tolerance,
        "release volumes {rel:?}"
    );
    assert!(s.v_sym_m3 > 0.0 && s.v_cleft_m3 > 0.0);
    assert_eq!(s.cf6, cf6(s.v_sym_m3, s.v_cleft_m3));
    assert!((s.cf6 - (s.v_cleft_m3 / s.v_sym_m3 - 1.0) * 100.0).abs() < 1e-12);
    for e in [
        s.strain_energy_sym_j,
        s.strain_energy_cleft_j,
        s.delta_total_j,
        s.delta_total_potential_j,
    ] {
        assert!(e.is_finite());
    }
    assert_eq!(s.intersections, 0);
    // the seed broke symmetry: the free bottom fitting moved, also sideways
    // (a symmetric seed would leave it on the axis to round-off, ~1e-12 R)
    let r = d.curve.radius;
    assert!(
        s.seed_lateral_shift_m > 1e-4 * r,
        "seed moved the bottom fitting {} m sideways",
        s.seed_lateral_shift_m
    );
    // the seed's own cleft, measured where the release starts: contact held the film apart
    // there too, and the depth is a finite, non-negative count of lobes
    assert_eq!(s.seed_intersections, 0);
    assert!(
        s.seed_lobes_ingested.is_finite() && s.seed_lobes_ingested >= 0.0,
        "seed lobes {}",
        s.seed_lobes_ingested
    );
    assert_eq!(t.fields.x_sym.len(), t.fields.x_cleft.len());
    assert!(s.bottom_fitting_shift_m.is_finite());
    // a flat facet deploys
    assert!(s.cf6 < 0.8 && !s.clefted, "CF6 = {}", s.cf6);
    assert!(
        s.lobes_ingested < 0.5,
        "lobes ingested {}",
        s.lobes_ingested
    );
}

/// Mean of the top-rim nodes: the fitting centre, up to the small tilt of the rigid rim (the
/// rim's node mean lies a hair off the centre, so a rotation moves it by ~1e-7 R).
fn top_rim_centre(t: &cleft_core::cleft_test::CleftTest, x: &[[f64; 3]]) -> [f64; 3] {
    let rim = &t.balloon.mesh.top_rim;
    let mut c = [0.0; 3];
    for &n in rim {
        for k in 0..3 {
            c[k] += x[n as usize][k] / rim.len() as f64;
        }
    }
    c
}

/// `TopFitting::FreeVertical`: the top fitting keeps its axis position but rises or sinks;
/// `Held` (default) keeps it where the symmetric state left it.
#[test]
fn top_fitting_free_vertical_moves_only_along_the_axis_and_held_stays() {
    let d = design();
    let res = Resolution::new(8, 2).unwrap();
    let r = d.curve.radius;
    for top in [TopFitting::Held, TopFitting::FreeVertical] {
        let mut cfg = CleftTestConfig::for_design(&d, res);
        cfg.top_fitting = top;
        cfg.contact = false;
        let t = cleft_test(&d, &cfg, &mut NoObserver).unwrap();
        assert_eq!(t.summary.top_fitting, top);
        assert!(t.summary.converged);
        let a = top_rim_centre(&t, &t.fields.x_sym);
        let b = top_rim_centre(&t, &t.fields.x_cleft);
        let horizontal = (b[0] - a[0]).hypot(b[1] - a[1]);
        let vertical = (b[2] - a[2]).abs();
        assert!(
            horizontal < 1e-6 * r,
            "{top:?}: moved {horizontal} m sideways"
        );
        match top {
            TopFitting::Held => assert!(vertical < 1e-6 * r, "held, moved {vertical} m"),
            TopFitting::FreeVertical => assert!(vertical > 1e-4 * r, "free, moved {vertical} m"),
        }
    }
}

/// A seed that misses its tolerance (cap of 50 iterations) ends the test there by default; with
/// `continue_unconverged_seed` the release runs from the seed's shape and the summary keeps the
/// test unconverged while saying that the release itself converged.
#[test]
fn an_unconverged_seed_stops_the_test_unless_asked_to_continue() {
    let d = design();
    let res = Resolution::new(8, 2).unwrap();
    for go_on in [false, true] {
        let mut cfg = CleftTestConfig::for_design(&d, res);
        cfg.contact = false;
        cfg.seed_max_iterations = Some(50);
        cfg.continue_unconverged_seed = go_on;
        let t = cleft_test(&d, &cfg, &mut NoObserver).unwrap();
        let s = &t.summary;
        let seed = s.steps.iter().find(|st| st.name == "seed cleft").unwrap();
        assert!(!seed.converged && seed.iterations == 50, "{seed:?}");
        assert!(!s.converged && !s.seed_converged);
        let releases: Vec<_> = s
            .steps
            .iter()
            .filter(|st| st.name.starts_with("release"))
            .collect();
        if go_on {
            assert!(releases.len() >= 2, "{:#?}", s.steps);
            assert!(releases.iter().all(|st| st.converged));
            assert!(s.release_converged);
            let (a, b) = (
                releases[releases.len() - 2].volume_m3,
                releases[releases.len() - 1].volume_m3,
            );
            assert!(((b - a) / b).abs() < cfg.volume_tolerance);
        } else {
            assert!(releases.is_empty(), "{:#?}", s.steps);
            assert!(!s.release_converged);
        }
    }
}
