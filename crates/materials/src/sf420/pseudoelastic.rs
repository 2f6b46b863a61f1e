//! The SF420 pseudoelastic film law: superposition of strain increments, wrinkling correction,
//! and the stress nonlinearity solved per evaluation (PHYSICS.md §4.5).
//!
//! **Superposition.** Increment `i` (strain `Δε_i`, applied at `t_{i−1}`) seen at time `t` has the
//! compliance `D11_i = D0 + g2·ΔD((t − t_{i−1})/(a_T·a_σ))` and the stiffness
//! `Ê^{p,i} = [D11_i·Ŝ]⁻¹ = Ĉ1/D11_i`, where `Ŝ = [[1, S12, 0], [S12, S22, 0], [0, 0, S66]]` and
//! `Ĉ1 = Ŝ⁻¹` ([`unit_stiffness`]) are the same for every increment at one temperature. So
//!
//! `σ_trial(t) = Σ_i Ê^{p,i}·Δε_i = Ĉ1·ε̃`,  `ε̃ = Σ_i Δε_i/D11_i`  (MPa),
//!
//! i.e. the superposed stress is that of *one* linear orthotropic film `Ĉ1` acting on the
//! compliance-weighted strain `ε̃`.
//!
//! **Wrinkling correction on the superposed stress.** The criterion (§4.2) and Kang–Im (§4.4) are
//! applied to the pair `(Ĉ1, ε̃)`, i.e. to a film with the *effective secant stiffness* `Ĉ1`
//! whose trial stress is exactly the superposed `σ_trial`. Why this is the right pairing:
//! (a) the taut branch returns exactly `Σ Ê^{p,i}Δε_i`; (b) Kang–Im is positively homogeneous of
//! degree one in the strain for a fixed `Ĉ`, so for one increment (or any history whose
//! increments are proportional) it equals Kang–Im with `Ê^p` on the real strain — the elastic
//! pseudoelastic result of the reference work; (c) the result is uniaxial and non-negative, so
//! the no-compression rule holds. For non-proportional histories the wrinkle direction follows
//! `ε̃` (each increment weighted by its current stiffness), not the raw total strain: that is the
//! direction along which the superposed stress can be uniaxial, which is what the correction
//! needs. The strain tests of the criterion also read `ε̃` (same signs as ε for one increment).
//!
//! **Nonlinearity: a fixed point per evaluation.** `g2` and `a_σ` depend on the excess stress
//! `x = max(0, σ_eff(σ) − σ0)` of the *returned* (wrinkling-corrected) stress `σ`, which in turn
//! depends on `x`. We solve the scalar equation `h(x) = max(0, σ_eff(σ(x)) − σ0) − x = 0`
//! rather than iterating `x ← h(x) + x` (that plain iteration has slope ≈ −0.8 at the reference
//! state and diverges at higher stress). `σ(x)` falls as `x` grows (larger g2, smaller a_σ, so
//! larger D11 for every increment), so `h` is decreasing, `h(0) ≥ 0` and `h(h(0)) ≤ 0`: the root
//! is bracketed by `[0, h(0)]` and found by regula falsi (Illinois) to
//! `|Δx| ≤ X_TOLERANCE_MPA + X_TOLERANCE_REL·x` (then the stress is converged to ~1e-12
//! relative, since `dlnσ/dx ≈ 0.13 MPa⁻¹`); the test `fixed_point_converges_in_few_evaluations`
//! checks that it takes at most 20 evaluations of `h` over a range of stresses (≈10–12 seen). With at most one increment
//! `ε̃ = ε/D11` and the wrinkled response is computed once and scaled by `1/D11(x)` (exact, by
//! homogeneity), and the scalar equation is solved by safeguarded Newton with the exact slope
//! ([`Sf420Film::one_increment`], 3–5 evaluations); with more, each iteration redoes the
//! response of `ε̃(x)` (Kang–Im in every iteration: the cost of the coupled definition).
//! If `h(h(0)) > 0` (possible only for non-proportional histories where σ_eff is not monotone in
//! x), `x = h(0)` is used.
//!
//! **Two definitions of the superposition** ([`Superposition`]). The above is
//! [`Superposition::Coupled`] (PHYSICS.md §4.5 as written: one `g2`, `a_σ` per element from the
//! current total stress, wrinkling on the superposed stress). The reference work instead
//! "evaluated each increment in a separate analysis": increment `k` is a pseudoelastic film of
//! its own, loaded by `Δε_k` alone, wrinkled by Kang–Im on `Δε_k` alone and with `g2`, `a_σ`
//! from *its own* stress `σ_k = Ê^{p,k}(x_k)·Δε_k` (a scalar fixed point per increment); the
//! stresses are then summed, `σ(t) = Σ_k σ_k`. That is [`Superposition::Separate`]. The two agree
//! for one increment and below σ0; above σ0 they differ because `x` of the sum is not the sum of
//! the `x_k`: with `m` equal increments each `σ_k ≈ σ/m` falls below σ0, so the separate split
//! loses the stress nonlinearity and stiffens by far more than the shorter intervals alone would.
//! A sum of separately wrinkled (uniaxial, non-negative) stresses is positive semi-definite, so
//! the no-compression rule holds. Its state: slack if every increment is slack, taut if any is
//! taut, else wrinkled; its angle is the major principal direction of the sum (the common
//! tension direction when the increments are proportional).
//!
//! History convention ([`StrainHistory`]): increment `k` starts at `start_time[k]` with total
//! strain `start_strain[k]` and ends at `start_strain[k+1]` (the last one, still open, at the
//! current strain), so `Δε_k = end − start_strain[k]`; `count == 0` means one increment equal to
//! the whole strain applied at `t = 0`. Times after `t` are clamped to a zero interval.

