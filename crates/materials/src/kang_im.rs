//! Kang–Im wrinkling of an orthotropic film: the wrinkle-angle search (PHYSICS.md §4.4).
//!
//! For a trial angle `α` (material axis 1 → tension axis `x`) the film in uniaxial tension along
//! `x` would have the *natural* strains
//! `εy_u = εx·(C21·C66 − C26·C61)/(C26·C62 − C22·C66)`,
//! `γ_u  = εx·(C22·C61 − C21·C62)/(C26·C62 − C22·C66)` with `C = C(α)` of
//! [`Orthotropic::rotated`]. The wrinkle angle is a root of `f(α) = γ_u(α) − γxy(α)` on [0, π)
//! at which the film is over-contracted across the wrinkles, `εy_u ≥ εy`; the stress is then the
//! uniaxial `σx = C11·εx + C12·εy_u + C16·γ_u` rotated back to the material axes.
//!
//! Search: 10 equal intervals (11 samples, `f(π) = f(0)`), each sign change refined by regula
//! falsi (Illinois variant, which keeps the bracket but does not stall on one side). If no root
//! is accepted, the same with 50 intervals (catches pairs of roots closer than 18°). Among the
//! accepted roots the one with the largest tension `σx > 0` is the wrinkle (for isotropic `Ĉ` the
//! two roots are the principal strain directions and this picks the major one, i.e.
//! Miller–Hedgepeth). If none is accepted even then, the natural uniaxial stress along the major
//! principal strain is used (a documented fallback; no test case has needed it).

use crate::law::Voigt;
use crate::orthotropic::{Orthotropic, rotate_strain};
use crate::principal::principal_strain;
use std::f64::consts::PI;

/// First search: equal intervals on [0°, 180°) (PHYSICS.md §4.4).
pub const COARSE_INTERVALS: usize = 10;
/// Second search when the first finds no acceptable root.
pub const FINE_INTERVALS: usize = 50;
/// Regula falsi stops when the bracket is narrower than this, rad (≈ 6e-13°: the angle is then
/// exact to round-off and the stress to ~1e-14 relative).
pub const ANGLE_TOLERANCE: f64 = 1e-14;
/// … or when `|f| ≤ F_TOLERANCE·max|E_ij|` (f is a strain).
pub const F_TOLERANCE: f64 = 1e-16;
/// Over-contraction check `εy_u ≥ εy − CONTRACTION_SLACK·max|E_ij|`: the slack only absorbs
/// round-off, so that a pure uniaxial-stress strain (`εy_u = εy` exactly) is accepted.
pub const CONTRACTION_SLACK: f64 = 1e-12;
/// Iteration cap of one regula falsi refinement (Illinois converges superlinearly; ~10 are used).
pub const MAX_ITERATIONS: usize = 100;

/// A wrinkled (uniaxial) stress found by Kang–Im.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrinkle {
    /// Stress in the material axes.
    pub stress: Voigt,
    /// Wrinkle (tension) angle from material axis 1, rad, in [0, π).
    pub angle: f64,
    /// Uniaxial tension `σx`.
    pub tension: f64,
    /// Strain along the tension, `εx`.
    pub eps_x: f64,
}

impl Wrinkle {
    /// Strain energy density of the wrinkled film: the elastic strain is the natural uniaxial
    /// `(εx, εy_u, γ_u)`, so `W = ½·σx·εx`.
    #[inline]
    pub fn energy(&self) -> f64 {
        0.5 * self.tension * self.eps_x
    }
}

#[derive(Clone, Copy)]
struct Eval {
    alpha: f64,
    f: f64,
    eps_x: f64,
    over_contraction: f64,
    tension: f64,
}

#[inline]
fn eval(c_hat: &Orthotropic, strain: &Voigt, alpha: f64) -> Eval {
    let (s, c) = alpha.sin_cos();
    eval_cs(c_hat, strain, alpha, c, s)
}

/// [`eval`] with `c = cos α`, `s = sin α` given.
#[inline]
fn eval_cs(c_hat: &Orthotropic, strain: &Voigt, alpha: f64, c: f64, s: f64) -> Eval {
    let m = c_hat.rotated_cs(c, s);
    let [ex, ey, gxy] = rotate_strain(strain, c, s);
    let den = m[1][2] * m[2][1] - m[1][1] * m[2][2];
    let eyu = ex * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) / den;
    let gu = ex * (m[1][1] * m[2][0] - m[1][0] * m[2][1]) / den;
    Eval {
        alpha,
        f: gu - gxy,
        eps_x: ex,
        over_contraction: eyu - ey,
        tension: m[0][0] * ex + m[0][1] * eyu + m[0][2] * gu,
    }
}

