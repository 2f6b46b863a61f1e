//! The film triangle: `F = [x2−x1, x3−x1]·Dm⁻¹` (3×2), `E = ½(FᵀF − I)`, `S` from the law,
//! `f_a = A0·t·F·S·∇N_a`, strain energy `A0·t·½S:E`, and the linear bulk viscosity of
//! PROCEDURES.md §0 as an extra in-plane pressure `p = b1·ρ·c_d·L_e·ε̇_vol` (as PK2:
//! `S_v = p·J·C⁻¹`, dissipating `A0·t·J·p·ε̇_vol ≥ 0`).

use crate::materials::principal::stress_angle;
use crate::materials::{FilmState, LawInput, MembraneLaw, StrainHistory, Voigt};
use crate::model::{FilmSection, Model};

/// What the film kernel produces for one triangle, apart from its corner forces (those go to a
/// separate contiguous buffer, [`crate::Fields::tri_force`], which is what the node gather reads).
#[derive(Clone, Copy, Debug, Default)]
pub struct FilmOut {
    /// PK2 stress from the law `(S11, S22, S12)`, Pa (without the viscous part).
    pub stress: Voigt,
    /// Green–Lagrange strain `(E11, E22, γ12)`.
    pub strain: Voigt,
    /// Strain energy `A0·t·½S:E`, J.
    pub energy: f64,
    /// Viscous dissipation rate, W.
    pub viscous_power: f64,
    /// Taut, wrinkled or slack.
    pub state: FilmState,
}

impl FilmOut {
    /// Wrinkle / major stress angle from material axis 1, rad, in [0, π); 0 when slack.
    ///
    /// The step loop asks the law for stress and state only ([`MembraneLaw::respond_stress`]:
    /// the `atan2` of the angle was ~20 % of an isotropic triangle's cost), and the angle is
    /// recovered here when it is wanted: every law's wrinkle angle is the major principal
    /// direction of its stress (the wrinkled stress is uniaxial along the tension), exactly so
    /// for taut and slack elements and to round-off for wrinkled ones.
    #[inline]
    pub fn angle(&self) -> f64 {
        stress_angle(&self.stress)
    }
}

/// Deformation gradient columns `F·e1`, `F·e2` from corner positions and `Dm⁻¹`.
#[inline(always)]
pub fn deformation_gradient(x: &[[f64; 3]; 3], dm_inv: &[[f64; 2]; 2]) -> [[f64; 3]; 2] {
    let mut f = [[0.0; 3]; 2];
    for k in 0..3 {
        let e1 = x[1][k] - x[0][k];
        let e2 = x[2][k] - x[0][k];
        f[0][k] = e1 * dm_inv[0][0] + e2 * dm_inv[1][0];
        f[1][k] = e1 * dm_inv[0][1] + e2 * dm_inv[1][1];
    }
    f
}

#[inline(always)]
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Green–Lagrange strain of triangle `e` at positions `x`.
pub fn green_strain(model: &Model, x: &[[f64; 3]], e: usize) -> Voigt {
    let n = model.triangles.nodes[e];
    let xs = [x[n[0] as usize], x[n[1] as usize], x[n[2] as usize]];
    let f = deformation_gradient(&xs, &model.triangles.dm_inv[e]);
    [
        0.5 * (dot(&f[0], &f[0]) - 1.0),
        0.5 * (dot(&f[1], &f[1]) - 1.0),
        dot(&f[0], &f[1]),
    ]
}

/// The film kernel: the element results and the internal forces (elastic + viscous, N) of its
/// three corners. `vel` (corner velocities) and `viscosity` (`b1·ρ·c_d·L_e`, Pa·s) enable the
/// bulk viscosity; pass `viscosity = 0` to skip it.
#[inline]
pub fn film_kernel(
    x: &[[f64; 3]; 3],
    vel: &[[f64; 3]; 3],
    dm_inv: &[[f64; 2]; 2],
    grad: &[[f64; 2]; 3],
    area0: f64,
    section: &FilmSection,
    time: f64,
    history: &StrainHistory,
    viscosity: f64,
) -> (FilmOut, [[f64; 3]; 3]) {
    let f = deformation_gradient(x, dm_inv);
    let c11 = dot(&f[0], &f[0]);
    let c22 = dot(&f[1], &f[1]);
    let c12 = dot(&f[0], &f[1]);
    let strain = [0.5 * (c11 - 1.0), 0.5 * (c22 - 1.0), c12];
    let r = section.law.respond_stress(&LawInput {
        strain,
        time,
        history,
    });
    let s = r.stress;
    let vol = area0 * section.thickness;
    let energy = 0.5 * vol * (s[0] * strain[0] + s[1] * strain[1] + s[2] * strain[2]);
    let (mut s11, mut s22, mut s12) = (s[0], s[1], s[2]);
    let mut viscous_power = 0.0;
    if viscosity > 0.0 {
        let fd = deformation_gradient(vel, dm_inv);
        let det = c11 * c22 - c12 * c12;
        if det > 0.0 {
            let inv = 1.0 / det;
            let (ci11, ci22, ci12) = (c22 * inv, c11 * inv, -c12 * inv);
            // M = Fᵀ·Ḟ
            let m11 = dot(&f[0], &fd[0]);
            let m12 = dot(&f[0], &fd[1]);
            let m21 = dot(&f[1], &fd[0]);
            let m22 = dot(&f[1], &fd[1]);
            let eps_vol = ci11 * m11 + ci12 * (m21 + m12) + ci22 * m22;
            let j = det.sqrt();
            let p = viscosity * eps_vol;
            s11 += p * j * ci11;
            s22 += p * j * ci22;
            s12 += p * j * ci12;
            viscous_power = vol * j * p * eps_vol;
        }
    }
    // P = F·S columns
    let mut p1 = [0.0; 3];
    let mut p2 = [0.0; 3];
    for k in 0..3 {
        p1[k] = vol * (s11 * f[0][k] + s12 * f[1][k]);
        p2[k] = vol * (s12 * f[0][k] + s22 * f[1][k]);
    }
    let mut out = [[0.0; 3]; 3];
    for a in 0..3 {
        let g = grad[a];
        for k in 0..3 {
            out[a][k] = p1[k] * g[0] + p2[k] * g[1];
        }
    }
    (
        FilmOut {
            stress: s,
            strain,
            energy,
            viscous_power,
            state: r.state,
        },
        out,
    )
}
