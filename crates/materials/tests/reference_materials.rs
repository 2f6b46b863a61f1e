//! REFERENCE.md, section "Materials (analytic)": every value, in one named test.

use cleft_materials::sf420::compliance::poisson_12;
use cleft_materials::{
    FilmLaw, FilmState, IsotropicElastic, LawInput, MembraneLaw, Orthotropic, StrainHistory,
    WrinklingCriterion, isotropic_response, orthotropic_response, sf420_pseudoelastic,
};
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn check(name: &str, got: f64, want: f64, tol: f64) {
    assert!(
        rel(got, want) <= tol,
        "{name}: got {got}, REFERENCE.md {want} (rel {:.2e} > {tol:.0e})",
        rel(got, want)
    );
}

/// Strain with principal values `e1 ≥ e2` and major direction `phi`.
fn strain(e1: f64, e2: f64, phi: f64) -> [f64; 3] {
    let (s, c) = phi.sin_cos();
    [
        e1 * c * c + e2 * s * s,
        e1 * s * s + e2 * c * c,
        2.0 * (e1 - e2) * s * c,
    ]
}

fn minor_principal(s: &[f64; 3]) -> (f64, f64) {
    let m = 0.5 * (s[0] + s[1]);
    let r = (0.5 * (s[0] - s[1])).hypot(s[2]);
    (m + r, m - r)
}

/// REFERENCE.md "Materials (analytic)": Miller–Hedgepeth uniaxial `E·ε1` (rel 1e-12); Kang–Im with
/// isotropic Ĉ = Miller–Hedgepeth stress and principal strain angle; no minor principal stress
/// below −1e-9·|σ1|; SF420 at 293 K, (4.5, 5.0, 0) MPa, 1000 s (rel 1e-4); ν12(283 K) = 0.7444.
#[test]
fn reference_md_materials_analytic_values() {
    let (e, nu) = (250e6, 0.678);
    let iso = IsotropicElastic {
        young: e,
        poisson: nu,
    };
    let c_iso = Orthotropic::isotropic(e, nu);
    let h = StrainHistory::default();
    // Miller–Hedgepeth and Kang–Im(isotropic) on a grid of angles and strains with ε1 > 0 ≥ ε2 + ν·ε1.
    for k in 0..36 {
        let phi = k as f64 * PI / 36.0 + 0.013;
        for (e1, e2) in [
            (1e-3, -nu * 1e-3),
            (1e-3, -1e-3),
            (2e-2, -5e-2),
            (1e-4, -0.9e-4),
        ] {
            let eps = strain(e1, e2, phi);
            let want = [
                e * e1 * phi.cos().powi(2),
                e * e1 * phi.sin().powi(2),
                e * e1 * phi.sin() * phi.cos(),
            ];
            let mh = isotropic_response(&iso, WrinklingCriterion::Mixed, &eps);
            // On the boundary ε2 = −ν·ε1 the trial σ2 is 0 up to round-off: taut and wrinkled
            // give the same stress there (the laws are continuous), so only the stress is checked.
            if e2 + nu * e1 < -1e-12 {
                assert_eq!(
                    mh.state,
                    FilmState::Wrinkled,
                    "MH state at φ={phi}, ε=({e1},{e2})"
                );
            }
            for j in 0..3 {
                assert!(
                    (mh.stress[j] - want[j]).abs() <= 1e-12 * e * e1,
                    "MH S{j} at φ={phi}: {:?} vs {want:?}",
                    mh.stress
                );
            }
            let ki = orthotropic_response(&c_iso, WrinklingCriterion::Mixed, &eps);
            if e2 + nu * e1 < -1e-12 {
                assert_eq!(ki.state, FilmState::Wrinkled);
            }
            for j in 0..3 {
                assert!(
                    (ki.stress[j] - want[j]).abs() <= 1e-10 * e * e1,
                    "KI S{j} at φ={phi}: {:?} vs {want:?}",
                    ki.stress
                );
            }
            let dphi = (ki.wrinkle_angle - phi.rem_euclid(PI)).abs();
            assert!(
                dphi.min(PI - dphi) < 1e-9,
                "KI angle {} vs principal strain angle {phi}",
                ki.wrinkle_angle
            );
        }
    }
    // No law returns a minor principal stress below −1e-9·|σ1| (a deterministic sweep; the
    // random one is in tests/properties.rs).
    let laws = [
        FilmLaw::isotropic(e, nu),
        FilmLaw::isotropic_with(e, nu, WrinklingCriterion::Stress),
        FilmLaw::isotropic_with(e, nu, WrinklingCriterion::Strain),
        FilmLaw::kang_im(
            Orthotropic::from_engineering(300e6, 120e6, 0.5, 40e6).unwrap(),
            WrinklingCriterion::Mixed,
        ),
        FilmLaw::sf420(293.0),
    ];
    for law in &laws {
        for k in 0..24 {
            let phi = k as f64 * PI / 24.0;
            for (e1, e2) in [(1e-3, 5e-4), (1e-3, -2e-3), (-1e-3, -2e-3), (3e-2, -1e-2)] {
                let r = law.respond(&LawInput {
                    strain: strain(e1, e2, phi),
                    time: 100.0,
                    history: &h,
                });
                let (s1, s2) = minor_principal(&r.stress);
                assert!(s2 >= -1e-9 * s1.abs(), "{law:?}: minor {s2} major {s1}");
            }
        }
    }
    // SF420 pseudoelastic at 293 K, σ = (4.5, 5.0, 0) MPa, t = 1000 s.
    let r = sf420_pseudoelastic(293.0, [4.5, 5.0, 0.0], 1000.0);
    check("sigma_eff", r.sigma_eff, 6.18466, 1e-4);
    check("sigma0", r.sigma0, 1.60511, 1e-4);
    check("a_T", r.a_t, 1.06251, 1e-4);
    check("a_sigma", r.a_sigma, 0.264836, 1e-4);
    check("g2", r.g2, 1.85867, 1e-4);
    check("psi", r.psi, 3553.77, 1e-4);
    check("delta_D", r.delta_d, 5.75229e-3, 1e-4);
    check("D11", r.d11, 0.0109916, 1e-4);
    check("E11p", r.e11p_mpa, 90.979, 1e-4);
    check("E22p", r.e22p_mpa, 121.679, 1e-4);
    check("S22", r.s22, 0.747696, 1e-4);
    check("E11", r.stiffness_mpa[0][0], 165.39, 1e-4);
    check("E12", r.stiffness_mpa[0][1], 128.30, 1e-4);
    check("E21", r.stiffness_mpa[1][0], 128.30, 1e-4);
    check("E22", r.stiffness_mpa[1][1], 221.20, 1e-4);
    check("E66", r.stiffness_mpa[2][2], 20.445, 1e-4);
    assert!(r.stiffness_mpa[0][2].abs() < 1e-12 && r.stiffness_mpa[2][1].abs() < 1e-12);
    // SF420 Poisson ratio ν12 = −S12/S22 at 283 K.
    check("nu12(283 K)", poisson_12(283.0), 0.7444, 1e-3);
}
