//! The SF420 pseudoelastic film law (superposition, wrinkling, nonlinearity fixed point) against
//! the REFERENCE.md pseudoelastic state and the closed-form report.

use cleft_materials::sf420::compliance::{S12, S66};
use cleft_materials::{
    FilmState, LawInput, MembraneLaw, Sf420Film, StrainHistory, sf420_pseudoelastic,
};

const T: f64 = 293.0;

fn respond(
    law: &Sf420Film,
    strain: [f64; 3],
    time: f64,
    h: &StrainHistory,
) -> cleft_materials::MembraneResponse {
    law.respond(&LawInput {
        strain,
        time,
        history: h,
    })
}

/// REFERENCE.md: SF420 at 293 K held at (4.5, 5.0, 0) MPa for 1000 s has D11 = 0.0109916 MPa⁻¹,
/// S22 = 0.747696. The strain of that state, fed to the law (no history: one increment from 0),
/// must give the stress back: this checks the g2/a_σ fixed point against the reference figures.
#[test]
fn law_returns_reference_stress_for_reference_pseudoelastic_strain() {
    let (d11, s22) = (0.0109916, 0.747696);
    let (s11, s2) = (4.5, 5.0);
    let eps = [d11 * (s11 + S12 * s2), d11 * (S12 * s11 + s22 * s2), 0.0];
    let r = respond(&Sf420Film::new(T), eps, 1000.0, &StrainHistory::default());
    assert_eq!(r.state, FilmState::Taut);
    assert!((r.stress[0] / 4.5e6 - 1.0).abs() < 1e-4, "{:?}", r.stress);
    assert!((r.stress[1] / 5.0e6 - 1.0).abs() < 1e-4, "{:?}", r.stress);
    assert!(r.stress[2].abs() < 1e-6);
    let _ = S66;
}

/// A wrinkled uniaxial MD state: over-contracted strain along axis 1. The returned stress must be
/// uniaxial and satisfy σ11 = E11p(σ11)·ε11 with E11p from the closed-form report at that stress.
#[test]
fn wrinkled_uniaxial_stress_is_self_consistent_with_report() {
    let law = Sf420Film::new(T);
    let eps = [0.05, -0.06, 0.0];
    let r = respond(&law, eps, 600.0, &StrainHistory::default());
    assert_eq!(r.state, FilmState::Wrinkled);
    let s11 = r.stress[0] * 1e-6;
    assert!(
        r.stress[1].abs() < 1e-9 * r.stress[0] && r.stress[2].abs() < 1e-9 * r.stress[0],
        "{:?}",
        r.stress
    );
    let rep = sf420_pseudoelastic(T, [s11, 0.0, 0.0], 600.0);
    assert!(
        rep.sigma_eff > rep.sigma0,
        "the case must be nonlinear to test the fixed point"
    );
    assert!(
        (rep.e11p_mpa * eps[0] / s11 - 1.0).abs() < 1e-9,
        "σ11 {s11} vs E11p·ε {}",
        rep.e11p_mpa * eps[0]
    );
}

/// Superposition of two increments below σ0 (g2 = a_σ = 1): σ(t) = Ê(t−t0)·Δε0 + Ê(t−t1)·Δε1 with
/// Ê from the closed-form report at zero stress. And an empty history equals one explicit
/// increment at t = 0.
#[test]
fn two_increments_superpose_with_their_own_interval_stiffness() {
    let law = Sf420Film::new(T);
    let (d0, d1) = ([2e-4, 1.5e-4, 0.0], [1e-4, 1.2e-4, 4e-5]);
    let total = [d0[0] + d1[0], d0[1] + d1[1], d0[2] + d1[2]];
    let mut h = StrainHistory {
        count: 2,
        ..Default::default()
    };
    h.start_time[1] = 400.0;
    h.start_strain[1] = d0;
    let t = 1000.0;
    let r = respond(&law, total, t, &h);
    assert_eq!(r.state, FilmState::Taut);
    let (e0, e1) = (
        sf420_pseudoelastic(T, [0.0; 3], t).stiffness_mpa,
        sf420_pseudoelastic(T, [0.0; 3], t - 400.0).stiffness_mpa,
    );
    for i in 0..3 {
        let want: f64 = (0..3)
            .map(|j| e0[i][j] * d0[j] + e1[i][j] * d1[j])
            .sum::<f64>()
            * 1e6;
        assert!(
            (r.stress[i] - want).abs() < 1e-10 * want.abs().max(1e3),
            "S{i}: {} vs {want}",
            r.stress[i]
        );
    }
    // Below σ0 in this case (else the check above would not be linear).
    let se = sf420_pseudoelastic(T, r.stress.map(|v| v * 1e-6), t);
    assert!(se.sigma_eff < se.sigma0);
    // Empty history ≡ one increment from zero at t = 0.
    let one = StrainHistory {
        count: 1,
        ..Default::default()
    };
    assert_eq!(
        respond(&law, total, t, &one),
        respond(&law, total, t, &StrainHistory::default())
    );
}

/// Increments applied later are less relaxed: splitting a ramp into two steps gives more stress
/// than one step from t = 0 (the reference work: one step −18 %, two steps −6 % vs the truth).
#[test]
fn later_increments_are_stiffer() {
    let law = Sf420Film::new(T);
    let eps = [0.02, 0.015, 0.0];
    let one = respond(&law, eps, 1000.0, &StrainHistory::default());
    let mut h = StrainHistory {
        count: 2,
        ..Default::default()
    };
    h.start_time[1] = 500.0;
    h.start_strain[1] = [0.01, 0.0075, 0.0];
    let two = respond(&law, eps, 1000.0, &h);
    assert!(
        two.stress[0] > one.stress[0] && two.stress[1] > one.stress[1],
        "{:?} {:?}",
        one.stress,
        two.stress
    );
}
