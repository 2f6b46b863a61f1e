//! The two definitions of the SF420 pseudoelastic superposition (PHYSICS.md §4.5) against an
//! independent scalar calculation of a uniform tension field along 45° — the film of the SF420
//! shear test b (294.65 K, ramp t_L = 10.775 s, tension strain ≈ γ/2 with γ = 3.36/128).
//!
//! The strain is the natural strain of a uniaxial stress along 45° (plus extra contraction across
//! it), so Kang–Im puts the wrinkle exactly at 45° and the law's stress is `σ·(½, ½, ½)`. The
//! test computes `σ` from the formulas of PHYSICS.md alone (its own Prony sum read from
//! `data/sf420_prony.csv`, its own shift factors, bisection for the fixed points):
//! - one increment: `σ·c45·D11(t_L, x) = εx`, `x = max(0, σ_eff(σ) − σ0)`;
//! - coupled, `m` equal increments applied at `t_{i−1} = (i−1)t_L/m`:
//!   `σ = Σ_i (εx/m)/(c45·D11(t_L − t_{i−1}, x))` with one `x` from `σ`;
//! - separate: the same sum with `x_i` from each term's own stress.
//!
//! `c45 = ¼(S11 + S22 + 2S12 + S66)` is the uniaxial compliance shape along 45°, and along 45°
//! `σ_eff = σ·½·√(1 + 2A12 + A22 + A66)`.

use cleft_materials::sf420::Superposition;
use cleft_materials::{FilmState, LawInput, MembraneLaw, Sf420Film, StrainHistory};

const T: f64 = 294.65;
const T_L: f64 = 10.775;

struct Scalar {
    d: Vec<f64>,
    tau: Vec<f64>,
    a_t: f64,
    sigma0: f64,
    s22: f64,
}

