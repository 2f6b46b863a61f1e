//! Exact triangle–triangle intersection check of a whole mesh.
//!
//! # What "exact" means here
//! The test is a *geometric predicate*, not a penetration depth: two closed triangles
//! intersect when they share at least one point. Every decision is the sign of an
//! orientation determinant (`orient3d`, and `orient2d` on a coordinate projection for
//! coplanar configurations) evaluated with Shewchuk's adaptive exact arithmetic (crate
//! `robust`), so the answer is the exact answer for the `f64` coordinates given — no
//! tolerance, no epsilon. Consequences of the policy:
//! - touching counts: a vertex lying exactly on another triangle, or two coplanar
//!   triangles sharing part of an edge, *is* an intersection (closed triangles);
//! - pairs that share a node (topologically adjacent) are never tested or reported;
//! - degenerate triangles (three exactly collinear nodes, zero area) are not tested: they have
//!   no plane, and a film mesh with one is broken anyway. [`degenerate_triangles`] lists them
//!   so a caller can report them separately.
//!
//! # Criterion
//! Two closed non-degenerate triangles intersect iff an edge of one meets the other (closed)
//! triangle. (Non-coplanar: their intersection with the common line are two intervals whose
//! overlap contains an endpoint of one of them, and those endpoints lie on edges. Coplanar:
//! either two edges cross or one triangle contains a vertex, i.e. an edge endpoint, of the
//! other.) A segment meets a triangle when its endpoints are not strictly on one side of the
//! triangle's plane and the line through it passes through the closed triangle (three
//! `orient3d` signs agree); a segment lying in the plane is tested in 2-D on the projection
//! that drops the dominant axis of the triangle normal (the projected coordinates are exact
//! copies of the inputs, so the 2-D predicates stay exact).
//!
//! Broad phase: a parry BVH over the exact (not fattened) triangle boxes; each triangle's box
//! is queried in parallel (fixed chunks, pairs sorted), so the result is the same for any
//! thread count.

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::Vector;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};
use rayon::prelude::*;
use robust::{Coord, Coord3D, orient2d, orient3d};

type P = [f64; 3];

#[inline]
fn o3(a: P, b: P, c: P, d: P) -> f64 {
    let k = |p: P| Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    };
    orient3d(k(a), k(b), k(c), k(d))
}

#[inline]
fn o2(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let k = |p: [f64; 2]| Coord { x: p[0], y: p[1] };
    orient2d(k(a), k(b), k(c))
}

/// `true` when the three points are exactly collinear (all three coordinate projections have
/// zero exact 2-D orientation).
pub fn is_degenerate(a: P, b: P, c: P) -> bool {
    (0..3).all(|drop| {
        let pr = |p: P| project(p, drop);
        o2(pr(a), pr(b), pr(c)) == 0.0
    })
}

#[inline]
fn project(p: P, drop: usize) -> [f64; 2] {
    match drop {
        0 => [p[1], p[2]],
        1 => [p[2], p[0]],
        _ => [p[0], p[1]],
    }
}

#[inline]
fn same_side_strict(x: [f64; 3]) -> bool {
    (x[0] > 0.0 && x[1] > 0.0 && x[2] > 0.0) || (x[0] < 0.0 && x[1] < 0.0 && x[2] < 0.0)
}

/// Exact intersection test of two closed, non-degenerate triangles (see the module docs).
/// Degenerate input returns `false` (not tested).
pub fn triangles_intersect(t1: [P; 3], t2: [P; 3]) -> bool {
    // Plane rejection: all vertices of one strictly on one side of the other's plane.
    let d1 = [
        o3(t2[0], t2[1], t2[2], t1[0]),
        o3(t2[0], t2[1], t2[2], t1[1]),
        o3(t2[0], t2[1], t2[2], t1[2]),
    ];
    if same_side_strict(d1) {
        return false;
    }
    let d2 = [
        o3(t1[0], t1[1], t1[2], t2[0]),
        o3(t1[0], t1[1], t1[2], t2[1]),
        o3(t1[0], t1[1], t1[2], t2[2]),
    ];
    if same_side_strict(d2) {
        return false;
    }
    if is_degenerate(t1[0], t1[1], t1[2]) || is_degenerate(t2[0], t2[1], t2[2]) {
        return false;
    }
    for k in 0..3 {
        let (p, q) = (t1[k], t1[(k + 1) % 3]);
        if segment_meets_triangle(p, q, d1[k], d1[(k + 1) % 3], t2) {
            return true;
        }
        let (p, q) = (t2[k], t2[(k + 1) % 3]);
        if segment_meets_triangle(p, q, d2[k], d2[(k + 1) % 3], t1) {
            return true;
        }
    }
    false
}

