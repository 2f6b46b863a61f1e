//! The enclosed volume counted once (PHYSICS.md §9, `measure::overclosed`) against analytic
//! volumes: overlapping closed boxes (union, overlap and inclusion–exclusion volumes), a box
//! turned inside out poking through another (the inverted volume), closed surfaces that do not
//! pass through themselves (correction exactly zero), an open surface (flagged), and the same bits
//! for one and two threads.

use cleft_core::State;
use cleft_core::balloon::{BalloonOptions, balloon_model};
use cleft_core::geometry::{Design, Resolution, build_hull, build_sector};
use cleft_core::measure::enclosed_volume;
use cleft_core::measure::overclosed::{
    CountedOnce, counted_once_of_triangles, counted_once_volume, default_spacing,
};

type V3 = [f64; 3];

/// A generic rotation (unit quaternion from round numbers), so that no box face is vertical or
/// aligned with the grid.
fn rotate(p: V3) -> V3 {
    let q = [0.9_f64, 0.3, -0.2, 0.25];
    let n = q.iter().map(|c| c * c).sum::<f64>().sqrt();
    let [w, x, y, z] = [q[0] / n, q[1] / n, q[2] / n, q[3] / n];
    let m = [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ];
    [0, 1, 2].map(|r| m[r][0] * p[0] + m[r][1] * p[1] + m[r][2] * p[2])
}

/// The surface of the box `[lo, lo + size]`, each face split into `k × k` squares of two
/// triangles sharing vertices (so lines meet many shared edges), oriented outward, rotated.
fn box_surface(lo: V3, size: V3, k: usize) -> Vec<[V3; 3]> {
    let mut tris = Vec::new();
    // each face: the fixed axis, its side (0 = low, 1 = high), and the two in-plane axes ordered
    // so that u × v points outward on the high side
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for side in 0..2 {
            let at = |a: usize, b: usize| {
                let mut p = lo;
                p[axis] += side as f64 * size[axis];
                p[u] += size[u] * a as f64 / k as f64;
                p[v] += size[v] * b as f64 / k as f64;
                rotate(p)
            };
            for a in 0..k {
                for b in 0..k {
                    let (p00, p10, p11, p01) =
                        (at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1));
                    if side == 1 {
                        tris.push([p00, p10, p11]);
                        tris.push([p00, p11, p01]);
                    } else {
                        tris.push([p00, p11, p10]);
                        tris.push([p00, p01, p11]);
                    }
                }
            }
        }
    }
    tris
}

fn flipped(tris: Vec<[V3; 3]>) -> Vec<[V3; 3]> {
    tris.into_iter().map(|[a, b, c]| [a, c, b]).collect()
}

fn volume(size: V3) -> f64 {
    size[0] * size[1] * size[2]
}

fn area(size: V3) -> f64 {
    2.0 * (size[0] * size[1] + size[1] * size[2] + size[2] * size[0])
}

/// Intersection of two boxes `(lo, size)`, `None` if empty.
fn meet(a: (V3, V3), b: (V3, V3)) -> Option<(V3, V3)> {
    let mut lo = [0.0; 3];
    let mut size = [0.0; 3];
    for d in 0..3 {
        lo[d] = a.0[d].max(b.0[d]);
        let hi = (a.0[d] + a.1[d]).min(b.0[d] + b.1[d]);
        if hi <= lo[d] {
            return None;
        }
        size[d] = hi - lo[d];
    }
    Some((lo, size))
}

/// Sampling error bound of the module documentation: `h` times the area bounding the region
/// (a box's whole surface bounds its vertical sides).
fn bound(c: &CountedOnce, region_area: f64) -> f64 {
    c.spacing_m * region_area
}

const A: (V3, V3) = ([0.0, 0.0, 0.0], [1.0, 1.0, 1.0]);
const B: (V3, V3) = ([0.6, 0.5, 0.4], [0.8, 0.8, 0.8]);

fn two_boxes() -> Vec<[V3; 3]> {
    let mut t = box_surface(A.0, A.1, 4);
    t.extend(box_surface(B.0, B.1, 3));
    t
}

