//! Per-node contact gaps from the mesh: [`gaps_from_altitudes`].

use crate::ContactError;

/// Node gaps `g_i = fraction · min_{t ∋ i} h_t` for [`crate::SelfContact::set_node_gaps`]:
/// `fraction` times the smallest of the altitudes `altitudes[t]` (m, one per triangle, e.g. the
/// smallest altitude of each reference triangle) of the triangles at node `i`. A node in no
/// triangle (never in a pair) gets the smallest gap of the mesh, so it cannot raise the
/// largest gap the broad phase is sized for.
///
/// Why this rule: in a flat film a vertex is at least the altitude of its own triangles away
/// from every triangle it does not share (those lie outside its star), so with
/// `fraction < ½` no pair of the flat film is within its gap, however the triangle sizes vary
/// over the mesh; 0.2 (the clefting test's default) leaves room for the in-plane distortion of
/// wrinkled elements. A vertex–triangle pair's gap is at most the vertex's own (the triangle's
/// node gaps interpolated at the closest point, capped by the vertex's), hence at most
/// `fraction` times the altitude round its vertex.
pub fn gaps_from_altitudes(
    n_nodes: usize,
    triangles: &[[u32; 3]],
    altitudes: &[f64],
    fraction: f64,
) -> Result<Vec<f64>, ContactError> {
    if altitudes.len() != triangles.len() {
        return Err(ContactError::LengthMismatch {
            what: "altitudes",
            per: "triangle",
            expected: triangles.len(),
            got: altitudes.len(),
        });
    }
    if !(fraction.is_finite() && fraction > 0.0) {
        return Err(ContactError::BadGap(fraction));
    }
    crate::validate_mesh(n_nodes, triangles)?;
    let mut h = vec![f64::INFINITY; n_nodes];
    for (t, &a) in triangles.iter().zip(altitudes) {
        if !(a.is_finite() && a > 0.0) {
            return Err(ContactError::BadGap(a));
        }
        for &n in t {
            h[n as usize] = h[n as usize].min(a);
        }
    }
    let smallest = h.iter().copied().fold(f64::INFINITY, f64::min);
    if !smallest.is_finite() {
        return Err(ContactError::BadGap(f64::NAN));
    }
    Ok(h.into_iter()
        .map(|h| fraction * if h.is_finite() { h } else { smallest })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_node_takes_the_smallest_altitude_of_its_triangles() {
        // Two triangles sharing edge 1–2, altitudes 1 and 0.1; node 4 is in no triangle.
        let tris = [[0u32, 1, 2], [1, 3, 2]];
        let g = gaps_from_altitudes(5, &tris, &[1.0, 0.1], 0.2).unwrap();
        let want = [0.2, 0.02, 0.02, 0.02, 0.02];
        assert!(
            g.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-15),
            "{g:?}"
        );
    }

    #[test]
    fn bad_altitudes_and_fractions_are_refused() {
        let tris = [[0u32, 1, 2]];
        assert!(gaps_from_altitudes(3, &tris, &[1.0, 2.0], 0.2).is_err());
        assert!(gaps_from_altitudes(3, &tris, &[0.0], 0.2).is_err());
        assert!(gaps_from_altitudes(3, &tris, &[1.0], -0.2).is_err());
    }
}
