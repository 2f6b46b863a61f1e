//! The BVH + Verlet-list candidate set equals a brute-force O(n²) search on random meshes, and
//! the force-carrying pairs equal a brute-force application of the feature-ownership rule.

mod common;
use cleft_contact::distance::{point_triangle, segment_segment};
use cleft_contact::edge_weight::{
    RISE_ELIGIBLE, bend, bend_weight_of, edge_pair_weight, normal, rise,
};
use cleft_contact::{ContactOptions, SelfContact, Stiffness};
use common::{P, Rng, grid, merge};
use parry3d_f64::math::Vector;
use proptest::prelude::*;

fn v(p: P) -> Vector {
    Vector::from_array(p)
}

/// Brute force over all vertex–triangle and edge–edge pairs sharing no node: those closer
/// than `r`.
fn brute(pos: &[P], tris: &[[u32; 3]], r: f64) -> cleft_contact::CandidatePairs {
    let mut vt = Vec::new();
    for (i, p) in pos.iter().enumerate() {
        for (t, tri) in tris.iter().enumerate() {
            if tri.contains(&(i as u32)) {
                continue;
            }
            let pt = point_triangle(
                v(*p),
                v(pos[tri[0] as usize]),
                v(pos[tri[1] as usize]),
                v(pos[tri[2] as usize]),
            );
            if (v(*p) - pt.closest).length() < r {
                vt.push((i as u32, t as u32));
            }
        }
    }
    let mut edges: Vec<[u32; 2]> = tris
        .iter()
        .flat_map(|t| [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]])
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect();
    edges.sort();
    edges.dedup();
    let mut ee = Vec::new();
    for (i, e) in edges.iter().enumerate() {
        for f in &edges[i + 1..] {
            if e.iter().any(|x| f.contains(x)) {
                continue;
            }
            let s = segment_segment(
                v(pos[e[0] as usize]),
                v(pos[e[1] as usize]),
                v(pos[f[0] as usize]),
                v(pos[f[1] as usize]),
            );
            if (s.p - s.q).length() < r {
                ee.push((*e, *f));
            }
        }
    }
    (vt, ee)
}

/// Force-carrying pairs by brute force over the whole mesh: (vertex–feature owners,
/// edge–edge pairs). A vertex owns one pair per triangle whose face region holds it within
/// the gap; one per edge (node) within the gap that is the closest feature of every triangle
/// containing it (triangles through the vertex itself excluded). Edge–edge: interior closest points on both
/// edges, within the gap, non-zero weight (end/parallel fade times both bend weights).
/// `bend_passes`: the positions of every bend pass so far (`ContactStats::bends_refreshed`;
/// the weights are frozen between passes and monotone within the step, so each edge's is the
/// largest its geometry gave at those passes).
fn brute_active(pos: &[P], bend_passes: &[Vec<P>], tris: &[[u32; 3]], gap: f64) -> (usize, usize) {
    #[derive(PartialEq)]
    enum F {
        Face,
        Edge([u32; 2]),
        Node(u32),
    }
    let mut vt = 0;
    for (i, p) in pos.iter().enumerate() {
        let mut found: Vec<(F, f64, usize)> = Vec::new();
        for (t, tri) in tris.iter().enumerate() {
            if tri.contains(&(i as u32)) {
                continue;
            }
            let pt = point_triangle(
                v(*p),
                v(pos[tri[0] as usize]),
                v(pos[tri[1] as usize]),
                v(pos[tri[2] as usize]),
            );
            let d = (v(*p) - pt.closest).length();
            let nz: Vec<usize> = (0..3).filter(|&k| pt.bary[k] != 0.0).collect();
            let f = if pt.in_face {
                F::Face
            } else if nz.len() == 1 {
                F::Node(tri[nz[0]])
            } else {
                let (a, b) = (tri[nz[0]], tri[nz[1]]);
                F::Edge([a.min(b), a.max(b)])
            };
            found.push((f, d, t));
        }
        let mut owned: Vec<&F> = Vec::new();
        for (f, d, _) in &found {
            if *d >= gap {
                continue;
            }
            // Owned only if every triangle containing the feature reports that feature.
            let dominated = match f {
                F::Face => false,
                F::Edge(e) => found.iter().any(|(g, _, t)| {
                    g != f && tris[*t].contains(&e[0]) && tris[*t].contains(&e[1])
                }),
                F::Node(n) => found.iter().any(|(g, _, t)| g != f && tris[*t].contains(n)),
            };
            if dominated {
                continue;
            }
            if *f == F::Face || !owned.contains(&f) {
                vt += 1;
                owned.push(f);
            }
        }
    }
    // Bend weight of an edge from its faces (brute search), 1 on a free edge, the largest over
    // the passes.
    let bend = |e: [u32; 2]| {
        bend_passes
            .iter()
            .map(|bp| {
                let r = rise_of(bp, tris, e);
                if r.is_infinite() {
                    1.0
                } else {
                    bend_weight_of(r, gap)
                }
            })
            .fold(0.0, f64::max)
    };
    let (_, ee_near) = brute(pos, tris, gap);
    let ee = ee_near
        .iter()
        .filter(|(e, f)| {
            let x = [e[0], e[1], f[0], f[1]].map(|i| v(pos[i as usize]));
            let s = segment_segment(x[0], x[1], x[2], x[3]);
            s.s > 0.0
                && s.s < 1.0
                && s.t > 0.0
                && s.t < 1.0
                && edge_pair_weight(x[0], x[1], x[2], x[3], s.s, s.t, gap).0 * bend(*e) * bend(*f)
                    > 0.0
        })
        .count();
    (vt, ee)
}