#[test]
fn overclosed_two_overlapping_boxes_count_their_overlap_once() {
    let (va, vb) = (volume(A.1), volume(B.1));
    let m = meet(A, B).unwrap();
    let overlap = volume(m.1); // 0.4 · 0.5 · 0.6 = 0.12
    assert!((overlap - 0.12).abs() < 1e-12);
    let tris = two_boxes();
    let c = counted_once_of_triangles(&tris, default_spacing(&tris));
    assert_eq!(c.open_columns, 0);
    assert!((c.divergence_m3 - (va + vb)).abs() < 1e-12, "{c:?}");
    let tol = bound(&c, area(m.1));
    assert!(
        (c.overclosed_m3 - overlap).abs() < tol,
        "{c:?} vs {overlap} ± {tol}"
    );
    assert_eq!(c.inverted_m3, 0.0);
    let union = va + vb - overlap;
    assert!((c.once_m3 - union).abs() < tol, "{c:?} vs {union}");
    assert_eq!(c.once_m3, c.divergence_m3 - c.overclosed_m3);
    // the grid estimate of the whole volume is within the bound for both boxes' surfaces
    let tol_all = bound(&c, area(A.1) + area(B.1));
    assert!((c.sampled_m3 - (va + vb)).abs() < tol_all, "{c:?}");
    // a grid twice finer: within its own (twice smaller) bound
    let f = counted_once_of_triangles(&tris, c.spacing_m / 2.0);
    assert!(
        (f.overclosed_m3 - overlap).abs() < bound(&f, area(m.1)),
        "{f:?}"
    );
    assert_eq!(f.divergence_m3, c.divergence_m3);
}

#[test]
fn overclosed_region_inside_three_boxes_counts_twice_extra() {
    // three boxes with a common region (w = 3 there): O = Σ|Aᵢ| − |∪Aᵢ|, the union by
    // inclusion–exclusion
    let c3: (V3, V3) = ([0.3, 0.7, 0.2], [0.9, 0.6, 1.0]);
    let boxes = [A, B, c3];
    let mut tris = Vec::new();
    for (k, b) in boxes.iter().enumerate() {
        tris.extend(box_surface(b.0, b.1, 2 + k));
    }
    let sum: f64 = boxes.iter().map(|b| volume(b.1)).sum();
    let ab = meet(A, B).unwrap();
    let ac = meet(A, c3).unwrap();
    let bc = meet(B, c3).unwrap();
    let abc = meet(ab, c3).expect("a common region");
    let union = sum - volume(ab.1) - volume(ac.1) - volume(bc.1) + volume(abc.1);
    let c = counted_once_of_triangles(&tris, default_spacing(&tris));
    let tol = bound(&c, area(ab.1) + area(ac.1) + area(bc.1));
    assert_eq!(c.open_columns, 0);
    assert!((c.divergence_m3 - sum).abs() < 1e-12);
    assert!((c.overclosed_m3 - (sum - union)).abs() < tol, "{c:?}");
    assert!((c.once_m3 - union).abs() < tol, "{c:?} vs {union}");
    // the triple region is counted with weight 2: a count of 1 per overlap would miss |A∩B∩C|
    assert!(volume(abc.1) > 3.0 * tol);
}

#[test]
fn overclosed_inside_out_box_poking_through_a_wall_is_the_inverted_volume() {
    // B turned inside out (a dent of outside space) reaching beyond A: w = 0 in A∩B, −1 in B∖A.
    // The divergence theorem gives |A| − |B|; counted once, only A∖B is inside.
    let mut tris = box_surface(A.0, A.1, 4);
    tris.extend(flipped(box_surface(B.0, B.1, 3)));
    let (va, vb) = (volume(A.1), volume(B.1));
    let m = meet(A, B).unwrap();
    let c = counted_once_of_triangles(&tris, default_spacing(&tris));
    let tol = bound(&c, area(B.1));
    assert_eq!(c.open_columns, 0);
    assert!((c.divergence_m3 - (va - vb)).abs() < 1e-12);
    assert_eq!(c.overclosed_m3, 0.0);
    assert!((c.inverted_m3 - (vb - volume(m.1))).abs() < tol, "{c:?}");
    assert!((c.once_m3 - (va - volume(m.1))).abs() < tol, "{c:?}");
}