/// Segment `pq` against closed triangle `t`; `op`, `oq` are `orient3d(t, p)`, `orient3d(t, q)`.
fn segment_meets_triangle(p: P, q: P, op: f64, oq: f64, t: [P; 3]) -> bool {
    if (op > 0.0 && oq > 0.0) || (op < 0.0 && oq < 0.0) {
        return false;
    }
    if op == 0.0 && oq == 0.0 {
        return coplanar_segment_triangle(p, q, t);
    }
    // The segment touches the plane in exactly one point: the line test decides.
    let s = [
        o3(p, q, t[0], t[1]),
        o3(p, q, t[1], t[2]),
        o3(p, q, t[2], t[0]),
    ];
    (s[0] >= 0.0 && s[1] >= 0.0 && s[2] >= 0.0) || (s[0] <= 0.0 && s[1] <= 0.0 && s[2] <= 0.0)
}

fn coplanar_segment_triangle(p: P, q: P, t: [P; 3]) -> bool {
    // Drop the dominant axis of the (floating-point) normal: for a non-degenerate triangle
    // the projection is non-degenerate, and the 2-D predicates on it are exact.
    let e1 = [t[1][0] - t[0][0], t[1][1] - t[0][1], t[1][2] - t[0][2]];
    let e2 = [t[2][0] - t[0][0], t[2][1] - t[0][1], t[2][2] - t[0][2]];
    let n = [
        (e1[1] * e2[2] - e1[2] * e2[1]).abs(),
        (e1[2] * e2[0] - e1[0] * e2[2]).abs(),
        (e1[0] * e2[1] - e1[1] * e2[0]).abs(),
    ];
    let drop = if n[0] >= n[1] && n[0] >= n[2] {
        0
    } else if n[1] >= n[2] {
        1
    } else {
        2
    };
    let (p, q) = (project(p, drop), project(q, drop));
    let (a, b, c) = (
        project(t[0], drop),
        project(t[1], drop),
        project(t[2], drop),
    );
    point_in_triangle_2d(p, a, b, c)
        || point_in_triangle_2d(q, a, b, c)
        || segments_meet_2d(p, q, a, b)
        || segments_meet_2d(p, q, b, c)
        || segments_meet_2d(p, q, c, a)
}

fn point_in_triangle_2d(p: [f64; 2], a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    let s = [o2(a, b, p), o2(b, c, p), o2(c, a, p)];
    (s[0] >= 0.0 && s[1] >= 0.0 && s[2] >= 0.0) || (s[0] <= 0.0 && s[1] <= 0.0 && s[2] <= 0.0)
}

fn on_segment_2d(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// Closed segments `ab` and `cd` in 2-D share a point (exact).
fn segments_meet_2d(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let d1 = o2(c, d, a);
    let d2 = o2(c, d, b);
    let d3 = o2(a, b, c);
    let d4 = o2(a, b, d);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment_2d(c, d, a))
        || (d2 == 0.0 && on_segment_2d(c, d, b))
        || (d3 == 0.0 && on_segment_2d(a, b, c))
        || (d4 == 0.0 && on_segment_2d(a, b, d))
}

#[inline]
pub(crate) fn share_node(a: [u32; 3], b: [u32; 3]) -> bool {
    a.iter().any(|x| b.contains(x))
}

fn tri_points(positions: &[P], t: [u32; 3]) -> [P; 3] {
    [
        positions[t[0] as usize],
        positions[t[1] as usize],
        positions[t[2] as usize],
    ]
}

pub(crate) fn exact_box(pts: &[P]) -> Aabb {
    let mut lo = Vector::splat(f64::INFINITY);
    let mut hi = Vector::splat(f64::NEG_INFINITY);
    for p in pts {
        let v = Vector::from_array(*p);
        lo = lo.min(v);
        hi = hi.max(v);
    }
    Aabb::new(lo, hi)
}

/// Chunk size of the parallel queries: fixed, so the work split (and the output order)
/// does not depend on the number of threads.
const CHUNK: usize = 512;

/// All pairs `(i, j)`, `i < j`, of triangles that share no node and intersect (exact
/// predicate, see the module docs), sorted. Panics if a triangle names a node outside
/// `positions` (use [`crate::validate_mesh`] first on untrusted input).
pub fn intersections(positions: &[P], triangles: &[[u32; 3]]) -> Vec<(u32, u32)> {
    if triangles.len() < 2 {
        return Vec::new();
    }
    let boxes: Vec<Aabb> = triangles
        .par_iter()
        .map(|t| exact_box(&tri_points(positions, *t)))
        .collect();
    let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes);
    let chunks: Vec<Vec<(u32, u32)>> = (0..triangles.len())
        .collect::<Vec<_>>()
        .par_chunks(CHUNK)
        .map(|ids| {
            let mut out = Vec::new();
            for &i in ids {
                let ti = triangles[i];
                let pi = tri_points(positions, ti);
                let start = out.len();
                for j in bvh.intersect_aabb(&boxes[i]) {
                    let j = j as usize;
                    if j <= i || share_node(ti, triangles[j]) {
                        continue;
                    }
                    if triangles_intersect(pi, tri_points(positions, triangles[j])) {
                        out.push((i as u32, j as u32));
                    }
                }
                out[start..].sort_unstable();
            }
            out
        })
        .collect();
    chunks.concat()
}

