//! Property tests over random strains and angles (issue 2, "Done when"):
//! - no law returns a minor principal stress below −1e-9·|σ1|;
//! - Miller–Hedgepeth is the uniaxial stress E·ε1 along the major principal strain (rel 1e-12);
//! - Kang–Im with isotropic Ĉ equals Miller–Hedgepeth (stress and angle);
//! - the stress is the derivative of the strain energy (taut W = ½E:C:E, wrinkled W = ½Eε1²;
//!   and, for orthotropic Kang–Im, W = ½σx·εx) to 1e-6 relative by central differences.

use cleft_materials::kang_im::kang_im_stress;
use cleft_materials::miller_hedgepeth::miller_hedgepeth_energy;
use cleft_materials::{
    FilmLaw, FilmState, IsotropicElastic, LawInput, MembraneLaw, Orthotropic, StrainHistory, Voigt,
    WrinklingCriterion, isotropic_response, orthotropic_response,
};
use proptest::prelude::*;
use std::f64::consts::PI;

const CRITERIA: [WrinklingCriterion; 3] = [
    WrinklingCriterion::Stress,
    WrinklingCriterion::Strain,
    WrinklingCriterion::Mixed,
];

fn strain(e1: f64, e2: f64, phi: f64) -> Voigt {
    let (s, c) = phi.sin_cos();
    [
        e1 * c * c + e2 * s * s,
        e1 * s * s + e2 * c * c,
        2.0 * (e1 - e2) * s * c,
    ]
}

fn principal(s: &Voigt) -> (f64, f64) {
    let m = 0.5 * (s[0] + s[1]);
    let r = (0.5 * (s[0] - s[1])).hypot(s[2]);
    (m + r, m - r)
}

fn norm(v: &Voigt) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// An orthotropic film from engineering constants (positive definite: ν12² < E1/E2).
fn ortho() -> impl Strategy<Value = Orthotropic> {
    (50e6..400e6f64, 50e6..400e6f64, 0.0..0.95f64, 5e6..150e6f64).prop_map(|(e1, e2, f, g)| {
        let nu12 = f * (e1 / e2).sqrt();
        Orthotropic::from_engineering(e1, e2, nu12, g).unwrap()
    })
}