impl Scalar {
    fn new() -> Self {
        let text = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/sf420_prony.csv"
        ))
        .unwrap();
        let (mut d, mut tau) = (Vec::new(), Vec::new());
        for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
            let c: Vec<f64> = line.split(',').map(|v| v.trim().parse().unwrap()).collect();
            d.push(c[1]);
            tau.push(c[2]);
        }
        let log_at = (T - 293.16) * (7.33e-4 * (T - 273.16) - 0.179133);
        Scalar {
            d,
            tau,
            a_t: 10f64.powf(log_at),
            sigma0: 69.527 - 0.430944 * T + 6.7962e-4 * T * T,
            s22: 1.122 + 6.5895e-4 * T - 6.609e-6 * T * T,
        }
    }
    fn c45(&self) -> f64 {
        0.25 * (1.0 + self.s22 + 2.0 * -0.58 + 4.45)
    }
    /// `D11` of an interval `elapsed` at excess stress `x`, MPa⁻¹.
    fn d11(&self, elapsed: f64, x: f64) -> f64 {
        let psi = elapsed / (self.a_t * 10f64.powf(-0.126 * x));
        let dd: f64 = self
            .d
            .iter()
            .zip(&self.tau)
            .map(|(d, t)| d * (1.0 - (-psi / t).exp()))
            .sum();
        3.0e-4 + (1.0 + 0.1875 * x) * dd
    }
    fn excess(&self, sigma: f64) -> f64 {
        (sigma * 0.5 * (1.0f64 - 0.8 + 1.44 + 0.8).sqrt() - self.sigma0).max(0.0)
    }
    /// Solve `x = excess(σ(x))` by bisection (σ(x) falls with x).
    fn fixed_point(&self, sigma_of_x: impl Fn(f64) -> f64) -> f64 {
        let (mut lo, mut hi) = (0.0, 50.0);
        if self.excess(sigma_of_x(0.0)) <= 0.0 {
            return sigma_of_x(0.0);
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.excess(sigma_of_x(mid)) > mid {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        sigma_of_x(0.5 * (lo + hi))
    }
    fn coupled(&self, eps_x: f64, m: usize) -> f64 {
        self.fixed_point(|x| {
            (0..m)
                .map(|i| {
                    eps_x / m as f64 / (self.c45() * self.d11(T_L * (1.0 - i as f64 / m as f64), x))
                })
                .sum()
        })
    }
    fn separate(&self, eps_x: f64, m: usize) -> f64 {
        (0..m)
            .map(|i| {
                let el = T_L * (1.0 - i as f64 / m as f64);
                self.fixed_point(|x| eps_x / m as f64 / (self.c45() * self.d11(el, x)))
            })
            .sum()
    }
}

/// Material-axis strain: natural uniaxial strain along 45° with tension strain `eps_x`, plus
/// `extra` contraction across (along 135°).
fn strain_45(s: &Scalar, eps_x: f64, extra: f64) -> [f64; 3] {
    // Uniaxial unit stress along 45°: σ = (½, ½, ½) → ε = Ŝ·σ (shape, D11 = 1), εx = c45.
    let e = [0.5 * (1.0 - 0.58), 0.5 * (-0.58 + s.s22), 0.5 * 4.45];
    let k = eps_x / s.c45();
    // Extra strain ε_y' = extra along 135°: (½, ½, −1)·extra in (E11, E22, γ12).
    [
        k * e[0] + 0.5 * extra,
        k * e[1] + 0.5 * extra,
        k * e[2] - extra,
    ]
}

/// The law's tension along 45° at `t_L` with the ramp split into `m` equal increments.
fn law_tension(law: &Sf420Film, s: &Scalar, eps_x: f64, m: usize) -> f64 {
    let mut h = StrainHistory::default();
    if m > 1 {
        h.count = m as u8;
        for i in 0..m {
            h.start_time[i] = T_L * i as f64 / m as f64;
            h.start_strain[i] = strain_45(
                s,
                eps_x * i as f64 / m as f64,
                -0.2 * eps_x * i as f64 / m as f64,
            );
        }
    }
    let r = law.respond(&LawInput {
        strain: strain_45(s, eps_x, -0.2 * eps_x),
        time: T_L,
        history: &h,
    });
    assert_eq!(r.state, FilmState::Wrinkled);
    let deg = r.wrinkle_angle.to_degrees();
    assert!((deg - 45.0).abs() < 1e-6, "angle {deg}");
    let t = 2.0 * r.stress[2] * 1e-6; // σ·½ = S12
    for v in r.stress {
        assert!((v * 1e-6 - 0.5 * t).abs() < 1e-9 * t, "{:?}", r.stress);
    }
    t
}

/// Both definitions reproduce the scalar tension field to 1e-8 for 1, 2, 3 increments, and the
/// ratios show the finding of docs/VALIDATION.md: splitting the test-b ramp raises the coupled
/// stress by only ~1.7% / 2.5% (the shorter intervals) but the separate stress by ~13% / 14%
/// (each increment's own stress falls below σ0, so its g2/a_σ shift vanishes); REFERENCE.md's
/// FE rises by 15.4% / 22.3%.
#[test]
fn superpositions_match_the_scalar_tension_field_of_test_b() {
    let s = Scalar::new();
    let gamma: f64 = 3.36 / 128.0;
    let eps_x = gamma * gamma / 4.0 + (gamma.powi(4) / 16.0 + gamma * gamma / 4.0).sqrt();
    let coupled = Sf420Film::new(T);
    let separate = Sf420Film::new(T).with_superposition(Superposition::Separate);
    let mut c = [0.0; 3];
    let mut p = [0.0; 3];
    for m in 1..=3 {
        c[m - 1] = law_tension(&coupled, &s, eps_x, m);
        p[m - 1] = law_tension(&separate, &s, eps_x, m);
        let (wc, wp) = (s.coupled(eps_x, m), s.separate(eps_x, m));
        assert!(
            (c[m - 1] / wc - 1.0).abs() < 1e-8,
            "coupled m={m}: {} vs {wc}",
            c[m - 1]
        );
        assert!(
            (p[m - 1] / wp - 1.0).abs() < 1e-8,
            "separate m={m}: {} vs {wp}",
            p[m - 1]
        );
    }
    println!("coupled {c:?} ratios {} {}", c[1] / c[0], c[2] / c[0]);
    println!("separate {p:?} ratios {} {}", p[1] / p[0], p[2] / p[0]);
    // The one-increment tension field is nonlinear (else the test would not separate them).
    assert!(s.excess(c[0]) > 0.3);
    assert_eq!(c[0], p[0]);
    assert!(c[1] / c[0] > 1.01 && c[1] / c[0] < 1.03);
    assert!(p[1] / p[0] > 1.10 && p[1] / p[0] < 1.15);
}

/// `Separate` is literally the sum of separate one-increment analyses: increment `k` (strain
/// `Δε_k`, applied at `t_k`) seen at `t` is the one-increment law (empty history, i.e. applied at
/// 0) at time `t − t_k`. Checked for a non-proportional, nonlinear history with one wrinkled and
/// one taut increment and one slack (compressive) increment.
#[test]
fn separate_is_the_sum_of_one_increment_analyses() {
    let law = Sf420Film::new(293.0).with_superposition(Superposition::Separate);
    let inc = [
        [0.02, -0.03, 0.01],
        [0.01, 0.008, 0.0],
        [-0.004, -0.004, 0.0],
    ];
    let starts = [0.0, 300.0, 700.0];
    let mut h = StrainHistory {
        count: 3,
        ..Default::default()
    };
    let mut total = [0.0; 3];
    for k in 0..3 {
        h.start_time[k] = starts[k];
        h.start_strain[k] = total;
        for j in 0..3 {
            total[j] += inc[k][j];
        }
    }
    let t = 1000.0;
    let r = law.respond(&LawInput {
        strain: total,
        time: t,
        history: &h,
    });
    let mut want = [0.0; 3];
    let mut states = Vec::new();
    for k in 0..3 {
        let one = law.respond(&LawInput {
            strain: inc[k],
            time: t - starts[k],
            history: &StrainHistory::default(),
        });
        states.push(one.state);
        for j in 0..3 {
            want[j] += one.stress[j];
        }
    }
    assert_eq!(
        states,
        [FilmState::Wrinkled, FilmState::Taut, FilmState::Slack]
    );
    assert_eq!(
        r.state,
        FilmState::Taut,
        "a taut increment makes the sum taut"
    );
    for j in 0..3 {
        assert!(
            (r.stress[j] - want[j]).abs() < 1e-12 * want[0].abs(),
            "{:?} {want:?}",
            r.stress
        );
    }
    // The first increment alone is well past σ0: the case exercises the fixed points.
    let s = want.map(|v| v * 1e-6);
    let rep = cleft_materials::sf420_pseudoelastic(293.0, s, t);
    assert!(rep.sigma_eff > rep.sigma0 + 1.0, "{rep:?}");
}
