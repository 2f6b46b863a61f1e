//! The Wong–Pellegrino shear benchmark on a coarse mesh (PROCEDURES.md §1, REFERENCE.md
//! "Membrane in shear"), both methods.

use cleft_core::NoObserver;
use cleft_core::procedure::shear::{
    ShearConfig, ShearMethod, ShearResult, run_shear, wong_pellegrino,
};

const COARSE: usize = 600;

fn check(r: &ShearResult, label: &str) {
    let exact = wong_pellegrino::sigma1_exact_pk2();
    assert!((exact / 1e6 - 41.855).abs() < 0.001, "exact value {exact}");
    let rel = r.sigma1_mid / exact - 1.0;
    println!(
        "{label}: sigma1 {} angle {} U {} corners {:?} iters {:?}",
        r.sigma1_mid, r.wrinkle_angle_mid_deg, r.strain_energy, r.corners, r.iterations
    );
    assert!(
        rel.abs() < 5e-3,
        "{label}: sigma1_mid {} MPa vs {} MPa ({rel:e})",
        r.sigma1_mid / 1e6,
        exact / 1e6
    );
    assert!(
        (r.wrinkle_angle_mid_deg - 45.0).abs() < 1.0,
        "{label}: angle {}",
        r.wrinkle_angle_mid_deg
    );
    assert!(
        r.sigma2_min >= -1e-3 * exact,
        "{label}: minor stress {}",
        r.sigma2_min
    );
    let u_mj = r.strain_energy * 1e3;
    assert!(
        (195.5..=294.7).contains(&u_mj),
        "{label}: strain energy {u_mj} mJ"
    );
    let u_ramp = r.segment_strain_energy["ramp"];
    let u_hold = r.segment_strain_energy["hold"];
    assert!(
        (u_hold / u_ramp - 1.0).abs() < 5e-3,
        "{label}: energy ramp {u_ramp} hold {u_hold}"
    );
    // two opposite slack corners (top-left, bottom-right), two concentrated corners
    let c = &r.corners;
    assert!(
        c[1].n_slack >= 1 && c[3].n_slack >= 1,
        "{label}: corners {c:?}"
    );
    assert!(
        c[0].n_slack == 0 && c[2].n_slack == 0,
        "{label}: corners {c:?}"
    );
    assert!(
        c[0].max_sigma1 > 1.2 * r.sigma1_mid && c[2].max_sigma1 > 1.2 * r.sigma1_mid,
        "{label}: corners {c:?}"
    );
}

#[test]
fn shear_isotropic_quasi_static() {
    let cfg = ShearConfig::isotropic(COARSE, ShearMethod::QuasiStatic);
    let (_sim, r) = run_shear(&cfg, &mut NoObserver).unwrap();
    check(&r, "quasi-static");
}

#[test]
fn shear_isotropic_explicit() {
    let cfg = ShearConfig::isotropic(COARSE, ShearMethod::Explicit);
    let (_sim, r) = run_shear(&cfg, &mut NoObserver).unwrap();
    check(&r, "explicit");
    assert!(
        r.energy_balance_error < 1e-2,
        "energy balance {}",
        r.energy_balance_error
    );
}

/// The same benchmark relaxed by L-BFGS (`--relaxation lbfgs`): the same exact tension field,
/// found by another algorithm. At the default tolerance (1e-6) L-BFGS stops with both
/// triangles of the top-left corner still taut at σ1 ≈ 0.1 MPa (0.24% of the field, forces
/// inside the tolerance), so the slack-corner check fails; at 1e-7 the corner has gone slack
/// as it does with kinetic damping at 1e-6 (docs/VALIDATION.md, "L-BFGS").
#[test]
fn shear_isotropic_quasi_static_lbfgs() {
    let mut cfg = ShearConfig::isotropic(COARSE, ShearMethod::QuasiStatic);
    cfg.relax.algorithm = cleft_core::Relaxation::Lbfgs;
    cfg.relax.tolerance = 1e-7;
    let (_sim, r) = run_shear(&cfg, &mut NoObserver).unwrap();
    check(&r, "quasi-static, L-BFGS");
}
