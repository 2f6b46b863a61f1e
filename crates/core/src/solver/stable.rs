//! The stable time step of the explicit method (PROCEDURES.md §0):
//! `Δt ≤ (L_e/c_d)·(√(1 + ξ²) − ξ)` minimised over the elements, with `L_e` the smallest
//! altitude of a film triangle and `c_d = √(C11/ρ)` (`E/(ρ(1−ν²))` for an isotropic film), and for
//! a bar `2/√(k(1/m_a + 1/m_b))` with `k = EA/L0` and the nodal masses (which is `L0/√(EA/μ)` when
//! the bar's own mass is all its nodes carry, and correctly smaller when a stiff tendon shares
//! nodes with light film). Masses are the step's (scaled) masses.

use crate::model::Model;

/// The stable step estimate before the safety factor, s; `density_scale` multiplies the film
/// density (mass scaling) and `xi` is the fraction of critical damping of the highest mode.
pub fn stable_time_step(model: &Model, mass: &[f64], density_scale: f64, xi: f64) -> f64 {
    let mut dt = f64::INFINITY;
    let t = &model.triangles;
    for e in 0..model.n_triangles() {
        let sec = &model.films[t.section[e] as usize];
        let rho = sec.density * density_scale;
        if rho > 0.0 {
            let c = (sec.wave_modulus() / rho).sqrt();
            dt = dt.min(t.height[e] / c);
        } else {
            // massless film: use the nodal masses with the element's own stiffness bound
            let k = sec.wave_modulus() * sec.thickness * t.area0[e] / (t.height[e] * t.height[e]);
            let m = t.nodes[e]
                .iter()
                .map(|&a| mass[a as usize])
                .fold(f64::INFINITY, f64::min);
            if m > 0.0 {
                dt = dt.min(2.0 * (m / (2.0 * k)).sqrt());
            }
        }
    }
    for e in 0..model.n_bars() {
        let [a, b] = model.bars.nodes[e];
        let k = model.tendons[model.bars.tendon[e] as usize].cable.ea / model.bars.l0[e];
        let (ma, mb) = (mass[a as usize], mass[b as usize]);
        let inv = if ma > 0.0 { 1.0 / ma } else { 0.0 } + if mb > 0.0 { 1.0 / mb } else { 0.0 };
        if inv > 0.0 {
            dt = dt.min(2.0 / (k * inv).sqrt());
        }
    }
    dt * ((1.0 + xi * xi).sqrt() - xi)
}
