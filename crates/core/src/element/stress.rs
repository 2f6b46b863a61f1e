//! Stress post-processing of a film triangle: principal PK2 stresses, and the true (Cauchy)
//! stress `σ = F·S·Fᵀ/J`, `J = det(FᵀF)^½`, resolved in the local meridional/hoop frame
//! (meridional `m` = image of reference axis 1, normalised; hoop `h = n × m` in the current plane).

use crate::materials::{FilmState, Voigt};
use crate::model::Model;

/// Stress measures of one triangle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElementStress {
    /// PK2 `(S11, S22, S12)` in material axes, Pa.
    pub pk2: Voigt,
    /// Principal PK2 stresses `(S_I ≥ S_II)`, Pa.
    pub pk2_principal: [f64; 2],
    /// Cauchy stress in the local frame `(σ_mm, σ_hh, σ_mh)`, Pa.
    pub cauchy_local: [f64; 3],
    /// Principal Cauchy stresses, Pa.
    pub cauchy_principal: [f64; 2],
    /// Film state.
    pub state: FilmState,
    /// Wrinkle / major stress angle from material axis 1, rad.
    pub angle: f64,
}

/// Principal values `(max, min)` of a symmetric 2×2 given as `(a11, a22, a12)`.
#[inline]
pub fn principal(s: [f64; 3]) -> [f64; 2] {
    let m = 0.5 * (s[0] + s[1]);
    let r = (0.25 * (s[0] - s[1]).powi(2) + s[2] * s[2]).sqrt();
    [m + r, m - r]
}

/// Post-process triangle `e` with PK2 stress `pk2`.
pub fn element_stress(
    model: &Model,
    x: &[[f64; 3]],
    e: usize,
    pk2: Voigt,
    state: FilmState,
    angle: f64,
) -> ElementStress {
    let n = model.triangles.nodes[e];
    let xs = [x[n[0] as usize], x[n[1] as usize], x[n[2] as usize]];
    let f = super::film::deformation_gradient(&xs, &model.triangles.dm_inv[e]);
    let d = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (c11, c22, c12) = (d(&f[0], &f[0]), d(&f[1], &f[1]), d(&f[0], &f[1]));
    let j = (c11 * c22 - c12 * c12).max(0.0).sqrt();
    let lm = c11.sqrt();
    let m = [f[0][0] / lm, f[0][1] / lm, f[0][2] / lm];
    let nrm = [
        f[0][1] * f[1][2] - f[0][2] * f[1][1],
        f[0][2] * f[1][0] - f[0][0] * f[1][2],
        f[0][0] * f[1][1] - f[0][1] * f[1][0],
    ];
    let ln = d(&nrm, &nrm).sqrt().max(1e-300);
    let nn = [nrm[0] / ln, nrm[1] / ln, nrm[2] / ln];
    let h = [
        nn[1] * m[2] - nn[2] * m[1],
        nn[2] * m[0] - nn[0] * m[2],
        nn[0] * m[1] - nn[1] * m[0],
    ];
    let a = [d(&f[0], &m), d(&f[1], &m)];
    let b = [d(&f[0], &h), d(&f[1], &h)];
    let s = pk2;
    let q = |u: [f64; 2], v: [f64; 2]| {
        u[0] * (s[0] * v[0] + s[2] * v[1]) + u[1] * (s[2] * v[0] + s[1] * v[1])
    };
    let jj = if j > 0.0 { 1.0 / j } else { 0.0 };
    let cl = [q(a, a) * jj, q(b, b) * jj, q(a, b) * jj];
    ElementStress {
        pk2,
        pk2_principal: principal(pk2),
        cauchy_local: cl,
        cauchy_principal: principal(cl),
        state,
        angle,
    }
}
