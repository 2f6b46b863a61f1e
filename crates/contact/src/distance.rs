//! Narrow phase: closest points between a point and a triangle, and between two segments.
//!
//! Both routines follow the Voronoi-region case analysis of Ericson, *Real-Time Collision
//! Detection* (2005), §5.1.5 (point–triangle) and §5.1.9 (segment–segment), written here on
//! glam `DVec3` so the contact crate controls every branch (parry's `query::details` routines
//! return the same points but not the barycentric weights in one call).
//!
//! The barycentric weights are what distributes a contact force to the nodes: a force `f` on
//! the vertex and `−b_i f` on the triangle nodes sums to zero (Σ b_i = 1), and since the force
//! is parallel to `p − c` (c = Σ b_i x_i, the closest point) its moment about any point is zero,
//! so linear and angular momentum are conserved.

use parry3d_f64::math::Vector;

/// Closest point of a triangle to a query point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointTriangle {
    /// Barycentric weights of the closest point, `c = b[0]·a + b[1]·b + b[2]·c`, `Σ b = 1`,
    /// every `b_i ≥ 0`.
    pub bary: [f64; 3],
    /// The closest point itself.
    pub closest: Vector,
    /// `true` when the closest point lies strictly inside the face (not on an edge or a vertex),
    /// i.e. the query point projects orthogonally into the triangle's interior.
    pub in_face: bool,
}