/// Faces of edge `e` (brute search): their unit normals and whether they run through the edge
/// in the same direction (inconsistent winding).
fn faces_of(pos: &[P], tris: &[[u32; 3]], e: [u32; 2]) -> Option<(Vector, Vector, bool)> {
    let faces: Vec<&[u32; 3]> = tris
        .iter()
        .filter(|t| t.contains(&e[0]) && t.contains(&e[1]))
        .collect();
    if faces.len() < 2 {
        return None;
    }
    let n = |t: &[u32; 3]| {
        normal(
            v(pos[t[0] as usize]),
            v(pos[t[1] as usize]),
            v(pos[t[2] as usize]),
        )
        .0
    };
    let forward = |t: &[u32; 3]| (0..3).any(|k| t[k] == e[0] && t[(k + 1) % 3] == e[1]);
    Some((
        n(faces[0]),
        n(faces[1]),
        forward(faces[0]) == forward(faces[1]),
    ))
}

/// Rise of edge `e` (∞ for a free edge).
fn rise_of(pos: &[P], tris: &[[u32; 3]], e: [u32; 2]) -> f64 {
    let len = (v(pos[e[1] as usize]) - v(pos[e[0] as usize])).length();
    faces_of(pos, tris, e).map_or(f64::INFINITY, |(n1, n2, flip)| {
        rise(bend(n1, n2, flip), len)
    })
}

fn eligible(pos: &[P], tris: &[[u32; 3]], e: [u32; 2], gap: f64) -> bool {
    rise_of(pos, tris, e) > RISE_ELIGIBLE * gap
}

/// A random crumpled mesh: a 5×5 sheet and a second 4×4 sheet, both with large random
/// displacements, so the pairs come in every configuration (face, edge, corner, skew).
fn random_mesh(seed: u64, gap: f64) -> (Vec<P>, Vec<[u32; 3]>) {
    let mut rng = Rng(seed);
    let mut a = grid(5, 5, 0.1, |u, v| [u, v, 0.0]);
    let b = grid(4, 4, 0.1, |u, v| [u + 0.05, v + 0.05, 0.5 * gap]);
    merge(&mut a, b);
    for p in a.0.iter_mut() {
        for x in p.iter_mut() {
            *x += rng.uniform(-3.0, 3.0) * gap;
        }
    }
    a
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn bvh_candidates_equal_brute_force(seed in any::<u64>(), moves in 1usize..6) {
        let gap = 0.02;
        let (mut pos, tris) = random_mesh(seed, gap);
        let opts = ContactOptions { stiffness: Stiffness::Constant(1e3), ..ContactOptions::default() };
        let mut c = SelfContact::new(pos.len(), &tris, gap, opts).unwrap();
        let mut f = vec![[0.0; 3]; pos.len()];
        let mut rng = Rng(seed ^ 0xABCD);
        let mut bend_passes: Vec<Vec<P>> = Vec::new();
        for step in 0..moves {
            let s = c.compute(&pos, &mut f).unwrap();
            if s.bends_refreshed {
                bend_passes.push(pos.clone());
            }
            prop_assert!(step > 0 || s.bends_refreshed, "a first bend pass");
            let last_pass = bend_passes.last().expect("the first evaluation is a bend pass");
            if s.list_rebuilt {
                // Right after a broad phase the list is exactly the pairs within r (with the
                // margin of this list: it adapts to the motion).
                let r = gap + 2.0 * c.margin();
                let (bvt, bee_all) = brute(&pos, &tris, r);
                // Edge–edge candidates: at least every pair of edges with a rise past
                // RISE_ELIGIBLE·gap (or free); edges that became bent between earlier builds
                // stay eligible, so the list may hold more pairs, all of them within r.
                let bee: Vec<_> = bee_all
                    .iter()
                    .copied()
                    .filter(|(e, f)| {
                        eligible(last_pass, &tris, *e, gap) && eligible(last_pass, &tris, *f, gap)
                    })
                    .collect();
                let (cvt, cee) = c.candidates();
                prop_assert_eq!(&cvt, &bvt, "step {}", step);
                for p in &bee {
                    prop_assert!(cee.contains(p), "missing {:?} at step {}", p, step);
                }
                for p in &cee {
                    prop_assert!(bee_all.contains(p), "extra {:?} at step {}", p, step);
                }
            }
            // At every step the force-carrying pairs are exactly the owned pairs within the gap.
            let (gvt, gee) = brute_active(&pos, &bend_passes, &tris, gap);
            prop_assert_eq!(s.vertex_triangle_pairs, gvt, "step {}", step);
            prop_assert_eq!(s.edge_edge_pairs, gee, "step {}", step);
            // Random motion: sometimes within the margin (list kept), sometimes beyond.
            let amp = rng.uniform(0.0, 1.0) * c.margin();
            for p in pos.iter_mut() {
                for x in p.iter_mut() {
                    *x += rng.uniform(-amp, amp) / 3f64.sqrt();
                }
            }
        }
    }
}