/// Regula falsi (Illinois) on a bracket with `fa·fb < 0`; returns the evaluation nearest the root.
fn refine(c_hat: &Orthotropic, strain: &Voigt, mut a: Eval, mut b: Eval, f_tol: f64) -> Eval {
    let mut side = 0i8;
    let mut best = if a.f.abs() < b.f.abs() { a } else { b };
    let (mut fa, mut fb) = (a.f, b.f);
    for _ in 0..MAX_ITERATIONS {
        if (b.alpha - a.alpha).abs() <= ANGLE_TOLERANCE || best.f.abs() <= f_tol {
            break;
        }
        let x = (a.alpha * fb - b.alpha * fa) / (fb - fa);
        let e = eval(c_hat, strain, x);
        if e.f.abs() < best.f.abs() {
            best = e;
        }
        if e.f == 0.0 {
            break;
        }
        if e.f * fb > 0.0 {
            b = e;
            fb = e.f;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = e;
            fa = e.f;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    best
}

fn search(c_hat: &Orthotropic, strain: &Voigt, n: usize, scale: f64) -> Option<Eval> {
    let f_tol = F_TOLERANCE * scale;
    let slack = CONTRACTION_SLACK * scale;
    let mut best: Option<Eval> = None;
    let mut consider = |e: Eval| {
        if e.over_contraction >= -slack
            && e.tension > 0.0
            && best.is_none_or(|b| e.tension > b.tension)
        {
            best = Some(e);
        }
    };
    let first = eval(c_hat, strain, 0.0);
    let mut prev = first;
    for k in 1..=n {
        // f has period π: reuse f(0) at α = π so that no root is counted twice.
        let cur = if k == n {
            Eval { alpha: PI, ..first }
        } else {
            eval(c_hat, strain, k as f64 * PI / n as f64)
        };
        if prev.f == 0.0 {
            consider(prev);
        } else if prev.f * cur.f < 0.0 {
            consider(refine(c_hat, strain, prev, cur, f_tol));
        }
        prev = cur;
    }
    best
}

/// The Kang–Im wrinkled stress of `c_hat` for the total strain `strain` (material axes), or
/// `None` when no direction carries tension (slack).
pub fn kang_im_stress(c_hat: &Orthotropic, strain: &Voigt) -> Option<Wrinkle> {
    let scale = strain[0].abs().max(strain[1].abs()).max(strain[2].abs());
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    let found = search(c_hat, strain, COARSE_INTERVALS, scale)
        .or_else(|| search(c_hat, strain, FINE_INTERVALS, scale))
        .or_else(|| {
            let e = eval(c_hat, strain, principal_strain(strain).angle);
            (e.tension > 0.0).then_some(e)
        })?;
    let alpha = found.alpha.rem_euclid(PI);
    let (s, c) = alpha.sin_cos();
    let t = found.tension;
    Some(Wrinkle {
        stress: [t * c * c, t * s * s, t * s * c],
        angle: alpha,
        tension: t,
        eps_x: found.eps_x,
    })
}

/// Natural transverse strain `εy_u` of a uniaxial stress along the direction `alpha` with
/// strain `eps_x` along it (the strain criterion's `ε2ᵤ`; `−ν·εx` for isotropic `Ĉ`).
#[inline]
pub fn natural_transverse_strain(c_hat: &Orthotropic, alpha: f64, eps_x: f64) -> f64 {
    let m = c_hat.rotated(alpha);
    eps_x * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) / (m[1][2] * m[2][1] - m[1][1] * m[2][2])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniaxial_stress_along_material_axis_is_recovered() {
        // Strain of a uniaxial stress of 1 along axis 1: the wrinkle angle is 0 and σx = 1.
        let c = Orthotropic::from_engineering(200.0, 150.0, 0.4, 30.0).unwrap();
        let w = kang_im_stress(&c, &[1.0 / 200.0, -0.6 / 200.0, 0.0]).unwrap();
        assert!(w.angle.min(PI - w.angle) < 1e-9, "{w:?}");
        assert!((w.tension - 1.0).abs() < 1e-9 && (w.stress[0] - 1.0).abs() < 1e-9);
    }

    #[test]
    fn fine_search_finds_the_coarse_root() {
        // The 50-interval pass (used when 10 find nothing) must land on the same wrinkle.
        let c = Orthotropic::from_engineering(300.0, 120.0, 0.5, 40.0).unwrap();
        for e in [
            [1e-3, -2e-3, 5e-4],
            [-1e-3, 2e-3, -3e-3],
            [4e-3, -4e-3, 0.0],
        ] {
            let (a, b) = (
                search(&c, &e, COARSE_INTERVALS, 4e-3).unwrap(),
                search(&c, &e, FINE_INTERVALS, 4e-3).unwrap(),
            );
            assert!(
                (a.alpha - b.alpha).abs() < 1e-10
                    && (a.tension - b.tension).abs() < 1e-10 * a.tension,
                "{e:?}"
            );
        }
    }

    #[test]
    fn natural_transverse_strain_of_isotropic_is_minus_nu() {
        let c = Orthotropic::isotropic(100.0, 0.3);
        assert!((natural_transverse_strain(&c, 0.9, 2.0) + 0.6).abs() < 1e-12);
    }
}