/// Closest point on triangle `(a, b, c)` to `p` (Ericson §5.1.5). Degenerate (zero-area)
/// triangles are handled: the result is then the closest point of the nearest edge.
#[inline]
pub fn point_triangle(p: Vector, a: Vector, b: Vector, c: Vector) -> PointTriangle {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return vertex(a, [1.0, 0.0, 0.0]);
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return vertex(b, [0.0, 1.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return edge(a + ab * v, [1.0 - v, v, 0.0]);
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return vertex(c, [0.0, 0.0, 1.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return edge(a + ac * w, [1.0 - w, 0.0, w]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return edge(b + (c - b) * w, [0.0, 1.0 - w, w]);
    }
    let denom = va + vb + vc;
    if denom <= 0.0 || !denom.is_finite() {
        // Degenerate triangle that slipped through the region tests: nearest edge.
        return nearest_edge(p, a, b, c);
    }
    let inv = 1.0 / denom;
    let v = vb * inv;
    let w = vc * inv;
    PointTriangle {
        bary: [1.0 - v - w, v, w],
        closest: a + ab * v + ac * w,
        in_face: true,
    }
}

fn vertex(x: Vector, bary: [f64; 3]) -> PointTriangle {
    PointTriangle {
        bary,
        closest: x,
        in_face: false,
    }
}

fn edge(x: Vector, bary: [f64; 3]) -> PointTriangle {
    PointTriangle {
        bary,
        closest: x,
        in_face: false,
    }
}

fn nearest_edge(p: Vector, a: Vector, b: Vector, c: Vector) -> PointTriangle {
    let mut best = vertex(a, [1.0, 0.0, 0.0]);
    let mut best_d = f64::INFINITY;
    for (i, j, x, y) in [(0, 1, a, b), (1, 2, b, c), (0, 2, a, c)] {
        let s = point_segment_param(p, x, y);
        let q = x + (y - x) * s;
        let d = (p - q).length_squared();
        if d < best_d {
            best_d = d;
            let mut bary = [0.0; 3];
            bary[i] = 1.0 - s;
            bary[j] = s;
            best = edge(q, bary);
        }
    }
    best
}

/// Parameter `s ∈ [0, 1]` of the point of segment `x + s (y − x)` closest to `p`.
fn point_segment_param(p: Vector, x: Vector, y: Vector) -> f64 {
    let d = y - x;
    let l2 = d.length_squared();
    if l2 <= 0.0 {
        return 0.0;
    }
    ((p - x).dot(d) / l2).clamp(0.0, 1.0)
}

/// Closest points of two segments.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentSegment {
    /// Parameter on the first segment: `p = p0 + s (p1 − p0)`, `s ∈ [0, 1]`.
    pub s: f64,
    /// Parameter on the second segment: `q = q0 + t (q1 − q0)`, `t ∈ [0, 1]`.
    pub t: f64,
    /// Closest point on the first segment.
    pub p: Vector,
    /// Closest point on the second segment.
    pub q: Vector,
}

/// Closest points between segments `p0p1` and `q0q1` (Ericson §5.1.9). Parallel segments
/// (|d1 × d2|² below `1e-14·|d1|²|d2|²`) take `s` from the first segment's start clamped
/// onto the overlap, which is one of the (non-unique) closest pairs.
#[inline]
pub fn segment_segment(p0: Vector, p1: Vector, q0: Vector, q1: Vector) -> SegmentSegment {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.length_squared();
    let e = d2.length_squared();
    let f = d2.dot(r);
    let (s, t);
    if a <= 0.0 && e <= 0.0 {
        s = 0.0;
        t = 0.0;
    } else if a <= 0.0 {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(r);
        if e <= 0.0 {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 1e-14 * a * e {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    SegmentSegment {
        s,
        t,
        p: p0 + d1 * s,
        q: q0 + d2 * t,
    }
}

/// Cheap lower bound of the distance between segments `p0p1` and `q0q1`: the distance
/// between their midpoints less both half-lengths (bounding spheres). Used to skip the exact
/// closest-point computation for pairs that are clearly apart.
#[inline]
pub fn segment_segment_lower_bound(p0: Vector, p1: Vector, q0: Vector, q1: Vector) -> f64 {
    let mp = (p0 + p1) * 0.5;
    let mq = (q0 + q1) * 0.5;
    (mp - mq).length() - 0.5 * ((p1 - p0).length() + (q1 - q0).length())
}

/// Cheap lower bound of the distance from `p` to triangle `(a, b, c)`: distance to the
/// centroid less the largest centroid–vertex distance (bounding sphere).
#[inline]
pub fn point_triangle_lower_bound(p: Vector, a: Vector, b: Vector, c: Vector) -> f64 {
    let g = (a + b + c) * (1.0 / 3.0);
    let r2 = (a - g)
        .length_squared()
        .max((b - g).length_squared())
        .max((c - g).length_squared());
    (p - g).length() - r2.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> Vector {
        Vector::new(x, y, z)
    }

    const A: [f64; 3] = [0.0, 0.0, 0.0];
    const B: [f64; 3] = [2.0, 0.0, 0.0];
    const C: [f64; 3] = [0.0, 2.0, 0.0];

    fn tri(p: Vector) -> (PointTriangle, f64) {
        let r = point_triangle(p, A.into(), B.into(), C.into());
        (r, (p - r.closest).length())
    }

    #[test]
    fn point_above_face_projects_orthogonally() {
        // p = (0.5, 0.5, 0.3): projection (0.5, 0.5, 0) is inside; distance 0.3;
        // barycentrics of (0.5, 0.5) in the right triangle with legs 2: b1 = x/2, b2 = y/2.
        let (r, d) = tri(v(0.5, 0.5, 0.3));
        assert!((d - 0.3).abs() < 1e-15);
        assert!(r.in_face);
        assert!((r.bary[0] - 0.5).abs() < 1e-15);
        assert!((r.bary[1] - 0.25).abs() < 1e-15);
        assert!((r.bary[2] - 0.25).abs() < 1e-15);
    }

    #[test]
    fn point_beyond_hypotenuse_goes_to_edge() {
        // p = (2, 2, 1): closest on the hypotenuse x + y = 2 is (1, 1, 0);
        // distance² = 1 + 1 + 1 = 3.
        let (r, d) = tri(v(2.0, 2.0, 1.0));
        assert!((d - 3f64.sqrt()).abs() < 1e-15);
        assert!(!r.in_face);
        assert_eq!(r.bary[0], 0.0);
        assert!((r.bary[1] - 0.5).abs() < 1e-15);
    }

    #[test]
    fn point_beyond_vertex_goes_to_vertex() {
        // p = (−1, −1, 0): closest is the vertex A at distance √2.
        let (r, d) = tri(v(-1.0, -1.0, 0.0));
        assert_eq!(r.bary, [1.0, 0.0, 0.0]);
        assert!((d - 2f64.sqrt()).abs() < 1e-15);
        // p = (3, −1, 0): closest is B: distance² = 1 + 1.
        let (r, d) = tri(v(3.0, -1.0, 0.0));
        assert_eq!(r.bary, [0.0, 1.0, 0.0]);
        assert!((d - 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn point_below_leg_goes_to_leg() {
        // p = (1, −2, −2): closest on edge AB is (1, 0, 0): distance √8.
        let (r, d) = tri(v(1.0, -2.0, -2.0));
        assert!((d - 8f64.sqrt()).abs() < 1e-15);
        assert!((r.bary[0] - 0.5).abs() < 1e-15 && (r.bary[1] - 0.5).abs() < 1e-15);
    }

    #[test]
    fn degenerate_triangle_gives_nearest_edge() {
        // Collinear a, b, c along x: the closest point of (1, 1, 0) is (1, 0, 0).
        let r = point_triangle(
            v(1.0, 1.0, 0.0),
            v(0.0, 0.0, 0.0),
            v(2.0, 0.0, 0.0),
            v(3.0, 0.0, 0.0),
        );
        assert!((r.closest - v(1.0, 0.0, 0.0)).length() < 1e-15);
        let s: f64 = r.bary.iter().sum();
        assert!((s - 1.0).abs() < 1e-15);
    }

    #[test]
    fn crossing_segments_distance_is_offset() {
        // x-axis segment [−1, 1] and a y-direction segment at z = 0.5 through (0.25, ·):
        // closest points (0.25, 0, 0) and (0.25, 0, 0.5): distance 0.5, s = 0.625, t = 0.5.
        let r = segment_segment(
            v(-1.0, 0.0, 0.0),
            v(1.0, 0.0, 0.0),
            v(0.25, -1.0, 0.5),
            v(0.25, 1.0, 0.5),
        );
        assert!(((r.p - r.q).length() - 0.5).abs() < 1e-15);
        assert!((r.s - 0.625).abs() < 1e-15);
        assert!((r.t - 0.5).abs() < 1e-15);
    }

    #[test]
    fn skew_segments_clamped_at_endpoint() {
        // Segment 1 from (0,0,0) to (1,0,0); segment 2 from (2,−1,1) to (2,1,1):
        // the lines' closest points would be at x = 2 on line 1 (outside), so s = 1,
        // q = (2, 0, 1): distance² = 1 + 1 = 2.
        let r = segment_segment(
            v(0.0, 0.0, 0.0),
            v(1.0, 0.0, 0.0),
            v(2.0, -1.0, 1.0),
            v(2.0, 1.0, 1.0),
        );
        assert_eq!(r.s, 1.0);
        assert!((r.t - 0.5).abs() < 1e-15);
        assert!(((r.p - r.q).length() - 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn parallel_segments_distance_is_separation() {
        // Parallel segments along x, 0.3 apart in z, overlapping on [0.5, 1].
        let r = segment_segment(
            v(0.0, 0.0, 0.0),
            v(1.0, 0.0, 0.0),
            v(0.5, 0.0, 0.3),
            v(2.0, 0.0, 0.3),
        );
        assert!(((r.p - r.q).length() - 0.3).abs() < 1e-15);
        // Collinear disjoint: [0,1] and [3,4] on x: distance 2.
        let r = segment_segment(
            v(0.0, 0.0, 0.0),
            v(1.0, 0.0, 0.0),
            v(3.0, 0.0, 0.0),
            v(4.0, 0.0, 0.0),
        );
        assert!(((r.p - r.q).length() - 2.0).abs() < 1e-15);
    }

    #[test]
    fn random_points_never_closer_than_sampled_triangle_points() {
        // Independent check: the reported distance is ≤ the distance to any sampled point of
        // the triangle, and the closest point lies in the triangle (barycentrics ≥ 0).
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 4.0 - 2.0
        };
        for _ in 0..200 {
            let a = v(rnd(), rnd(), rnd());
            let b = v(rnd(), rnd(), rnd());
            let c = v(rnd(), rnd(), rnd());
            let p = v(rnd(), rnd(), rnd());
            let r = point_triangle(p, a, b, c);
            let d = (p - r.closest).length();
            assert!(r.bary.iter().all(|&x| x >= 0.0));
            for i in 0..=20 {
                for j in 0..=(20 - i) {
                    let (u, w) = (i as f64 / 20.0, j as f64 / 20.0);
                    let x = a + (b - a) * u + (c - a) * w;
                    assert!(d <= (p - x).length() + 1e-12);
                }
            }
            let q0 = v(rnd(), rnd(), rnd());
            let q1 = v(rnd(), rnd(), rnd());
            let ss = segment_segment(a, b, q0, q1);
            let dss = (ss.p - ss.q).length();
            for i in 0..=40 {
                for j in 0..=40 {
                    let x = a + (b - a) * (i as f64 / 40.0);
                    let y = q0 + (q1 - q0) * (j as f64 / 40.0);
                    assert!(dss <= (x - y).length() + 1e-12);
                }
            }
        }
    }
}
