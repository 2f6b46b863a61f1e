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

/// Force ratios `F_m/F_1` of test b in the linear range (δx/10: every stress below σ0, so g2 = a_σ = 1
/// and the superposition is linear): with increment `i` applied at `t_{i−1} = (i−1)·t_L/m` and
/// observed at `t_L` (PHYSICS.md §4.5), `F_m/F_1 = (1/m)·Σ_i D11(t_L)/D11(t_L − t_{i−1})`,
/// `D11(t) = D0 + ΔD(t/a_T)` at 294.65 K (a_T = 0.570897), hand-computed from sf420_prony.csv:
/// D11 = 3.599144e-3 (t_L), 3.504663e-3 (2t_L/3), 3.445237e-3 (t_L/2), 3.353074e-3 (t_L/3) MPa⁻¹.
/// Other time rules give other ratios (each increment over its own t_L/m: 1.0447 / 1.0734;
/// increments at the sub-step midpoints: 1.0142 / 1.0218).
const LINEAR_RATIO: [f64; 3] = [1.0, 1.022336, 1.033448];

/// The increments' time points and strain bookkeeping for m = 1, 2, 3, in the linear range: the FE
/// force ratios equal the hand-computed compliance ratios to 5e-4 (3e-5 seen; the rest is geometric
/// nonlinearity and the edges; 216 triangles).
#[test]
fn sf420_b_linear_range_increments_follow_the_compliance_ratio() {
    let t = test_row("b");
    let f: Vec<f64> = (1..=3)
        .map(|m| {
            let mut cfg = ShearConfig::sf420_with(
                &t,
                m,
                COARSE,
                ShearMethod::QuasiStatic,
                Superposition::Separate,
            );
            cfg.delta_x *= 0.1;
            cfg.schedule = ShearSchedule::ramp_hold_unload(t.t_l, 0.0, None);
            run_shear(&cfg, &mut NoObserver)
                .unwrap()
                .1
                .shear_force_end_of_ramp
        })
        .collect();
    println!(
        "linear range: forces {f:?}, ratios {:?}",
        f.iter().map(|v| v / f[0]).collect::<Vec<_>>()
    );
    for m in 1..3 {
        let ratio = f[m] / f[0];
        assert!(
            (ratio / LINEAR_RATIO[m] - 1.0).abs() < 5e-4,
            "F{}/F1 = {ratio} vs {} (forces {f:?})",
            m + 1,
            LINEAR_RATIO[m]
        );
    }
}

/// Uniform simple-shear wrinkle angles (tension direction from +x, the shear direction), computed
/// independently of the code: the total Green strain (E11, E22, γ12) = (0, γ²/2, γ) of
/// `u_x = γ·y` (material axes along x, y for M; rotated by 90° for T) written as a uniaxial
/// stress `σ·Ŝ·(n⊗n)` along `n` plus an over-contraction `β·(m⊗m)` across it (`m ⟂ n`, `β ≤ 0`,
/// `σ > 0`), `Ŝ` the SF420 compliance shape at 294.65 K (S12 = −0.58, S22 = 0.742375,
/// S66 = 4.45): the root of `det[Ŝ(n⊗n), m⊗m, E] = 0` by bisection (a plain Python script,
/// docs/VALIDATION.md). Test b (M, γ = 3.36/128): 47.722°; test d (T, γ = 3.34/128): 43.375°.
/// The principal strain direction is 45.38°; the stiffer transverse direction (S22 < 1) pulls
/// the tension towards itself: above 45° for M, below for T.
const UNIFORM_ANGLE_B_M: f64 = 47.722;
const UNIFORM_ANGLE_D_T: f64 = 43.375;

/// The mid-line wrinkle angles of tests b (M) and d (T), two increments (PROCEDURES.md §1), within
/// 1.5° of the uniform simple-shear values (the mid-line is not exactly in simple shear: the
/// 2 000-triangle runs sit 0.8° / 1.2° above them), which puts M above and T below 45°. This pins
/// the M/T orientation of `machine_along_x` and the angle convention; REFERENCE.md's 44.6° (M) /
/// 48.3° (T) are the mirror image of these (docs/VALIDATION.md) and are not asserted.
#[test]
fn sf420_wrinkle_angles_lean_towards_the_stiffer_transverse_direction() {
    let b = ramp("b", 2, COARSE, Superposition::Separate);
    let d = ramp("d", 2, COARSE, Superposition::Separate);
    let (am, at) = (b.wrinkle_angle_mid_deg, d.wrinkle_angle_mid_deg);
    assert!(
        (am - UNIFORM_ANGLE_B_M).abs() < 1.5,
        "M: {am}° vs {UNIFORM_ANGLE_B_M}°"
    );
    assert!(
        (at - UNIFORM_ANGLE_D_T).abs() < 1.5,
        "T: {at}° vs {UNIFORM_ANGLE_D_T}°"
    );
    assert!(am > 45.38 && at < 45.38, "M {am}°, T {at}°");
}

