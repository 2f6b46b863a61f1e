//! Small fixed-size 3×3 matrix helpers for Voigt stiffnesses and compliances (no allocation).

/// A 3×3 matrix, row major: `m[row][col]`.
pub type Mat3 = [[f64; 3]; 3];

/// `a · b`.
#[inline]
pub fn mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    c
}

/// `m · v`.
#[inline]
pub fn mul_vec(m: &Mat3, v: &[f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

/// Exact inverse by the adjugate, `m⁻¹ = adj(m)/det(m)`; `None` when `det(m) == 0` or is not
/// finite. (Closed form, so the SF420 stiffness is the *exact* inverse of its compliance.)
pub fn inverse(m: &Mat3) -> Option<Mat3> {
    let cof =
        |r0: usize, r1: usize, c0: usize, c1: usize| m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
    let a00 = cof(1, 2, 1, 2);
    let a01 = -cof(1, 2, 0, 2);
    let a02 = cof(1, 2, 0, 1);
    let det = m[0][0] * a00 + m[0][1] * a01 + m[0][2] * a02;
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let adj = [
        [a00, -cof(0, 2, 1, 2), cof(0, 1, 1, 2)],
        [a01, cof(0, 2, 0, 2), -cof(0, 1, 0, 2)],
        [a02, -cof(0, 2, 0, 1), cof(0, 1, 0, 1)],
    ];
    let mut inv = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            // `+ 0.0` turns the −0.0 of a negated zero cofactor into 0.0 (cleaner output).
            inv[i][j] = adj[i][j] / det + 0.0;
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_times_matrix_is_identity() {
        let m = [[2.0, -0.5, 0.3], [0.1, 3.0, -1.0], [0.7, 0.2, 1.5]];
        let inv = inverse(&m).unwrap();
        let id = mul(&m, &inv);
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((id[i][j] - want).abs() < 1e-14, "{id:?}");
            }
        }
        assert!(inverse(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]]).is_none());
    }
}
