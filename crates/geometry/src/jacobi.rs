//! Jacobi amplitude and elliptic functions `am, sn, cn, dn` for parameter `m = k²`.
//!
//! `ellip` provides the Legendre integrals but no Jacobi functions, so we invert the incomplete
//! integral of the first kind, `u = F(φ | m)`, by Newton's method: `dF/dφ = 1/√(1 − m sin²φ)`
//! lies in `[1, 1/√(1−m)]`, so the iteration converges from `φ₀ = π/2 · u/K` in a handful of steps.
//! The argument is first reduced to `[−K, K]` with `am(u + 2jK) = am(u) + jπ`, and
//! `am(−u) = −am(u)`. An independent descending-AGM evaluation ([`am_agm`], A&S 16.4) is kept
//! as the cross-check used by the tests.

use std::f64::consts::PI;

/// Complete elliptic integral of the first kind `K(m)`, `m = k²`.
pub fn complete_k(m: f64) -> f64 {
    ellip::ellipk(m).expect("K(m) for 0 <= m < 1")
}

/// Complete elliptic integral of the second kind `E(m)`.
pub fn complete_e(m: f64) -> f64 {
    ellip::ellipe(m).expect("E(m) for 0 <= m <= 1")
}

/// Incomplete integral of the first kind `F(φ | m)` (odd in φ).
pub fn incomplete_f(phi: f64, m: f64) -> f64 {
    if phi < 0.0 {
        return -incomplete_f(-phi, m);
    }
    ellip::ellipf(phi, m).expect("F(phi|m) for 0 <= m < 1")
}

/// Incomplete integral of the second kind `E(φ | m)` (odd in φ).
pub fn incomplete_e(phi: f64, m: f64) -> f64 {
    if phi < 0.0 {
        return -incomplete_e(-phi, m);
    }
    ellip::ellipeinc(phi, m).expect("E(phi|m) for 0 <= m <= 1")
}

/// Jacobi amplitude `am(u | m)` for `0 ≤ m < 1`, by Newton on `F(φ | m) = u`.
pub fn am(u: f64, m: f64) -> f64 {
    let k = complete_k(m);
    // Reduce to [-K, K]: am(u + 2jK) = am(u) + jπ.
    let j = (u / (2.0 * k)).round();
    let ur = u - 2.0 * k * j;
    let sign = ur.signum();
    let ua = ur.abs();
    let mut phi = 0.5 * PI * ua / k;
    for _ in 0..50 {
        let s = phi.sin();
        let step = (incomplete_f(phi, m) - ua) * (1.0 - m * s * s).sqrt();
        phi -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    sign * phi + j * PI
}

/// `(sn, cn, dn)(u | m)`.
pub fn sn_cn_dn(u: f64, m: f64) -> (f64, f64, f64) {
    let phi = am(u, m);
    let (s, c) = phi.sin_cos();
    (s, c, (1.0 - m * s * s).sqrt())
}

/// Jacobi amplitude by the descending arithmetic–geometric mean (Abramowitz & Stegun 16.4.3);
/// an independent algorithm used to check [`am`].
pub fn am_agm(u: f64, m: f64) -> f64 {
    let mut a = vec![1.0_f64];
    let mut c = vec![m.sqrt()];
    let mut b = (1.0 - m).sqrt();
    while c.last().unwrap().abs() > 1e-16 && a.len() < 40 {
        let an = *a.last().unwrap();
        let a1 = 0.5 * (an + b);
        let c1 = 0.5 * (an - b);
        b = (an * b).sqrt();
        a.push(a1);
        c.push(c1);
    }
    let n = a.len() - 1;
    let mut phi = (1u64 << n) as f64 * a[n] * u;
    for i in (1..=n).rev() {
        phi = 0.5 * (phi + (c[i] / a[i] * phi.sin()).asin());
    }
    phi
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn newton_amplitude_matches_agm_amplitude() {
        for &m in &[0.0, 0.1, 0.5, 0.9] {
            for i in -40..=40 {
                let u = i as f64 * 0.11;
                let (x, y) = (am(u, m), am_agm(u, m));
                assert!((x - y).abs() < 1e-12, "m={m} u={u}: {x} vs {y}");
            }
        }
    }

    #[test]
    fn quarter_period_gives_right_angle_and_zero_cn() {
        let m = 0.5;
        let k = complete_k(m);
        assert!((am(k, m) - PI / 2.0).abs() < 1e-13);
        let (_, c, d) = sn_cn_dn(k, m);
        assert!(c.abs() < 1e-13);
        assert!((d - (1.0 - m).sqrt()).abs() < 1e-13);
    }

    #[test]
    fn m_zero_is_circular() {
        for i in 0..20 {
            let u = i as f64 * 0.37 - 3.0;
            assert!((am(u, 0.0) - u).abs() < 1e-13);
        }
    }
}