/// Central-difference gradient of `w` at `e` with step `h`.
fn fd_gradient(w: impl Fn(&Voigt) -> f64, e: &Voigt, h: f64) -> Voigt {
    let mut g = [0.0; 3];
    for j in 0..3 {
        let (mut p, mut m) = (*e, *e);
        p[j] += h;
        m[j] -= h;
        g[j] = (w(&p) - w(&m)) / (2.0 * h);
    }
    g
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn no_law_returns_compression(
        e11 in -0.05..0.05f64, e22 in -0.05..0.05f64, g12 in -0.1..0.1f64,
        young in 1e6..1e10f64, nu in 0.0..0.7f64, c in ortho(),
        temperature in 190.0..330.0f64, time in 0.0..1e5f64, split in 0.0..1.0f64,
    ) {
        let e = [e11, e22, g12];
        let mut laws = Vec::new();
        for cr in CRITERIA {
            laws.push(FilmLaw::isotropic_with(young, nu, cr));
            laws.push(FilmLaw::kang_im(c, cr));
            laws.push(FilmLaw::sf420_with(temperature, cr));
        }
        laws.push(FilmLaw::isotropic(young, nu));
        // SF420 with and without a two-increment history (non-proportional second increment).
        let mut two = StrainHistory { count: 2, ..Default::default() };
        two.start_time[1] = split * time;
        two.start_strain[1] = [0.5 * e22, -0.3 * e11, 0.2 * g12];
        for h in [StrainHistory::default(), two] {
            for law in &laws {
                let r = law.respond(&LawInput { strain: e, time, history: &h });
                let (s1, s2) = principal(&r.stress);
                prop_assert!(s2 >= -1e-9 * s1.abs(), "{law:?} ε={e:?}: σ1={s1} σ2={s2} ({:?})", r.state);
                prop_assert!(r.stress.iter().all(|v| v.is_finite()));
                prop_assert!((0.0..PI).contains(&r.wrinkle_angle));
                if r.state == FilmState::Slack {
                    prop_assert_eq!(r.stress, [0.0; 3]);
                }
            }
        }
    }

    #[test]
    fn miller_hedgepeth_is_uniaxial_along_major_principal_strain(
        e1 in 1e-6..0.1f64, over in 0.0..3.0f64, phi in 0.0..PI, young in 1e6..1e10f64, nu in 0.0..0.7f64,
    ) {
        // ε1 > 0 ≥ ε2 + ν·ε1.
        let e2 = -nu * e1 - over * e1;
        let eps = strain(e1, e2, phi);
        let law = IsotropicElastic { young, poisson: nu };
        for cr in CRITERIA {
            let r = isotropic_response(&law, cr, &eps);
            // The stress criterion calls σ1 ≤ 0 < ε1 slack (PHYSICS.md §4.2); the other two wrinkle.
            if cr == WrinklingCriterion::Stress && r.state == FilmState::Slack {
                prop_assert!(e1 + nu * e2 <= 1e-12 * e1, "slack only when the trial σ1 ≤ 0");
                continue;
            }
            let (s, c) = phi.sin_cos();
            let t = young * e1;
            for (j, want) in [t * c * c, t * s * s, t * s * c].into_iter().enumerate() {
                prop_assert!((r.stress[j] - want).abs() <= 1e-12 * t, "{cr:?} S{j}: {:?} vs {want}", r.stress);
            }
        }
    }

    #[test]
    fn kang_im_with_isotropic_stiffness_is_miller_hedgepeth(
        e11 in -0.05..0.05f64, e22 in -0.05..0.05f64, g12 in -0.1..0.1f64,
        young in 1e6..1e10f64, nu in 0.0..0.7f64,
    ) {
        let e = [e11, e22, g12];
        let (iso, c) = (IsotropicElastic { young, poisson: nu }, Orthotropic::isotropic(young, nu));
        for cr in CRITERIA {
            let mh = isotropic_response(&iso, cr, &e);
            let ki = orthotropic_response(&c, cr, &e);
            let scale = young * norm(&e);
            for j in 0..3 {
                prop_assert!((mh.stress[j] - ki.stress[j]).abs() <= 1e-9 * scale, "{cr:?}: MH {:?} KI {:?}", mh.stress, ki.stress);
            }
            if mh.state == FilmState::Wrinkled && ki.state == FilmState::Wrinkled {
                let d = (mh.wrinkle_angle - ki.wrinkle_angle).abs();
                prop_assert!(d.min(PI - d) < 1e-8, "angles MH {} KI {}", mh.wrinkle_angle, ki.wrinkle_angle);
            }
        }
    }

    #[test]
    fn stress_is_the_gradient_of_the_strain_energy(
        e1 in 1e-4..0.05f64, ratio in -3.0..1.0f64, phi in 0.0..PI, young in 1e6..1e10f64, nu in 0.05..0.7f64,
    ) {
        let e2 = ratio * e1;
        // Keep clear of the taut/wrinkled boundary ε2 = −ν·ε1 so the stencil stays in one state.
        prop_assume!((e2 + nu * e1).abs() > 0.02 * e1);
        let eps = strain(e1, e2, phi);
        let iso = IsotropicElastic { young, poisson: nu };
        let r = isotropic_response(&iso, WrinklingCriterion::Mixed, &eps);
        let h = 1e-4 * e1;
        let g = match r.state {
            FilmState::Taut => fd_gradient(|e| iso.energy(e), &eps, h),
            FilmState::Wrinkled => fd_gradient(|e| miller_hedgepeth_energy(young, e), &eps, h),
            FilmState::Slack => unreachable!("ε1 > 0 is never slack under the mixed criterion"),
        };
        let scale = norm(&r.stress);
        for j in 0..3 {
            prop_assert!((g[j] - r.stress[j]).abs() <= 1e-6 * scale, "{:?} S{j}: FD {g:?} vs {:?}", r.state, r.stress);
        }
    }

    #[test]
    fn orthotropic_stress_is_the_gradient_of_its_energy(
        e1 in 1e-4..0.05f64, ratio in -3.0..1.0f64, phi in 0.0..PI, c in ortho(),
    ) {
        let eps = strain(e1, ratio * e1, phi);
        let r = orthotropic_response(&c, WrinklingCriterion::Mixed, &eps);
        let h = 1e-5 * e1;
        // The energy of the state at the centre; skip stencils that straddle a state boundary.
        let state_of = |e: &Voigt| orthotropic_response(&c, WrinklingCriterion::Mixed, e).state;
        let energy = |e: &Voigt| match r.state {
            FilmState::Taut => c.energy(e),
            _ => kang_im_stress(&c, e).map_or(0.0, |w| w.energy()),
        };
        let same = (0..3).all(|j| {
            let (mut p, mut m) = (eps, eps);
            p[j] += 50.0 * h;
            m[j] -= 50.0 * h;
            state_of(&p) == r.state && state_of(&m) == r.state
        });
        prop_assume!(same && r.state != FilmState::Slack);
        let g = fd_gradient(energy, &eps, h);
        let scale = norm(&r.stress);
        for j in 0..3 {
            prop_assert!((g[j] - r.stress[j]).abs() <= 1e-6 * scale, "{:?} S{j}: FD {g:?} vs {:?}", r.state, r.stress);
        }
    }
}