/// An icosahedron subdivided `n` times, projected to the sphere of radius `r` about `c`.
fn sphere(c: V3, r: f64, n: usize) -> Vec<[V3; 3]> {
    let g = (1.0 + 5f64.sqrt()) / 2.0;
    let v: Vec<V3> = [
        [-1.0, g, 0.0],
        [1.0, g, 0.0],
        [-1.0, -g, 0.0],
        [1.0, -g, 0.0],
        [0.0, -1.0, g],
        [0.0, 1.0, g],
        [0.0, -1.0, -g],
        [0.0, 1.0, -g],
        [g, 0.0, -1.0],
        [g, 0.0, 1.0],
        [-g, 0.0, -1.0],
        [-g, 0.0, 1.0],
    ]
    .to_vec();
    let f: [[usize; 3]; 20] = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let unit = |p: V3| {
        let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        [p[0] / l, p[1] / l, p[2] / l]
    };
    let mut tris: Vec<[V3; 3]> = f.iter().map(|t| t.map(|i| unit(v[i]))).collect();
    for _ in 0..n {
        let mid = |a: V3, b: V3| {
            unit([
                (a[0] + b[0]) / 2.0,
                (a[1] + b[1]) / 2.0,
                (a[2] + b[2]) / 2.0,
            ])
        };
        tris = tris
            .iter()
            .flat_map(|&[a, b, c]| {
                let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
                [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]
            })
            .collect();
    }
    let place = |p: V3| [c[0] + r * p[0], c[1] + r * p[1], c[2] + r * p[2]];
    tris.iter().map(|t| t.map(place)).collect()
}

#[test]
fn overclosed_volume_of_a_sphere_without_overlap_is_exactly_the_divergence_volume() {
    let r = 1.3;
    let tris = sphere([0.2, -0.1, 0.4], r, 4);
    // outward orientation check: the polyhedral volume is positive and near 4/3 π r³
    let c = counted_once_of_triangles(&tris, default_spacing(&tris));
    let exact = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    assert!(c.divergence_m3 > 0.99 * exact && c.divergence_m3 < exact);
    assert_eq!(c.open_columns, 0);
    assert_eq!(c.overclosed_m3, 0.0);
    assert_eq!(c.inverted_m3, 0.0);
    assert_eq!(c.once_m3, c.divergence_m3);
    // the lines did cross the sphere: their sum is the volume to the sampling bound
    let sphere_area = 4.0 * std::f64::consts::PI * r * r;
    assert!(
        (c.sampled_m3 - c.divergence_m3).abs() < bound(&c, sphere_area),
        "{c:?}"
    );
    assert!(c.columns > 700_000, "{c:?}");
}

fn test48() -> Design {
    Design::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/designs/test-48.toml"
    ))
    .unwrap()
}

#[test]
fn overclosed_volume_of_the_symmetric_48_lobe_hull_is_exactly_its_divergence_volume() {
    let d = test48();
    let mesh = build_hull(&d, Resolution::new(16, 2).unwrap());
    let b = balloon_model(&d, mesh, BalloonOptions::default()).unwrap();
    let state = State::new(&b.model);
    let c = counted_once_volume(&b, &state).expect("a full hull");
    let v = enclosed_volume(&b, &state);
    assert_eq!(c.divergence_m3, v);
    assert_eq!(c.open_columns, 0);
    assert_eq!(c.overclosed_m3, 0.0);
    assert_eq!(c.inverted_m3, 0.0);
    assert_eq!(c.once_m3, v);
    // the lobed hull is about 2R across: h ≈ R/500 and the lines sample the volume
    let r = d.curve.radius;
    assert!(
        (c.spacing_m / (r / 500.0) - 1.0).abs() < 0.05,
        "{c:?}, R = {r}"
    );
    assert!(((c.sampled_m3 - v) / v).abs() < 1e-3, "{c:?}");
}