use super::compliance::{D0_PER_MPA, pseudoelastic_compliance, unit_stiffness};
use super::prony::Prony;
use super::shift::{G2_SLOPE, LOG_A_SIGMA_SLOPE, Nonlinearity, a_t, sigma_eff, sigma0};
use crate::criterion::WrinklingCriterion;
use crate::law::{
    FilmState, LawInput, MAX_INCREMENTS, MembraneLaw, MembraneResponse, StrainHistory, Voigt,
};
use crate::orthotropic::Orthotropic;
use crate::principal::principal_stress;
use crate::response::orthotropic_response;

/// Absolute tolerance on the excess stress x of the fixed point, MPa.
pub const X_TOLERANCE_MPA: f64 = 1e-11;
/// Relative tolerance on x.
pub const X_TOLERANCE_REL: f64 = 1e-12;
/// Iteration cap of the fixed point (never reached in the tests: regula falsi needs ≤ ~15).
pub const MAX_FIXED_POINT_ITERATIONS: usize = 100;
/// Pa per MPa: the law takes strain and returns Pa; inside it works in MPa.
const PA_PER_MPA: f64 = 1e6;

/// How the increments of a history are combined (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Superposition {
    /// PHYSICS.md §4.5 as written: `σ = wrinkle(Σ_k Ê^{p,k}(x)·Δε_k)` with one `x` from the
    /// current total stress. Converges to the Schapery integral as the increments get finer.
    #[default]
    Coupled,
    /// The reference work's "each increment in a separate analysis": `σ = Σ_k wrinkle(Ê^{p,k}(x_k)·
    /// Δε_k)`, `x_k` from the increment's own stress.
    Separate,
}

/// StratoFilm 420 as a pseudoelastic, wrinkling film at a fixed temperature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sf420Film {
    /// Film temperature, K (constant over the analysis).
    pub temperature_k: f64,
    /// Wrinkling criterion (mixed by default).
    pub criterion: WrinklingCriterion,
    /// How increments combine ([`Superposition::Coupled`] by default).
    pub superposition: Superposition,
    a_t: f64,
    sigma0: f64,
    unit: Orthotropic,
    prony: Prony,
}

/// The increments of one evaluation, in fixed storage.
struct Increments {
    n: usize,
    start: [f64; MAX_INCREMENTS],
    strain: [Voigt; MAX_INCREMENTS],
}

