//! SF420 shear test b (REFERENCE.md "Membrane in shear", PROCEDURES.md §1): the end-of-ramp
//! shear force with 1, 2 (and 3) pseudoelastic increments per ramp, on a coarse mesh, and the
//! mean wrinkle angle. Only the ramp is run (the reference figures are at the end of the ramp;
//! the 13 583 s hold does not change them).
//!
//! The full-size figures of docs/VALIDATION.md come from the ignored `sf420_validation_table`:
//! `SF420_TRIANGLES=2000 SF420_CASES=sep,angles cargo test --release -p cleft-core --test
//! shear_sf420 -- --ignored sf420_validation_table --nocapture` (~10 min; `cargo test`, because
//! nextest's 600 s timeout stops it).

use cleft_core::NoObserver;
use cleft_core::materials::sf420::Superposition;
use cleft_core::procedure::shear::{
    Sf420Test, ShearConfig, ShearMethod, ShearResult, ShearSchedule, read_sf420_tests, run_shear,
};

/// REFERENCE.md: test b end-of-ramp force for 1, 2, 3 increments, N (reference FE, rel. 5%).
const REFERENCE_FORCE_N: [f64; 3] = [16.445, 18.970, 20.117];
/// REFERENCE.md mean wrinkle angles, degrees: machine (M) and transverse (T) direction.
const REFERENCE_ANGLE_M: f64 = 44.6;
const REFERENCE_ANGLE_T: f64 = 48.3;

/// Coarse CI mesh: 8 × 24 cells (H/16), small enough for a few seconds per increment count.
const COARSE: usize = 200;

fn test_row(letter: &str) -> Sf420Test {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/sf420_shear_tests.csv"
    );
    read_sf420_tests(std::path::Path::new(path))
        .unwrap()
        .into_iter()
        .find(|t| t.test == letter)
        .unwrap()
}

/// Test `letter` up to the end of its loading ramp.
fn ramp(letter: &str, increments: usize, triangles: usize, sup: Superposition) -> ShearResult {
    let t = test_row(letter);
    let mut cfg = ShearConfig::sf420_with(&t, increments, triangles, ShearMethod::QuasiStatic, sup);
    cfg.schedule = ShearSchedule::ramp_hold_unload(t.t_l, 0.0, None);
    let (_, r) = run_shear(&cfg, &mut NoObserver).unwrap();
    println!(
        "test {letter} {sup:?} m={increments} n={}: F_end_of_ramp {:.4} N, angle mid {:.2}°, \
         mean {:.2}°, states {}/{}/{}, iterations {:?}, {:.1} s",
        r.n_triangles,
        r.shear_force_end_of_ramp,
        r.wrinkle_angle_mid_deg,
        r.wrinkle_angle_mean_deg,
        r.n_taut,
        r.n_wrinkled,
        r.n_slack,
        r.iterations,
        r.wall_s
    );
    r
}

/// One increment: the reference force 16.445 N ± 5% (REFERENCE.md), for either definition of
/// the superposition (they coincide for one increment, a check of the dispatch).
#[test]
fn sf420_b_one_increment_force_matches_reference() {
    let r = ramp("b", 1, COARSE, Superposition::Separate);
    let rel = r.shear_force_end_of_ramp / REFERENCE_FORCE_N[0] - 1.0;
    assert!(
        rel.abs() < 0.05,
        "F1 = {} N ({rel:+.3})",
        r.shear_force_end_of_ramp
    );
    let c = ramp("b", 1, COARSE, Superposition::Coupled);
    assert_eq!(c.shear_force_end_of_ramp, r.shear_force_end_of_ramp);
    assert!(r.sigma2_min >= -1e-9 * r.sigma1_mid.abs());
}

/// Two increments as the reference's separate analyses: 18.970 N ± 5%, and the rise over one
/// increment within 5% of the reference's 18.970/16.445 = 1.154. The coupled definition
/// (PHYSICS.md §4.5 as written) rises by only ~2% (the uniform tension-field estimate is 1.017,
/// docs/VALIDATION.md), far from 1.154: checked too, so that the difference stays documented.
#[test]
fn sf420_b_two_increments_separate_analyses_match_reference() {
    let f1 = ramp("b", 1, COARSE, Superposition::Separate).shear_force_end_of_ramp;
    let f2 = ramp("b", 2, COARSE, Superposition::Separate).shear_force_end_of_ramp;
    let rel = f2 / REFERENCE_FORCE_N[1] - 1.0;
    assert!(rel.abs() < 0.05, "F2 = {f2} N ({rel:+.3})");
    let ratio = f2 / f1;
    let want = REFERENCE_FORCE_N[1] / REFERENCE_FORCE_N[0];
    assert!(
        (ratio / want - 1.0).abs() < 0.05,
        "F2/F1 = {ratio} vs {want}"
    );
    let c2 = ramp("b", 2, COARSE, Superposition::Coupled).shear_force_end_of_ramp;
    assert!(
        c2 > f1 && c2 / f1 < 1.05,
        "coupled F2/F1 = {} (tension-field estimate 1.017)",
        c2 / f1
    );
}

/// Full-size table for docs/VALIDATION.md (ignored: minutes in release). Mesh from
/// `SF420_TRIANGLES` (default 2000); prints every figure, asserts nothing beyond running.
#[test]
#[ignore]
fn sf420_validation_table() {
    let n: usize = std::env::var("SF420_TRIANGLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let which = std::env::var("SF420_CASES").unwrap_or_else(|_| "sep,coupled,angles".into());
    if which.contains("sep") {
        for m in 1..=3 {
            let r = ramp("b", m, n, Superposition::Separate);
            println!(
                "  -> vs reference {:.3} N: {:+.2}%",
                REFERENCE_FORCE_N[m - 1],
                100.0 * (r.shear_force_end_of_ramp / REFERENCE_FORCE_N[m - 1] - 1.0)
            );
        }
    }
    if which.contains("coupled") {
        for m in 2..=3 {
            ramp("b", m, n, Superposition::Coupled);
        }
    }
    if which.contains("angles") {
        println!("reference mean wrinkle angles: M {REFERENCE_ANGLE_M}°, T {REFERENCE_ANGLE_T}°");
        for letter in ["c", "d"] {
            ramp(letter, 2, n, Superposition::Separate);
        }
    }
}
