//! The weight of an edge–edge pair and its exact gradient.
//!
//! An edge–edge pair owns only the configurations no vertex–feature pair covers: two edges
//! whose closest points lie inside both edges, crossing at an angle. Where the closest point
//! approaches an endpoint, the configuration is a vertex near an edge (owned by that
//! vertex's vertex–triangle pairs), and where the edges become parallel the closest points
//! are not unique and the endpoints are again near the other edge. Rather than dropping the
//! pair at those boundaries (a jump in the energy, hence in the force, which a relaxation
//! cannot converge across), its energy is multiplied by a weight that fades smoothly to zero:
//!
//! `w = ψ(s L₁/g) ψ((1−s) L₁/g) ψ(t L₂/g) ψ((1−t) L₂/g) ψ(q/q₀)`
//!
//! with `ψ(x) = 3x² − 2x³` on `[0, 1]` (0 below, 1 above), `s, t` the closest-point parameters,
//! `L₁, L₂` the edge lengths, `g` the gap (so the fade covers one gap of length at each end:
//! the band in which the endpoint's own vertex–edge contact is also within the gap), and
//! `q = 1 − (d₁·d₂)²/(|d₁|²|d₂|²) = sin²θ` with `q₀ = min(0.05, (g/L_min)²)`,
//! `L_min = min(L₁, L₂)`. Below `q₀` the pair fades out: the crossing point of nearly parallel
//! edges runs along them faster than the pair force can follow (0.05, θ ≈ 13°, see the module
//! tests). But the fade is safe only where the endpoints' own vertex–edge pairs take over,
//! i.e. where the shorter edge's ends are within one gap of the other edge's line:
//! `L_min·sin θ ≤ g`. For edges a few gaps long that is about 13° anyway; for the long
//! slivers at a balloon's fittings (0.51 m meridional edges, a 3 mm gap, neighbouring
//! meridians 1–3° apart) a fixed 13° left long edges crossing in their middles without any
//! pair: on the nasa-b1 clefting test at thesis resolution, edges of lobes two apart passed
//! through each other near the top fitting at 2.4° (found 2026-12-17). Hence the cap
//! `(g/L_min)²` (0.34° there).
//!
//! Edge–edge pairs are further needed only where both edges are *ridges*. The region on one
//! side of a locally flat or concave (valley) surface is convex, so a straight edge whose two
//! ends are held off that surface by their vertex–triangle pairs cannot reach it in between;
//! only across a convex ridge (or a free edge of the film, which one can go round) can an
//! edge slip between vertices, and only where the other edge is a ridge too are its own ends
//! not enough (a flat or valley patch around an edge holds it by its vertices likewise).
//! How far a ridge of bend β pokes above the chord of an edge of length `L` lying across it
//! is its *rise* `ρ = (L/2)·sin(β/2)`; with `cos β = n₁·n₂` (the normals of the edge's two
//! faces, oriented consistently through the edge) `sin(β/2) = √(c/2)`, `c = 1 − n₁·n₂`, and we
//! take `L` = the edge's own length (neighbouring edges of a film mesh are alike). Each edge
//! carries the bend weight `b(e) = ψ((ρ/g − 0.2)/0.3)`: no edge–edge pairs while the rise is
//! below a fifth of the gap (the edge's own vertex pairs keep it at `g − pen − ρ`, still well
//! off the other surface, and the jitter of a flat film would otherwise switch pairs on and
//! off everywhere), full weight from half the gap on; `b = 1` on a free edge (one face). The
//! pair weight is `w·b(E)·b(F)`: sheets lying flat on each other have no edge–edge pairs at
//! all (their vertex–face pairs hold them), creases and free edges crossing each other have
//! full ones.
//!
//! The pair energy is `w·b(E)·b(F)·½k(g−d)²`, its force the exact gradient at fixed bend
//! weights (including `−½k(g−d)² b b ∇w`).
//!
//! *Frozen bend weights.* The bend weights are computed in a bend pass and held until some
//! node has moved `BEND_REFRESH` (0.1) × its gap from where it was then
//! (`crate::self_contact`), a rule of the motion alone, so the forces do not depend on the
//! Verlet lists; between passes the energy is that of fixed weights and the forces are its
//! exact gradient. Until 2026-12-17 the weights followed every step and the force included
//! `−½k(g−d)² w ∇(b b)` on the corners of the edges' faces. For a long edge between narrow
//! faces that term is far stiffer than the penalty: the rise `(L/2)·sin(β/2)` moves
//! `L/(4h)` times faster than the faces' corners (a corner moved by `δ` turns its face by
//! `δ/h`), so across the ramp of `b` (0.3 g of rise) the weight goes from 0 to 1 within
//! `1.2 h g/L` of corner motion and the term's stiffness is about
//! `½k(g−d)²·6(L/(1.2 h g))²`. On nasa-b1's gathered crease (coarse mesh: 1.02 m meridional
//! edges, faces 2.5 cm wide, gap 4 cm, 4 mm into it) that was ~1e5 N/m against a penalty of
//! 3e3 and a fictitious mass of 1.5e4: one crease node received 1–8 N per pair from it,
//! switched on and off every few iterations as it moved 0.1 mm, carried 94% of the kinetic
//! energy and kept the relaxation from converging (`tests/frozen_bends.rs`). Frozen, a
//! weight changes only at a pass, by what the geometry then gives: a step of
//! `Δb·k(g−d)` in the pair's force, once per 0.1 gap of motion, none at rest.
//!
//! *Monotone bend weights.* Within a step a bend pass never lowers an edge's weight: it keeps
//! `max(b_geometry, b_before)`, and the start of a step
//! (`SelfContact::restart_bend_weights`, called by the solver for every step) takes the
//! weights afresh from the geometry. An edge whose weight is positive stays in the edge–edge
//! broad phase at every list build of the step, so its pairs do not vanish when its rise falls
//! again. The reason (2026-12-18, VALIDATION stall item 19): in the gathered film of a cleft
//! the edges' rises go up and down by a few per cent of the gap as the pleats settle, and
//! with weights that followed them down as well as up, pass after pass (a pass every ~6
//! iterations on nasa-b1's seed) switched force steps `Δb·k(g−d)` on and off: the seed
//! stalled at a residual of 2.7e-3 with a shallow cleft. A monotone weight's total change
//! within a step is bounded (it can only rise, to at most 1), so the steps die out as the film
//! comes to rest. The cost is that an edge bent once in a step and flat again keeps its edge–edge
//! pairs: where it lies on another sheet, those add to the vertex–triangle pairs' force
//! (conservatively: a larger penalty, not a jump) until the next step.