#[test]
fn overclosed_volume_of_a_sector_is_none_and_an_open_surface_is_flagged() {
    let d = test48();
    let sm = build_sector(&d, Resolution::new(8, 2).unwrap());
    let b = balloon_model(&d, sm.sector, BalloonOptions::default()).unwrap();
    assert!(counted_once_volume(&b, &State::new(&b.model)).is_none());
    // a box without its top face: every line through the missing face ends at w = 1
    let tris: Vec<[V3; 3]> = box_surface(A.0, A.1, 2)
        .into_iter()
        .enumerate()
        .filter(|(k, _)| !(8..16).contains(k)) // the faces of axis 0 are 0..16, high side 8..16
        .map(|(_, t)| t)
        .collect();
    let c = counted_once_of_triangles(&tris, default_spacing(&tris));
    assert!(c.open_columns > 1000, "{c:?}");
}

#[test]
fn overclosed_volume_has_the_same_bits_on_one_and_two_threads() {
    let tris = two_boxes();
    let h = default_spacing(&tris);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| counted_once_of_triangles(&tris, h))
    };
    let (one, two) = (run(1), run(2));
    assert!(one.overclosed_m3 > 0.1);
    assert_eq!(one.overclosed_m3.to_bits(), two.overclosed_m3.to_bits());
    assert_eq!(one.once_m3.to_bits(), two.once_m3.to_bits());
    assert_eq!(one.sampled_m3.to_bits(), two.sampled_m3.to_bits());
    assert_eq!(one, two);
}

/// The clefting-test summary carries the counted-once figures of its final state: the 48-lobe
/// flat-facet balloon (coarse, contact off) deploys without the film crossing itself, so nothing
/// is overclosed or inverted and the counted-once volume is `V_cleft` to the bit; the keys are in
/// the serialised summary (the CLI's `--json`).
#[test]
fn overclosed_figures_of_the_clefting_test_summary() {
    use cleft_core::cleft_test::{CleftTestConfig, cleft_test};
    let d = test48();
    let mut cfg = CleftTestConfig::for_design(&d, Resolution::new(8, 2).unwrap());
    cfg.contact = false;
    let t = cleft_test(&d, &cfg, &mut cleft_core::NoObserver).unwrap();
    let s = &t.summary;
    assert!(s.converged);
    assert_eq!(
        s.intersections, 0,
        "the flat facet does not fold through itself"
    );
    assert_eq!(s.overclosed_m3, 0.0);
    assert_eq!(s.inverted_m3, 0.0);
    assert_eq!(s.v_cleft_once_m3, s.v_cleft_m3);
    let j = serde_json::to_value(s).unwrap();
    for key in ["V_cleft_once_m3", "overclosed_m3", "inverted_m3"] {
        assert!(j[key].is_number(), "{key}: {}", j[key]);
    }
    assert_eq!(j["V_cleft_once_m3"], j["V_cleft_m3"]);
}

/// Cost at full size (not a CI test; run with
/// `cargo test --release -p cleft-core --test overclosed_volume -- --ignored --nocapture`):
/// the nasa-b1 thesis hull (54 400 film triangles), wall time printed, nothing timed asserted.
#[test]
#[ignore = "full-size timing, release build"]
fn overclosed_volume_cost_on_the_nasa_b1_thesis_hull() {
    let d = Design::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/designs/nasa-b1.toml"
    ))
    .unwrap();
    let mesh = build_hull(&d, Resolution::THESIS);
    let b = balloon_model(&d, mesh, BalloonOptions::default()).unwrap();
    let state = State::new(&b.model);
    let mut best = f64::INFINITY;
    let mut c = None;
    for _ in 0..5 {
        let t0 = std::time::Instant::now();
        c = counted_once_volume(&b, &state);
        best = best.min(t0.elapsed().as_secs_f64());
    }
    let c = c.unwrap();
    assert_eq!(c.once_m3, c.divergence_m3);
    eprintln!(
        "nasa-b1 thesis: {} film triangles, {} lines, h = {:.4} m: best of 5 {:.3} s on {} threads; {c:?}",
        b.mesh.triangles.len(),
        c.columns,
        c.spacing_m,
        best,
        rayon::current_num_threads()
    );
}