/// Number of intersecting non-adjacent triangle pairs ([`intersections`]`.len()`).
pub fn count_intersections(positions: &[P], triangles: &[[u32; 3]]) -> usize {
    intersections(positions, triangles).len()
}

/// Indices of the triangles whose three nodes are exactly collinear (not tested by
/// [`intersections`]).
pub fn degenerate_triangles(positions: &[P], triangles: &[[u32; 3]]) -> Vec<u32> {
    triangles
        .iter()
        .enumerate()
        .filter(|(_, t)| {
            let p = tri_points(positions, **t);
            is_degenerate(p[0], p[1], p[2])
        })
        .map(|(i, _)| i as u32)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: [P; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

    #[test]
    fn piercing_triangle_intersects() {
        let u = [[0.2, 0.2, -1.0], [0.2, 0.2, 1.0], [0.3, 0.25, 1.0]];
        assert!(triangles_intersect(T, u));
        assert!(triangles_intersect(u, T));
    }

    #[test]
    fn triangle_above_does_not_intersect() {
        let u = [[0.2, 0.2, 1e-300], [0.9, 0.0, 1e-300], [0.0, 0.9, 1.0]];
        assert!(!triangles_intersect(T, u));
    }

    #[test]
    fn vertex_touching_face_counts() {
        // A vertex exactly on the face (closed triangles): intersecting.
        let u = [[0.25, 0.25, 0.0], [0.25, 0.25, 1.0], [0.5, 0.0, 1.0]];
        assert!(triangles_intersect(T, u));
        // Just above by one ulp of a small number: not intersecting.
        let u = [[0.25, 0.25, 1e-200], [0.25, 0.25, 1.0], [0.5, 0.0, 1.0]];
        assert!(!triangles_intersect(T, u));
    }

    #[test]
    fn line_through_plane_outside_triangle_misses() {
        // Crosses the plane z = 0 at (0.6, 0.6), outside the hypotenuse x + y = 1.
        let u = [[0.6, 0.6, -1.0], [0.6, 0.6, 1.0], [2.0, 2.0, 0.5]];
        assert!(!triangles_intersect(T, u));
    }

    #[test]
    fn coplanar_cases() {
        // Overlapping coplanar.
        let u = [[0.5, 0.1, 0.0], [1.5, 0.1, 0.0], [0.5, 1.0, 0.0]];
        assert!(triangles_intersect(T, u));
        // One contains the other.
        let u = [[0.1, 0.1, 0.0], [0.3, 0.1, 0.0], [0.1, 0.3, 0.0]];
        assert!(triangles_intersect(T, u));
        assert!(triangles_intersect(u, T));
        // Disjoint coplanar across the hypotenuse.
        let u = [[1.0, 0.5, 0.0], [1.0, 1.0, 0.0], [0.5, 1.0, 0.0]];
        assert!(!triangles_intersect(T, u));
        // Sharing a point of the hypotenuse only (touching edge-to-vertex).
        let u = [[0.5, 0.5, 0.0], [1.0, 1.0, 0.0], [0.5, 1.0, 0.0]];
        assert!(triangles_intersect(T, u));
    }

    #[test]
    fn edge_crossing_edge_in_space() {
        // u's edge crosses T's edge x ∈ [0,1], y = 0 at (0.5, 0, 0) without piercing the face.
        let u = [[0.5, -0.5, -0.5], [0.5, 0.5, 0.5], [0.5, -1.0, 1.0]];
        assert!(triangles_intersect(T, u));
        // Same, shifted up by 1e-9 in z: the crossing moves to y = −1e-9, outside T: misses.
        let u = [
            [0.5, -0.5, -0.5 + 1e-9],
            [0.5, 0.5, 0.5 + 1e-9],
            [0.5, -1.0, 1.0 + 1e-9],
        ];
        assert!(!triangles_intersect(T, u));
    }

    #[test]
    fn degenerate_triangle_detected_and_skipped() {
        let pos = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]];
        assert!(is_degenerate(pos[0], pos[1], pos[2]));
        assert!(!is_degenerate(T[0], T[1], T[2]));
        assert_eq!(degenerate_triangles(&pos, &[[0, 1, 2]]), vec![0]);
    }

    #[test]
    fn adjacent_pairs_are_excluded() {
        // Two triangles sharing node 0 that cross each other: excluded by topology.
        let pos = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.3, 0.3, -1.0],
            [0.3, 0.3, 1.0],
        ];
        assert!(triangles_intersect(
            [pos[0], pos[1], pos[2]],
            [pos[0], pos[3], pos[4]]
        ));
        assert!(intersections(&pos, &[[0, 1, 2], [0, 3, 4]]).is_empty());
        // The same crossing triangle on its own nodes is reported.
        let mut pos2 = pos.to_vec();
        pos2.push([0.0, 0.0, 0.0]);
        assert_eq!(intersections(&pos2, &[[0, 1, 2], [5, 3, 4]]), vec![(0, 1)]);
    }
}
