//! Long, nearly parallel edges crossing in their middles carry a full edge–edge pair.
//!
//! Regression (found 2026-12-17 on the nasa-b1 clefting test at thesis resolution): near the
//! top fitting the mesh has slivers with 0.51 m meridional edges and a 3 mm gap, and the
//! meridians of neighbouring lobes are only a few degrees apart. The parallel fade of an
//! edge–edge pair acted below a fixed 13°, so two such edges 2.4° apart, crossing far from
//! their ends (where no vertex pair reaches), had ≈ 0.4% of the pair force and passed
//! through each other. The fade now acts only below `sin θ = g/L_min`.

mod common;
use common::forces_once;

/// Two sliver triangles whose long (free) edges, 0.5 m, cross at `deg` in plan at mid-length,
/// `z` apart; each apex is 1 cm off to its own side and tilted 1 cm away from the other
/// triangle, so no other feature is within the gap.
fn slivers(deg: f64, z: f64) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    let (sn, cs) = deg.to_radians().sin_cos();
    let pos = vec![
        [-0.25, 0.0, 0.0],
        [0.25, 0.0, 0.0],
        [0.0, -0.01, -0.01],
        [-0.25 * cs, -0.25 * sn, z],
        [0.25 * cs, 0.25 * sn, z],
        [0.0, 0.01, z + 0.01],
    ];
    (pos, vec![[0, 1, 2], [3, 5, 4]])
}

#[test]
fn long_edges_crossing_at_a_few_degrees_are_kept_apart() {
    let (gap, k) = (0.003, 1e3);
    for deg in [1.0, 2.4, 5.0, 30.0] {
        let z = 0.5 * gap;
        let (pos, tris) = slivers(deg, z);
        let (f, s) = forces_once(&pos, &tris, gap, k);
        assert_eq!(
            (s.vertex_triangle_pairs, s.edge_edge_pairs),
            (0, 1),
            "{deg}°: only the long edges are within the gap"
        );
        // Full weight (ends and parallel fade at 1: sin θ ≫ g/L = 0.006): the upper
        // triangle is pushed up by k (g − d), the lower one down by as much.
        let up: f64 = f[3..].iter().map(|v| v[2]).sum();
        let down: f64 = f[..3].iter().map(|v| v[2]).sum();
        let want = k * (gap - z);
        assert!((up - want).abs() < 1e-9 * want, "{deg}°: {up} vs {want}");
        assert!((down + want).abs() < 1e-9 * want, "{deg}°: {down}");
    }
}