use parry3d_f64::math::Vector;

/// Largest `sin²θ` below which the parallel fade acts (θ ≈ 13°); an edge pair's own is
/// `min(PARALLEL_Q0, (g/L_min)²)`, see the module docs.
pub const PARALLEL_Q0: f64 = 0.05;

#[inline]
fn psi(x: f64) -> (f64, f64) {
    if x <= 0.0 {
        (0.0, 0.0)
    } else if x >= 1.0 {
        (1.0, 0.0)
    } else {
        (x * x * (3.0 - 2.0 * x), 6.0 * x * (1.0 - x))
    }
}

/// Weight `w` of the edge pair `p0p1`, `q0q1` with interior closest-point parameters `s, t`
/// (`0 < s, t < 1`), and `∂w/∂(p0, p1, q0, q1)`.
pub fn edge_pair_weight(
    p0: Vector,
    p1: Vector,
    q0: Vector,
    q1: Vector,
    s: f64,
    t: f64,
    gap: f64,
) -> (f64, [Vector; 4]) {
    let d1 = p1 - p0;
    let d2 = q1 - q0;
    let r = p0 - q0;
    let a = d1.length_squared();
    let e = d2.length_squared();
    let b = d1.dot(d2);
    let l1 = a.sqrt();
    let l2 = e.sqrt();
    let q = 1.0 - b * b / (a * e);
    // The pair's own parallel threshold q₀ = min(PARALLEL_Q0, (g/L_min)²) (module docs).
    let first_shorter = l1 <= l2;
    let l_min = l1.min(l2);
    let q0_len = (gap / l_min).powi(2);
    let q0 = PARALLEL_Q0.min(q0_len);
    let (w1, g1) = psi(s * l1 / gap);
    let (w2, g2) = psi((1.0 - s) * l1 / gap);
    let (w3, g3) = psi(t * l2 / gap);
    let (w4, g4) = psi((1.0 - t) * l2 / gap);
    let x5 = q / q0;
    let (w5, g5) = psi(x5);
    let w = w1 * w2 * w3 * w4 * w5;
    let zero = [Vector::ZERO; 4];
    if w == 0.0 || (g1 == 0.0 && g2 == 0.0 && g3 == 0.0 && g4 == 0.0 && g5 == 0.0) {
        return (w, zero);
    }
    // Gradients with respect to (d1, d2, r).
    let c = d1.dot(r);
    let f = d2.dot(r);
    let dd = a * e - b * b;
    // D = ae − b²
    let dd_d1 = d1 * (2.0 * e) - d2 * (2.0 * b);
    let dd_d2 = d2 * (2.0 * a) - d1 * (2.0 * b);
    // s = (b f − c e)/D
    let ns_d1 = d2 * f - r * e;
    let ns_d2 = d1 * f + r * b - d2 * (2.0 * c);
    let ns_r = d2 * b - d1 * e;
    let s_d1 = (ns_d1 - dd_d1 * s) / dd;
    let s_d2 = (ns_d2 - dd_d2 * s) / dd;
    let s_r = ns_r / dd;
    // t = (a f − b c)/D
    let nt_d1 = d1 * (2.0 * f) - d2 * c - r * b;
    let nt_d2 = r * a - d1 * c;
    let nt_r = d2 * a - d1 * b;
    let t_d1 = (nt_d1 - dd_d1 * t) / dd;
    let t_d2 = (nt_d2 - dd_d2 * t) / dd;
    let t_r = nt_r / dd;
    // L1, L2
    let l1_d1 = d1 / l1;
    let l2_d2 = d2 / l2;
    // q = 1 − b²/(a e)
    let q_d1 = -(d2 * (2.0 * b) / (a * e)) + d1 * (2.0 * b * b / (a * a * e));
    let q_d2 = -(d1 * (2.0 * b) / (a * e)) + d2 * (2.0 * b * b / (a * e * e));
    // ∂w = Σ (w/w_i) ψ'_i ∂x_i, written without dividing by a w_i.
    let o1 = w2 * w3 * w4 * w5 * g1 / gap;
    let o2 = w1 * w3 * w4 * w5 * g2 / gap;
    let o3 = w1 * w2 * w4 * w5 * g3 / gap;
    let o4 = w1 * w2 * w3 * w5 * g4 / gap;
    let o5 = w1 * w2 * w3 * w4 * g5;
    // x5 = q/q₀: ∂x5 = ∂q/q₀, plus (2·x5/L_min)·∂L_min where q₀ = (g/L_min)².
    let c5 = if q0_len < PARALLEL_Q0 {
        2.0 * x5 / l_min
    } else {
        0.0
    };
    let (c5_1, c5_2) = if first_shorter { (c5, 0.0) } else { (0.0, c5) };
    let x5_d1 = q_d1 / q0 + l1_d1 * c5_1;
    let x5_d2 = q_d2 / q0 + l2_d2 * c5_2;
    // x1 = s L1, x2 = (1−s) L1, x3 = t L2, x4 = (1−t) L2, x5 = q/q₀
    let w_d1 = (s_d1 * l1 + l1_d1 * s) * o1
        + (l1_d1 * (1.0 - s) - s_d1 * l1) * o2
        + t_d1 * (l2 * o3 - l2 * o4)
        + x5_d1 * o5;
    let w_d2 = s_d2 * (l1 * o1 - l1 * o2)
        + (t_d2 * l2 + l2_d2 * t) * o3
        + (l2_d2 * (1.0 - t) - t_d2 * l2) * o4
        + x5_d2 * o5;
    let w_r = s_r * (l1 * o1 - l1 * o2) + t_r * (l2 * o3 - l2 * o4);
    // d1 = p1 − p0, d2 = q1 − q0, r = p0 − q0
    (w, [w_r - w_d1, w_d1, -w_d2 - w_r, w_d2])
}

