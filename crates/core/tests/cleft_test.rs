//! The constraint-shift clefting test end to end on the 48-lobe test balloon (coarse mesh), with
//! checks that hold for any honest implementation: every step converges, the shape has settled
//! (volume unchanged between the last two release sub-steps to the procedure's tolerance), CF6 is
//! the percent volume gain computed from the two volumes, energies are finite, the final mesh has
//! no intersecting film triangles, the seeding step really broke the symmetry (the free bottom
//! fitting moved sideways), and the flat-facet design — which follows the smooth surface and has
//! no excess lobe material to fold (PHYSICS.md §2.2, REFERENCE.md: flat facets redeploy) —
//! deploys (CF6 < 0.8).

use cleft_core::cleft_test::{CleftTestConfig, cf6, cleft_test};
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