impl Increments {
    fn from(strain: &Voigt, h: &StrainHistory) -> Self {
        let mut inc = Increments {
            n: 1,
            start: [0.0; MAX_INCREMENTS],
            strain: [[0.0; 3]; MAX_INCREMENTS],
        };
        if h.count == 0 {
            inc.strain[0] = *strain;
            return inc;
        }
        inc.n = (h.count as usize).min(MAX_INCREMENTS);
        for k in 0..inc.n {
            let end = if k + 1 < inc.n {
                h.start_strain[k + 1]
            } else {
                *strain
            };
            let s = h.start_strain[k];
            inc.start[k] = h.start_time[k];
            inc.strain[k] = [end[0] - s[0], end[1] - s[1], end[2] - s[2]];
        }
        inc
    }
}

/// One evaluation of `σ(x)`.
#[derive(Clone, Copy)]
struct Trial {
    x: f64,
    h: f64,
    response: MembraneResponse,
}

impl Sf420Film {
    /// SF420 at `temperature_k` with the mixed criterion.
    pub fn new(temperature_k: f64) -> Self {
        Self::with_criterion(temperature_k, WrinklingCriterion::Mixed)
    }

    /// SF420 at `temperature_k` with a chosen criterion.
    pub fn with_criterion(temperature_k: f64, criterion: WrinklingCriterion) -> Self {
        Self {
            temperature_k,
            criterion,
            superposition: Superposition::Coupled,
            a_t: a_t(temperature_k),
            sigma0: sigma0(temperature_k),
            unit: unit_stiffness(temperature_k),
            prony: Prony::sf420(),
        }
    }

    /// The same film with another [`Superposition`].
    pub fn with_superposition(mut self, superposition: Superposition) -> Self {
        self.superposition = superposition;
        self
    }

    /// The instantaneous (stiffest, `D11 = D0`) orthotropic stiffness, Pa: bounds the wave
    /// speed for an explicit time step.
    pub fn instantaneous_stiffness_pa(&self) -> Orthotropic {
        let f = PA_PER_MPA / D0_PER_MPA;
        Orthotropic::new(
            self.unit.c11 * f,
            self.unit.c12 * f,
            self.unit.c22 * f,
            self.unit.c66 * f,
        )
    }

    /// `D11` of an increment that started `elapsed` seconds ago, at nonlinearity `nl`.
    #[inline]
    fn d11(&self, nl: &Nonlinearity, elapsed: f64) -> f64 {
        pseudoelastic_compliance(
            &self.prony,
            nl.g2,
            elapsed.max(0.0) / (self.a_t * nl.a_sigma),
        )
    }

    /// Response in MPa and the excess stress `x` of the converged fixed point.
    pub fn respond_mpa(&self, input: &LawInput<'_>) -> (MembraneResponse, f64) {
        let (r, x, _) = self.solve(input);
        (r, x)
    }

    /// [`Sf420Film::respond_mpa`] plus the number of evaluations of `h(x)` it took.
    fn solve(&self, input: &LawInput<'_>) -> (MembraneResponse, f64, usize) {
        let inc = Increments::from(&input.strain, input.history);
        let t = input.time;
        if self.superposition == Superposition::Separate && inc.n > 1 {
            return self.solve_separate(&inc, t);
        }
        if inc.n == 1 {
            return self.one_increment(&inc.strain[0], t - inc.start[0]);
        }
        let eval = |x: f64| -> Trial {
            let nl = Nonlinearity::at_excess(x);
            let mut et = [0.0; 3];
            for k in 0..inc.n {
                let d = self.d11(&nl, t - inc.start[k]);
                for j in 0..3 {
                    et[j] += inc.strain[k][j] / d;
                }
            }
            let response = orthotropic_response(&self.unit, self.criterion, &et);
            Trial {
                x,
                h: (sigma_eff(&response.stress) - self.sigma0).max(0.0) - x,
                response,
            }
        };
        let lo = eval(0.0);
        if lo.h <= 0.0 {
            return (lo.response, 0.0, 1);
        }
        let hi = eval(lo.h);
        if hi.h >= 0.0 {
            return (hi.response, hi.x, 2);
        }
        let (best, n) = illinois(eval, lo, hi);
        (best.response, best.x, n + 2)
    }
}