/// Rise (in gaps) below which an edge has no edge–edge pairs (module docs).
pub const RISE_MIN: f64 = 0.2;
/// Rise (in gaps) from which an edge has full edge–edge weight (module docs).
pub const RISE_FULL: f64 = 0.5;
/// Rise (in gaps) past which an edge takes part in the edge–edge broad phase at a list build;
/// an edge not taking part whose rise passes [`RISE_MIN`] later triggers a new list.
pub const RISE_ELIGIBLE: f64 = 0.1;

/// Bend `c = 1 − n₁·n₂` of an edge from the unit normals of its two faces, `flip` = the
/// second face runs through the edge in the same direction as the first (inconsistent
/// winding: its normal is reversed).
#[inline]
pub fn bend(n1: Vector, n2: Vector, flip: bool) -> f64 {
    let s = if flip { -1.0 } else { 1.0 };
    1.0 - s * n1.dot(n2)
}

/// Rise `ρ = (L/2)·√(c/2)` of an edge of length `len` and bend `c`, m.
#[inline]
pub fn rise(c: f64, len: f64) -> f64 {
    0.5 * len * (0.5 * c.max(0.0)).sqrt()
}

/// Bend weight `ψ((ρ/g − 0.2)/0.3)` and its derivative with respect to `ρ`.
#[inline]
fn rise_psi(rho: f64, gap: f64) -> (f64, f64) {
    let span = RISE_FULL - RISE_MIN;
    let (w, g) = psi((rho / gap - RISE_MIN) / span);
    (w, g / (span * gap))
}

