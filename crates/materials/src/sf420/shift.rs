//! SF420 shift factors and nonlinearity (PHYSICS.md §4.5). MPa, K, s; `log` is log10.

use crate::law::Voigt;

/// Reference temperature of the Prony series, K.
pub const T0_K: f64 = 293.16;
/// `σ_eff` anisotropy coefficients: `σ_eff² = σ11² + 2·A12·σ11·σ22 + A22·σ22² + A66·τ12²`.
pub const A12: f64 = -0.4;
/// See [`A12`].
pub const A22: f64 = 1.44;
/// See [`A12`].
pub const A66: f64 = 0.8;
/// `log a_σ = −LOG_A_SIGMA_SLOPE·x`.
pub const LOG_A_SIGMA_SLOPE: f64 = 0.126;
/// `g2 = 1 + G2_SLOPE·x`.
pub const G2_SLOPE: f64 = 0.1875;

/// `log10 a_T`: `(T − 293.16)·[7.33e-4·(T − 273.16) − 0.179133]` above 233.16 K,
/// `3.1068 − 0.2350275·(T − 273.16)` at or below.
#[inline]
pub fn log_a_t(t_k: f64) -> f64 {
    if t_k > 233.16 {
        (t_k - T0_K) * (7.33e-4 * (t_k - 273.16) - 0.179133)
    } else {
        3.1068 - 0.2350275 * (t_k - 273.16)
    }
}

/// Temperature shift factor `a_T = 10^log a_T`.
#[inline]
pub fn a_t(t_k: f64) -> f64 {
    10f64.powf(log_a_t(t_k))
}

/// Onset of nonlinearity `σ0(T) = 69.527 − 0.430944·T + 6.7962e-4·T²`, MPa.
#[inline]
pub fn sigma0(t_k: f64) -> f64 {
    69.527 - 0.430944 * t_k + 6.7962e-4 * t_k * t_k
}

/// Effective stress `σ_eff` of `(σ11, σ22, τ12)` in MPa (σ11 along the machine direction).
#[inline]
pub fn sigma_eff(s: &Voigt) -> f64 {
    (s[0] * s[0] + 2.0 * A12 * s[0] * s[1] + A22 * s[1] * s[1] + A66 * s[2] * s[2])
        .max(0.0)
        .sqrt()
}

/// The stress nonlinearity at an excess stress `x = max(0, σ_eff − σ0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nonlinearity {
    /// Excess stress `x`, MPa.
    pub x: f64,
    /// Stress shift factor `a_σ = 10^(−0.126·x)`.
    pub a_sigma: f64,
    /// Transient-compliance factor `g2 = 1 + 0.1875·x` (`g0 = g1 = 1`).
    pub g2: f64,
}

impl Nonlinearity {
    /// At excess stress `x` (negative values count as 0: both shifts vanish below σ0).
    #[inline]
    pub fn at_excess(x: f64) -> Self {
        let x = x.max(0.0);
        Self {
            x,
            a_sigma: 10f64.powf(-LOG_A_SIGMA_SLOPE * x),
            g2: 1.0 + G2_SLOPE * x,
        }
    }

    /// For a stress `σ_eff` at temperature `t_k`.
    #[inline]
    pub fn at(sigma_eff: f64, t_k: f64) -> Self {
        Self::at_excess(sigma_eff - sigma0(t_k))
    }
}