impl Sf420Film {
    /// One increment `strain` applied `elapsed` seconds ago, on its own: the unit-stiffness
    /// response `r` (Kang–Im once; `σ = r/D11` exactly, by homogeneity) and the scalar fixed point
    /// `x = σ_eff(r)/D11(x) − σ0` when that is positive ([`Sf420Film::excess_fixed_point`]).
    /// Returns the response (MPa), `x` and the number of `D11` evaluations.
    fn one_increment(&self, strain: &Voigt, elapsed: f64) -> (MembraneResponse, f64, usize) {
        let r = orthotropic_response(&self.unit, self.criterion, strain);
        if r.state == FilmState::Slack {
            return (r, 0.0, 0);
        }
        let (x, d, n) = self.excess_fixed_point(sigma_eff(&r.stress), elapsed);
        (
            MembraneResponse {
                stress: r.stress.map(|v| v / d),
                ..r
            },
            x,
            n,
        )
    }

    /// Solve `g(x) = s/D11(x) − σ0 − x = 0` for the excess stress of one increment, `s` being
    /// `σ_eff` of its unit-stiffness response (so its stress has `σ_eff = s/D11`); `x = 0` if
    /// `s/D11(0) ≤ σ0`. `g` is decreasing (D11 grows with x) and `g(g(0)) ≤ 0`, so the root is
    /// bracketed by `[0, g(0)]`; safeguarded Newton with the exact slope
    /// `g' = −s·D11'/D11² − 1`, `D11' = G2_SLOPE·ΔD + g2·ln10·LOG_A_SIGMA_SLOPE·ψ·ΔD'(ψ)`
    /// (bisection whenever a step leaves the bracket), to the tolerances of the coupled fixed
    /// point. Typically 3–5 evaluations (Illinois without the slope took 10–12). Returns
    /// `(x, D11(x), evaluations)`.
    fn excess_fixed_point(&self, s: f64, elapsed: f64) -> (f64, f64, usize) {
        let elapsed = elapsed.max(0.0);
        let eval = |x: f64| -> (f64, f64, f64) {
            let nl = Nonlinearity::at_excess(x);
            let psi = elapsed / (self.a_t * nl.a_sigma);
            let (dd, psi_slope) = self.prony.delta_d_and_log_slope(psi);
            let d = D0_PER_MPA + nl.g2 * dd;
            let d_slope =
                G2_SLOPE * dd + nl.g2 * std::f64::consts::LN_10 * LOG_A_SIGMA_SLOPE * psi_slope;
            let g = s / d - self.sigma0 - x;
            (g, d, -s * d_slope / (d * d) - 1.0)
        };
        let (g0, d0, slope0) = eval(0.0);
        if g0 <= 0.0 {
            return (0.0, d0, 1);
        }
        let (mut lo, mut hi) = (0.0, g0);
        let (mut x, mut g, mut d, mut slope) = (0.0, g0, d0, slope0);
        let mut n = 1;
        while n < MAX_FIXED_POINT_ITERATIONS {
            let newton = x - g / slope;
            let next = if newton >= lo && newton <= hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            (g, d, slope) = eval(next);
            x = next;
            n += 1;
            if g > 0.0 {
                lo = x;
            } else {
                hi = x;
            }
            // The next Newton step is the remaining error (quadratic convergence).
            if (g / slope).abs() <= X_TOLERANCE_MPA + X_TOLERANCE_REL * x {
                break;
            }
        }
        (x, d, n)
    }