/// Bend weight of an edge of rise `rho` (see the module docs).
#[inline]
pub fn bend_weight_of(rho: f64, gap: f64) -> f64 {
    rise_psi(rho, gap).0
}

/// Unit normal and twice the area of triangle `(a, b, c)`.
#[inline]
pub fn normal(a: Vector, b: Vector, c: Vector) -> (Vector, f64) {
    let n = (b - a).cross(c - a);
    let l = n.length();
    if l > 0.0 {
        (n / l, l)
    } else {
        (Vector::ZERO, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::distance::segment_segment;

    fn weight_of(x: &[Vector; 4], gap: f64) -> Option<f64> {
        let ss = segment_segment(x[0], x[1], x[2], x[3]);
        if ss.s <= 0.0 || ss.s >= 1.0 || ss.t <= 0.0 || ss.t >= 1.0 {
            return None;
        }
        Some(edge_pair_weight(x[0], x[1], x[2], x[3], ss.s, ss.t, gap).0)
    }

    #[test]
    fn weight_is_one_for_a_central_crossing_and_fades_at_the_ends() {
        // Unit edges and a gap of a quarter of their length: q₀ = PARALLEL_Q0.
        let gap = 0.25;
        // Perpendicular unit edges crossing at their midpoints: every factor is 1.
        let x = [
            Vector::new(-0.5, 0.0, 0.0),
            Vector::new(0.5, 0.0, 0.0),
            Vector::new(0.0, -0.5, 0.05),
            Vector::new(0.0, 0.5, 0.05),
        ];
        assert_eq!(weight_of(&x, gap), Some(1.0));
        // Crossing at s·L = gap/2 from the first edge's start: ψ(½) = ½.
        let x2 = [
            x[0] + Vector::new(0.5 - 0.5 * gap, 0.0, 0.0),
            x[1] + Vector::new(0.5 - 0.5 * gap, 0.0, 0.0),
            x[2],
            x[3],
        ];
        let w = weight_of(&x2, gap).unwrap();
        assert!((w - 0.5).abs() < 1e-12, "{w}");
        // 30° apart: q = sin²30° = ¼ > q0, weight 1; 10°: q = 0.0302, ψ(0.603). Long edges
        // (gap a tenth of their length): q₀ = (g/L)² = 0.01, so 10° has full weight and 3°
        // (q = 0.00274) fades to ψ(0.274); with a fixed 13° both would fade, and long edges
        // crossing at a few degrees would have no pair.
        let psi_of = |deg: f64, q0: f64| {
            let z = deg.to_radians().sin().powi(2) / q0;
            z * z * (3.0 - 2.0 * z)
        };
        for (gap, deg, want) in [
            (gap, 30.0f64, 1.0),
            (gap, 10.0, psi_of(10.0, PARALLEL_Q0)),
            (0.1, 10.0, 1.0),
            (0.1, 3.0, psi_of(3.0, 0.01)),
        ] {
            let (sn, cs) = deg.to_radians().sin_cos();
            let y = [
                x[0],
                x[1],
                Vector::new(-0.5 * cs, -0.5 * sn, 0.05),
                Vector::new(0.5 * cs, 0.5 * sn, 0.05),
            ];
            let w = weight_of(&y, gap).unwrap();
            assert!((w - want).abs() < 1e-12, "gap {gap}, {deg}°: {w} vs {want}");
        }
    }

    #[test]
    fn bend_weight_ramps_with_the_rise() {
        // Two faces on the edge (0,0,0)–(1,0,0), the second folded by β about it; gap 0.1:
        // rise ρ = ½ sin(β/2); weight ψ((ρ/0.1 − 0.2)/0.3): 0 up to β = 2 asin(0.04) = 4.6°,
        // 1 from β = 2 asin(0.1) = 11.5° on.
        let gap = 0.1;
        let face = |beta: f64| {
            let (sn, cs) = beta.to_radians().sin_cos();
            let t1 = [
                Vector::new(0.0, 0.0, 0.0),
                Vector::new(1.0, 0.0, 0.0),
                Vector::new(0.3, 1.0, 0.0),
            ];
            let t2 = [
                Vector::new(1.0, 0.0, 0.0),
                Vector::new(0.0, 0.0, 0.0),
                Vector::new(0.6, -cs, sn),
            ];
            (t1, t2)
        };
        let n = |t: [Vector; 3]| normal(t[0], t[1], t[2]).0;
        let w = |t1: [Vector; 3], t2: [Vector; 3]| {
            bend_weight_of(rise(bend(n(t1), n(t2), false), 1.0), gap)
        };
        for (beta, want) in [(0.0, 0.0), (4.5, 0.0), (12.0, 1.0), (90.0, 1.0)] {
            let (a, b) = face(beta);
            assert_eq!(w(a, b), want, "{beta}°");
        }
        let (a, b) = face(8.0);
        let x = (0.5 * 4f64.to_radians().sin() / gap - 0.2) / 0.3;
        assert!((w(a, b) - x * x * (3.0 - 2.0 * x)).abs() < 1e-12);
        let c = bend(n(a), n(b), false);
        assert!((c - (1.0 - 8f64.to_radians().cos())).abs() < 1e-14);
    }

    #[test]
    fn gradient_matches_finite_differences() {
        // 0.2: q₀ = PARALLEL_Q0 for most pairs; 0.05: q₀ = (g/L_min)² for all (its gradient).
        for gap in [0.2, 0.05] {
            gradient_matches_finite_differences_at(gap);
        }
    }

    /// The parallel fade of long edges (q₀ = (g/L_min)², which moves with the edge length):
    /// nearly parallel unit and 0.8 edges at 3°, gap 0.1, crossing away from their ends.
    #[test]
    fn gradient_of_the_length_dependent_parallel_fade() {
        let gap = 0.1;
        let (sn, cs) = 3f64.to_radians().sin_cos();
        let x = [
            Vector::new(-0.5, 0.0, 0.0),
            Vector::new(0.5, 0.01, 0.0),
            Vector::new(-0.4 * cs, -0.4 * sn, 0.03),
            Vector::new(0.4 * cs, 0.4 * sn, 0.03),
        ];
        let ss = segment_segment(x[0], x[1], x[2], x[3]);
        let (w, g) = edge_pair_weight(x[0], x[1], x[2], x[3], ss.s, ss.t, gap);
        assert!(w > 0.01 && w < 0.99, "in the fade: {w}");
        let h = 1e-7;
        for node in 0..4 {
            for k in 0..3 {
                let (mut xp, mut xm) = (x, x);
                xp[node][k] += h;
                xm[node][k] -= h;
                let fd = (weight_of(&xp, gap).unwrap() - weight_of(&xm, gap).unwrap()) / (2.0 * h);
                assert!(
                    (fd - g[node][k]).abs() < 1e-5 * (1.0 + fd.abs()),
                    "node {node} axis {k}: fd {fd} analytic {}",
                    g[node][k]
                );
            }
        }
    }

    fn gradient_matches_finite_differences_at(gap: f64) {
        let mut seed = 99u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut checked = 0;
        for _ in 0..400 {
            let x = [
                Vector::new(rnd(), rnd(), rnd()),
                Vector::new(rnd(), rnd(), rnd()),
                Vector::new(rnd(), rnd(), rnd()),
                Vector::new(rnd(), rnd(), rnd()),
            ];
            let ss = segment_segment(x[0], x[1], x[2], x[3]);
            if ss.s <= 0.01 || ss.s >= 0.99 || ss.t <= 0.01 || ss.t >= 0.99 {
                continue;
            }
            let (w, g) = edge_pair_weight(x[0], x[1], x[2], x[3], ss.s, ss.t, gap);
            if w == 0.0 || w == 1.0 {
                continue;
            }
            let h = 1e-7;
            for node in 0..4 {
                for k in 0..3 {
                    let mut xp = x;
                    let mut xm = x;
                    xp[node][k] += h;
                    xm[node][k] -= h;
                    let (Some(wp), Some(wm)) = (weight_of(&xp, gap), weight_of(&xm, gap)) else {
                        continue;
                    };
                    let fd = (wp - wm) / (2.0 * h);
                    assert!(
                        (fd - g[node][k]).abs() < 1e-5 * (1.0 + fd.abs()),
                        "node {node} axis {k}: fd {fd} analytic {}",
                        g[node][k]
                    );
                }
            }
            checked += 1;
        }
        assert!(checked > 20, "{checked}");
    }
}