/// The reference's "each increment in a separate analysis" taken literally (PHYSICS.md §4.5): `m`
/// independent one-increment runs, run `i` loaded by its own displacement increment `δx/m` from
/// the unstrained sheet, with the pseudoelastic film of the interval `interval(i)` (the run's
/// ramp lasts that long and is observed at its end), and the end forces summed. For one
/// increment this is the plain one-step run. Returns the summed force and the forces of the runs.
fn separate_runs(
    letter: &str,
    m: usize,
    triangles: usize,
    interval: impl Fn(usize) -> f64,
) -> (f64, Vec<f64>) {
    let t = test_row(letter);
    let forces: Vec<f64> = (1..=m)
        .map(|i| {
            let mut cfg = ShearConfig::sf420(&t, 1, triangles, ShearMethod::QuasiStatic);
            cfg.delta_x /= m as f64;
            cfg.schedule = ShearSchedule::ramp_hold_unload(interval(i), 0.0, None);
            let (_, r) = run_shear(&cfg, &mut NoObserver).unwrap();
            r.shear_force_end_of_ramp
        })
        .collect();
    let total = forces.iter().sum();
    println!(
        "test {letter} separate runs m={m} n={triangles}: F_end_of_ramp {total:.4} N = sum of {forces:.4?}"
    );
    (total, forces)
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
    // PHYSICS.md §4.5 as written: increment i applied at t_{i-1} = (i-1)·t_L/m, observed at t_L.
    if which.contains("runs") {
        let t_l = test_row("b").t_l;
        for m in 2..=3 {
            let (f, _) = separate_runs("b", m, n, |i| t_l - (i - 1) as f64 * t_l / m as f64);
            println!(
                "  -> vs reference {:.3} N: {:+.2}%",
                REFERENCE_FORCE_N[m - 1],
                100.0 * (f / REFERENCE_FORCE_N[m - 1] - 1.0)
            );
        }
    }
    // Alternative reading (not PHYSICS.md's): every increment observed over its own t_L/m.
    if which.contains("own") {
        let t_l = test_row("b").t_l;
        for m in 2..=3 {
            // the m runs are identical: run one, with δx/m over t_L/m, and count it m times
            let t = test_row("b");
            let mut cfg = ShearConfig::sf420(&t, 1, n, ShearMethod::QuasiStatic);
            cfg.delta_x /= m as f64;
            cfg.schedule = ShearSchedule::ramp_hold_unload(t_l / m as f64, 0.0, None);
            let f = m as f64
                * run_shear(&cfg, &mut NoObserver)
                    .unwrap()
                    .1
                    .shear_force_end_of_ramp;
            println!("test b own-interval runs m={m}: F_end_of_ramp {f:.4} N");
            println!(
                "  -> vs reference {:.3} N: {:+.2}%",
                REFERENCE_FORCE_N[m - 1],
                100.0 * (f / REFERENCE_FORCE_N[m - 1] - 1.0)
            );
        }
    }
    // One run with m = 1, 2 increments (the default separate superposition) against the sum of
    // separate one-increment runs, with δx scaled by SF420_SCALE (0.1: the linear range).
    if which.contains("probe") {
        let scale: f64 = std::env::var("SF420_SCALE")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(1.0);
        let t = test_row("b");
        for m in 1..=2 {
            let mut cfg = ShearConfig::sf420(&t, m, n, ShearMethod::QuasiStatic);
            cfg.delta_x *= scale;
            cfg.schedule = ShearSchedule::ramp_hold_unload(t.t_l, 0.0, None);
            let (_, r) = run_shear(&cfg, &mut NoObserver).unwrap();
            println!(
                "probe hybrid m={m} scale {scale}: {:.6} N",
                r.shear_force_end_of_ramp
            );
            let fs: Vec<f64> = (1..=m)
                .map(|i| {
                    let mut c = ShearConfig::sf420(&t, 1, n, ShearMethod::QuasiStatic);
                    c.delta_x *= scale / m as f64;
                    c.schedule = ShearSchedule::ramp_hold_unload(
                        t.t_l - (i - 1) as f64 * t.t_l / m as f64,
                        0.0,
                        None,
                    );
                    run_shear(&c, &mut NoObserver)
                        .unwrap()
                        .1
                        .shear_force_end_of_ramp
                })
                .collect();
            println!(
                "probe runs   m={m} scale {scale}: {:.6} N = {fs:?}",
                fs.iter().sum::<f64>()
            );
        }
    }
    if which.contains("angles") {
        println!("reference mean wrinkle angles: M {REFERENCE_ANGLE_M}°, T {REFERENCE_ANGLE_T}°");
        for letter in ["c", "d"] {
            ramp(letter, 2, n, Superposition::Separate);
        }
    }
}
