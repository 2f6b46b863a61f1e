//! Gershgorin bounds of the tangent stiffness, per node: the largest absolute row sum of the
//! node's three rows of `K` (film material + geometric stiffness with the taut stiffness bound
//! of the section; bars with `EA/L0` and their tension). Used for the fictitious masses of the
//! quasi-static relaxation: with `m_i ≥ R_i·Δt²/4` the central-difference iteration is stable for
//! the linearised problem (Gershgorin: `λ_max(M⁻¹K) ≤ max_i R_i/m_i`).

use crate::materials::Voigt;
use crate::model::Model;

#[inline]
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Accumulate per-node, per-dof absolute row sums into `rows` (zeroed here) and return the
/// largest of each node's three rows in `out`.
///
/// `stress[e]` is the current PK2 stress of triangle `e` (for the geometric stiffness),
/// `axial[b]` the current bar force.
pub fn gershgorin_rows(
    model: &Model,
    x: &[[f64; 3]],
    stress: &[Voigt],
    axial: &[f64],
    rows: &mut [[f64; 3]],
    out: &mut [f64],
) {
    rows.iter_mut().for_each(|r| *r = [0.0; 3]);
    let t = &model.triangles;
    for e in 0..model.n_triangles() {
        let nodes = t.nodes[e];
        let xs = [
            x[nodes[0] as usize],
            x[nodes[1] as usize],
            x[nodes[2] as usize],
        ];
        let f = super::film::deformation_gradient(&xs, &t.dm_inv[e]);
        let sec = &model.films[t.section[e] as usize];
        let c = &sec.stiffness;
        let vol = t.area0[e] * sec.thickness;
        let g = &t.grad[e];
        let s = stress[e];
        // B_a (3 strain rows × 3 dofs) per corner
        let mut b = [[[0.0; 3]; 3]; 3];
        for a in 0..3 {
            for k in 0..3 {
                b[a][0][k] = g[a][0] * f[0][k];
                b[a][1][k] = g[a][1] * f[1][k];
                b[a][2][k] = g[a][0] * f[1][k] + g[a][1] * f[0][k];
            }
        }
        // CB_b = C · B_b
        let mut cb = [[[0.0; 3]; 3]; 3];
        for bb in 0..3 {
            for i in 0..3 {
                for k in 0..3 {
                    cb[bb][i][k] =
                        c[i][0] * b[bb][0][k] + c[i][1] * b[bb][1][k] + c[i][2] * b[bb][2][k];
                }
            }
        }
        for a in 0..3 {
            let na = nodes[a] as usize;
            for i in 0..3 {
                let mut sum = 0.0;
                for bb in 0..3 {
                    let geo = vol
                        * (g[a][0] * (s[0] * g[bb][0] + s[2] * g[bb][1])
                            + g[a][1] * (s[2] * g[bb][0] + s[1] * g[bb][1]));
                    for j in 0..3 {
                        let mut kij = vol
                            * (b[a][0][i] * cb[bb][0][j]
                                + b[a][1][i] * cb[bb][1][j]
                                + b[a][2][i] * cb[bb][2][j]);
                        if i == j {
                            kij += geo;
                        }
                        sum += kij.abs();
                    }
                }
                rows[na][i] += sum;
            }
        }
    }
    let bars = &model.bars;
    for e in 0..model.n_bars() {
        let [a, bnode] = bars.nodes[e];
        let d = [
            x[bnode as usize][0] - x[a as usize][0],
            x[bnode as usize][1] - x[a as usize][1],
            x[bnode as usize][2] - x[a as usize][2],
        ];
        let l = dot(&d, &d).sqrt().max(1e-300);
        let n = [d[0] / l, d[1] / l, d[2] / l];
        let k = model.tendons[bars.tendon[e] as usize].cable.ea / bars.l0[e];
        let geo = axial[e].max(0.0) / l;
        for i in 0..3 {
            let mut sum = 0.0;
            for j in 0..3 {
                let delta = if i == j { 1.0 } else { 0.0 };
                sum += (k * n[i] * n[j] + geo * (delta - n[i] * n[j])).abs();
            }
            rows[a as usize][i] += 2.0 * sum;
            rows[bnode as usize][i] += 2.0 * sum;
        }
    }
    for (o, r) in out.iter_mut().zip(rows.iter()) {
        *o = r[0].max(r[1]).max(r[2]);
    }
}
