//! The bar (tendon, PHYSICS.md §5): `ε = L/L0 − 1`, `N = EA·ε` for `ε > 0` else 0, internal
//! forces `∓N·d/L` on its ends, energy `½·EA·ε²·L0` in tension. Optional linear viscosity
//! `N_v = b1·μ·c·L0·ε̇` with `c = √(EA/μ)`, only while the bar is taut.

use crate::model::Tendon;

/// What the bar kernel produces.
#[derive(Clone, Copy, Debug, Default)]
pub struct BarOut {
    /// Internal forces at its two nodes, N.
    pub f: [[f64; 3]; 2],
    /// Axial force (elastic), N.
    pub axial: f64,
    /// Strain energy, J.
    pub energy: f64,
    /// Viscous dissipation rate, W.
    pub viscous_power: f64,
}

/// The bar kernel. `b1` is the bulk-viscosity coefficient (0 disables).
#[inline]
pub fn bar_kernel(
    xa: &[f64; 3],
    xb: &[f64; 3],
    va: &[f64; 3],
    vb: &[f64; 3],
    l0: f64,
    tendon: &Tendon,
    b1: f64,
) -> BarOut {
    let d = [xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]];
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if l <= 0.0 {
        return BarOut::default();
    }
    let eps = l / l0 - 1.0;
    let n = tendon.cable.axial_force(eps);
    let energy = if n > 0.0 { 0.5 * n * eps * l0 } else { 0.0 };
    let mut total = n;
    let mut viscous_power = 0.0;
    if b1 > 0.0 && eps > 0.0 && tendon.mass_per_length > 0.0 {
        let dv = [vb[0] - va[0], vb[1] - va[1], vb[2] - va[2]];
        let eps_dot = (d[0] * dv[0] + d[1] * dv[1] + d[2] * dv[2]) / (l * l0);
        let c = (tendon.cable.ea / tendon.mass_per_length).sqrt();
        let nv = b1 * tendon.mass_per_length * c * l0 * eps_dot;
        total += nv;
        viscous_power = nv * eps_dot * l0;
    }
    let s = total / l;
    let fb = [s * d[0], s * d[1], s * d[2]];
    BarOut {
        f: [[-fb[0], -fb[1], -fb[2]], fb],
        axial: n,
        energy,
        viscous_power,
    }
}
