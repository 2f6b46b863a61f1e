//! No double counting: a vertex pressed onto a flat sheet gets the same force wherever it
//! lands (face interior, next to an edge, on a shared edge, on a node), k·(gap − z) for a
//! height z; before feature ownership a vertex over a shared edge was pushed by both
//! triangles (2×) and one next to an edge by the face and the edge (≈ 2×).

mod common;
use cleft_contact::{ContactOptions, SelfContact, Stiffness};
use common::{forces_once, grid};

/// Force on the probe tip, total force on the sheet, energy, pair counts.
fn press(x: f64, y: f64, z: f64, gap: f64, k: f64) -> ([f64; 3], [f64; 3], f64, (usize, usize)) {
    // A 4×4 sheet of unit cells at z = 0 (alternating diagonals), and a probe triangle
    // standing on its tip at (x, y, z), rising steeply so no other feature is near.
    let (mut pos, mut tris) = grid(4, 4, 1.0, |u, v| [u, v, 0.0]);
    let n = pos.len() as u32;
    pos.push([x, y, z]);
    pos.push([x + 0.1, y, 0.5]);
    pos.push([x, y + 0.1, 0.5]);
    tris.push([n, n + 1, n + 2]);
    let (f, s) = forces_once(&pos, &tris, gap, k);
    let mut sheet = [0.0; 3];
    for fi in &f[..n as usize] {
        for d in 0..3 {
            sheet[d] += fi[d];
        }
    }
    (
        f[n as usize],
        sheet,
        s.energy,
        (s.vertex_triangle_pairs, s.edge_edge_pairs),
    )
}

#[test]
fn vertex_on_edge_node_or_face_gets_the_same_force() {
    let gap = 0.05;
    let k = 1.0e4;
    let z = 0.4 * gap;
    let want = k * (gap - z);
    // Cell (1,1) has diagonal (1,1)–(2,2) ((i + j) even); cell (2,1) has (3,1)–(2,2).
    let cases = [
        ("face interior", 1.7, 1.3),
        (
            "next to the diagonal edge",
            1.5 + 0.1 * gap,
            1.5 - 0.1 * gap,
        ),
        ("on the diagonal edge (shared by two triangles)", 1.5, 1.5),
        ("on a grid-line edge (shared by two cells)", 2.0, 1.4),
        ("next to a grid-line edge", 2.0 - 0.2 * gap, 1.4),
        (
            "near an interior node, inside a face",
            2.0 + 1.5 * gap,
            2.0 + 2.0 * gap,
        ),
    ];
    for (what, x, y) in cases {
        let (tip, sheet, energy, pairs) = press(x, y, z, gap, k);
        assert_eq!(pairs, (1, 0), "{what}: one owner pair");
        assert!(
            tip[0].abs() < 1e-12 * want && tip[1].abs() < 1e-12 * want,
            "{what}: {tip:?}"
        );
        assert!(
            (tip[2] - want).abs() < 1e-12 * want,
            "{what}: tip force {} vs k(gap − z) = {want}",
            tip[2]
        );
        assert!((sheet[2] + want).abs() < 1e-12 * want, "{what}: {sheet:?}");
        let e = 0.5 * k * (gap - z).powi(2);
        assert!(
            (energy - e).abs() < 1e-12 * e,
            "{what}: energy {energy} vs {e}"
        );
    }
}

#[test]
fn vertex_on_a_node_is_seen_from_both_vertices() {
    // Tip straight over an interior node (eight triangles around it): the tip owns one
    // vertex–node pair (not eight), and the node, itself a vertex within the gap of the probe
    // surface, owns one pair with the tip: two pairs of the same distance, the tip pushed by
    // 2·k(gap − z). This is the two-sided rule (every vertex of either surface within the gap
    // of the other is a contact), the same count as for the tip just off the node where the
    // tip meets a face and the node the probe's tip or edge.
    let gap = 0.05;
    let k = 1.0e4;
    let z = 0.4 * gap;
    let want = 2.0 * k * (gap - z);
    let (tip, sheet, _, pairs) = press(2.0, 2.0, z, gap, k);
    assert_eq!(pairs, (2, 0));
    assert!((tip[2] - want).abs() < 1e-12 * want, "{tip:?} vs {want}");
    assert!((sheet[2] + tip[2]).abs() < 1e-12 * want);
    // Just off the node: still two pairs (tip–face and node–probe), not one per triangle.
    let (_, _, _, pairs) = press(2.0 + 0.1 * gap, 2.0 + 0.2 * gap, z, gap, k);
    assert_eq!(pairs, (2, 0));
}

#[test]
fn vertex_over_a_convex_ridge_is_pushed_once_along_the_edge_normal() {
    // A roof: two triangles meeting at a ridge along y at x = 0, z = 0, sloping down at 30°.
    // A vertex 0.4·gap straight above the ridge lies outside both face regions (in the
    // ridge edge's own wedge): one edge pair, force k·0.6·gap straight up.
    let gap = 0.05;
    let k = 1.0e4;
    let (s30, c30) = (0.5f64, 0.75f64.sqrt());
    let pos = vec![
        [0.0, -1.0, 0.0],
        [0.0, 1.0, 0.0],
        [-c30, 0.0, -s30],
        [c30, 0.0, -s30],
        [0.0, 0.0, 0.4 * gap],
        [0.1, 0.0, 0.5],
        [0.0, 0.1, 0.5],
    ];
    let tris = [[0, 1, 2], [1, 0, 3], [4, 5, 6]];
    let opts = ContactOptions {
        stiffness: Stiffness::Constant(k),
        ..ContactOptions::default()
    };
    let mut c = SelfContact::new(pos.len(), &tris, gap, opts).unwrap();
    let mut f = vec![[0.0; 3]; pos.len()];
    let s = c.compute(&pos, &mut f).unwrap();
    assert_eq!((s.vertex_triangle_pairs, s.edge_edge_pairs), (1, 0));
    let want = k * 0.6 * gap;
    assert!((f[4][2] - want).abs() < 1e-12 * want, "{:?}", f[4]);
    assert!(f[4][0].abs() < 1e-12 * want && f[4][1].abs() < 1e-12 * want);
}
