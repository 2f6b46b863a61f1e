//! `sf420_pseudoelastic`: every SF420 quantity at one constant stress, temperature and time —
//! what `cleft materials sf420` prints.

use super::compliance::{pseudoelastic_compliance, pseudoelastic_stiffness, s22};
use super::prony::Prony;
use super::shift::{Nonlinearity, a_t, sigma_eff, sigma0};
use crate::matrix::Mat3;

/// SF420 at a constant stress (MPa, s, K).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sf420Report {
    /// Effective stress σ_eff, MPa.
    pub sigma_eff: f64,
    /// Onset of nonlinearity σ0(T), MPa.
    pub sigma0: f64,
    /// Temperature shift factor.
    pub a_t: f64,
    /// Stress shift factor.
    pub a_sigma: f64,
    /// Transient-compliance factor.
    pub g2: f64,
    /// Reduced time `ψ = t/(a_T·a_σ)`, s.
    pub psi: f64,
    /// Transient compliance ΔD(ψ), MPa⁻¹.
    pub delta_d: f64,
    /// `D11 = D0 + g2·ΔD(ψ)`, MPa⁻¹.
    pub d11: f64,
    /// `E11^p = 1/D11`, MPa.
    pub e11p_mpa: f64,
    /// `E22^p = 1/(S22·D11)`, MPa.
    pub e22p_mpa: f64,
    /// `S22(T)`.
    pub s22: f64,
    /// Pseudoelastic stiffness (exact inverse of the biaxial compliance), MPa.
    pub stiffness_mpa: Mat3,
}

/// The pseudoelastic state of SF420 held at a constant stress `(σ11, σ22, τ12)` (MPa) for `time_s`
/// seconds at `temperature_k`: `ψ = t/(a_T·a_σ)`, `D11 = D0 + g2·ΔD(ψ)`, `Ê^p = [D]⁻¹`.
/// Inputs are not checked (the CLI and Python doors reject non-finite values, T ≤ 0, t < 0).
pub fn sf420_pseudoelastic(temperature_k: f64, stress_mpa: [f64; 3], time_s: f64) -> Sf420Report {
    let prony = Prony::sf420();
    let se = sigma_eff(&stress_mpa);
    let s0 = sigma0(temperature_k);
    let nl = Nonlinearity::at(se, temperature_k);
    let at = a_t(temperature_k);
    let psi = time_s / (at * nl.a_sigma);
    let delta_d = prony.delta_d(psi);
    let d11 = pseudoelastic_compliance(&prony, nl.g2, psi);
    let s22 = s22(temperature_k);
    Sf420Report {
        sigma_eff: se,
        sigma0: s0,
        a_t: at,
        a_sigma: nl.a_sigma,
        g2: nl.g2,
        psi,
        delta_d,
        d11,
        e11p_mpa: 1.0 / d11,
        e22p_mpa: 1.0 / (s22 * d11),
        s22,
        stiffness_mpa: pseudoelastic_stiffness(d11, temperature_k),
    }
}
