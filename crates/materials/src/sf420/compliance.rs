//! SF420 biaxial compliance, its exact inverse, and the pseudoelastic compliance of an interval
//! (PHYSICS.md §4.5). MPa, K, s.

use super::prony::Prony;
use crate::matrix::{Mat3, inverse};
use crate::orthotropic::Orthotropic;

/// Instantaneous compliance `D0`, MPa⁻¹ (= 3.0e-10 Pa⁻¹).
pub const D0_PER_MPA: f64 = 3.0e-4;
/// `S12` of the biaxial compliance shape.
pub const S12: f64 = -0.58;
/// `S66` of the biaxial compliance shape.
pub const S66: f64 = 4.45;

/// Transverse compliance ratio `S22(T) = 1.122 + 6.5895e-4·T − 6.609e-6·T²`.
#[inline]
pub fn s22(t_k: f64) -> f64 {
    1.122 + 6.5895e-4 * t_k - 6.609e-6 * t_k * t_k
}

/// SF420 Poisson ratio `ν12 = −S12/S22(T)` (as defined in REFERENCE.md).
#[inline]
pub fn poisson_12(t_k: f64) -> f64 {
    -S12 / s22(t_k)
}

/// The compliance shape `[[1, S12, 0], [S12, S22(T), 0], [0, 0, S66]]`; `[D] = D11·shape`.
#[inline]
pub fn compliance_shape(t_k: f64) -> Mat3 {
    [[1.0, S12, 0.0], [S12, s22(t_k), 0.0], [0.0, 0.0, S66]]
}

/// Biaxial compliance `[D] = D11·[[1, S12, 0], [S12, S22, 0], [0, 0, S66]]`, MPa⁻¹.
pub fn biaxial_compliance(d11: f64, t_k: f64) -> Mat3 {
    compliance_shape(t_k).map(|row| row.map(|v| d11 * v))
}

/// Pseudoelastic stiffness `Ê^p`: the exact (adjugate) inverse of the biaxial compliance, MPa.
pub fn pseudoelastic_stiffness(d11: f64, t_k: f64) -> Mat3 {
    // det = D11³·S66·(S22 − S12²) > 0 for every temperature of the fit (S22 ≥ 0.74 > 0.3364).
    inverse(&biaxial_compliance(d11, t_k)).expect("SF420 biaxial compliance is invertible")
}

/// The stiffness for `D11 = 1 MPa⁻¹`: `Ê^p = unit_stiffness/D11`, because every increment of one
/// temperature has the same compliance shape.
pub fn unit_stiffness(t_k: f64) -> Orthotropic {
    Orthotropic::from_compliance(&compliance_shape(t_k))
        .expect("SF420 biaxial compliance is invertible")
}

/// Pseudoelastic compliance over an interval of reduced time `Δψ = ψ(t) − ψ(t_{i−1})`:
/// `D^p = D0 + g2·ΔD(Δψ)` (g2 multiplies the transient part only), MPa⁻¹.
#[inline]
pub fn pseudoelastic_compliance(prony: &Prony, g2: f64, delta_psi: f64) -> f64 {
    D0_PER_MPA + g2 * prony.delta_d(delta_psi)
}