    /// [`Superposition::Separate`]: each increment wrinkled on its own strain, with its own
    /// scalar fixed point `x_k = max(0, σ_eff(r_k)/D11_k(x_k) − σ0)` (`r_k` the unit-stiffness
    /// response of `Δε_k`, exact by homogeneity), then summed. Returns the largest `x_k` and the
    /// total number of `h` evaluations. One Kang–Im search per increment, none in the iterations.
    fn solve_separate(&self, inc: &Increments, t: f64) -> (MembraneResponse, f64, usize) {
        let mut stress = [0.0; 3];
        let (mut taut, mut wrinkled) = (false, false);
        let (mut x_max, mut evals) = (0.0f64, 0usize);
        for k in 0..inc.n {
            let (best, x, n) = self.one_increment(&inc.strain[k], t - inc.start[k]);
            match best.state {
                FilmState::Slack => continue,
                FilmState::Taut => taut = true,
                FilmState::Wrinkled => wrinkled = true,
            }
            evals += n;
            x_max = x_max.max(x);
            for j in 0..3 {
                stress[j] += best.stress[j];
            }
        }
        let state = if taut {
            FilmState::Taut
        } else if wrinkled {
            FilmState::Wrinkled
        } else {
            FilmState::Slack
        };
        let wrinkle_angle = if state == FilmState::Slack {
            0.0
        } else {
            principal_stress(&stress)
                .angle
                .rem_euclid(std::f64::consts::PI)
        };
        (
            MembraneResponse {
                stress,
                state,
                wrinkle_angle,
            },
            x_max,
            evals.max(1),
        )
    }
}

/// Regula falsi (Illinois) for `h(x) = 0` on a bracket with `h(a) > 0 > h(b)`; returns the best
/// trial and the number of evaluations.
fn illinois(eval: impl Fn(f64) -> Trial, mut a: Trial, mut b: Trial) -> (Trial, usize) {
    let mut n = 0;
    let (mut ha, mut hb) = (a.h, b.h);
    let mut side = 0i8;
    let mut best = if a.h.abs() < b.h.abs() { a } else { b };
    for _ in 0..MAX_FIXED_POINT_ITERATIONS {
        if (b.x - a.x).abs() <= X_TOLERANCE_MPA + X_TOLERANCE_REL * best.x {
            break;
        }
        let c = eval((a.x * hb - b.x * ha) / (hb - ha));
        n += 1;
        if c.h.abs() < best.h.abs() {
            best = c;
        }
        if c.h == 0.0 {
            break;
        }
        if c.h * hb > 0.0 {
            b = c;
            hb = c.h;
            if side == -1 {
                ha *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            ha = c.h;
            if side == 1 {
                hb *= 0.5;
            }
            side = 1;
        }
    }
    (best, n)
}

impl MembraneLaw for Sf420Film {
    /// Strain in, stress in Pa out (the model works in MPa inside).
    #[inline]
    fn respond(&self, input: &LawInput<'_>) -> MembraneResponse {
        let (r, _) = self.respond_mpa(input);
        MembraneResponse {
            stress: r.stress.map(|v| v * PA_PER_MPA),
            ..r
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sf420::shift::sigma_eff;

    /// The fixed point converges (the returned stress reproduces its own x) in few evaluations,
    /// from the linear range to well past σ0, taut and wrinkled, one and two increments.
    #[test]
    fn fixed_point_converges_in_few_evaluations() {
        let law = Sf420Film::new(293.0);
        let mut two = StrainHistory {
            count: 2,
            ..Default::default()
        };
        two.start_time[1] = 300.0;
        two.start_strain[1] = [0.01, -0.02, 0.005];
        for h in [StrainHistory::default(), two] {
            for scale in [1e-4, 1e-3, 1e-2, 3e-2, 0.1] {
                for shape in [[1.0, 0.8, 0.0], [1.0, -1.5, 0.3], [0.2, 1.0, -0.4]] {
                    let strain = shape.map(|v| v * scale);
                    let (r, x, n) = law.solve(&LawInput {
                        strain,
                        time: 1000.0,
                        history: &h,
                    });
                    // One increment: safeguarded Newton; two: Illinois on the coupled response.
                    let cap = if h.count == 0 { 8 } else { 20 };
                    assert!(n <= cap, "{n} evaluations for ε = {strain:?}");
                    let x_back = (sigma_eff(&r.stress) - law.sigma0).max(0.0);
                    assert!(
                        (x_back - x).abs() <= 1e-9 * (1.0 + x),
                        "x = {x}, from the stress {x_back}"
                    );
                }
            }
        }
    }
}
