//! The exact intersection check finds exactly the planted crossings, and nothing on
//! separated meshes.

mod common;
use cleft_contact::{count_intersections, intersections, triangles_intersect};
use common::{P, Rng, grid, merge};
use proptest::prelude::*;

/// `n` random triangles, each inside its own cell of a lattice of pitch 1 (boxes of size 0.4):
/// no two intersect.
fn soup(n: usize, rng: &mut Rng) -> (Vec<P>, Vec<[u32; 3]>) {
    let m = (n as f64).sqrt().ceil() as usize;
    let mut pos = Vec::new();
    let mut tris = Vec::new();
    for k in 0..n {
        let o = [(k % m) as f64, (k / m) as f64, 0.0];
        for _ in 0..3 {
            pos.push([
                o[0] + rng.uniform(0.0, 0.4),
                o[1] + rng.uniform(0.0, 0.4),
                rng.uniform(0.0, 0.4),
            ]);
        }
        tris.push([3 * k as u32, 3 * k as u32 + 1, 3 * k as u32 + 2]);
    }
    (pos, tris)
}

fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: P, b: P) -> P {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn norm(a: P) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}
fn axpy(x: P, s: f64, d: P) -> P {
    [x[0] + s * d[0], x[1] + s * d[1], x[2] + s * d[2]]
}

/// Moves triangle `j` so that it pierces triangle `i` near its incentre: one vertex `h`
/// above the plane, two below, offset in-plane by a quarter of the inradius, so both of its
/// rising edges cross the plane inside `i`.
fn plant(pos: &mut [P], tris: &[[u32; 3]], i: usize, j: usize, h: f64) {
    let [a, b, c] = tris[i].map(|n| pos[n as usize]);
    let (la, lb, lc) = (norm(sub(b, c)), norm(sub(c, a)), norm(sub(a, b)));
    let per = la + lb + lc;
    let inc = [
        (la * a[0] + lb * b[0] + lc * c[0]) / per,
        (la * a[1] + lb * b[1] + lc * c[1]) / per,
        (la * a[2] + lb * b[2] + lc * c[2]) / per,
    ];
    let nn = cross(sub(b, a), sub(c, a));
    let area2 = norm(nn);
    let n = nn.map(|x| x / area2);
    let inradius = area2 / per;
    let t = sub(a, inc).map(|x| x / norm(sub(a, inc)));
    let e = 0.5 * inradius;
    let [p, q, r] = tris[j].map(|n| n as usize);
    pos[p] = axpy(inc, h, n);
    pos[q] = axpy(axpy(inc, -h, n), e, t);
    pos[r] = axpy(axpy(inc, -h, n), -e, t);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn finds_exactly_the_planted_pairs(seed in any::<u64>(), n in 4usize..120, frac in 0.0f64..0.5) {
        let mut rng = Rng(seed);
        let (mut pos, tris) = soup(n, &mut rng);
        prop_assert_eq!(count_intersections(&pos, &tris), 0);
        // Disjoint pairs from a random permutation.
        let mut perm: Vec<usize> = (0..n).collect();
        for k in (1..n).rev() {
            perm.swap(k, rng.below(k + 1));
        }
        let pairs = ((n / 2) as f64 * frac) as usize;
        let mut expected = Vec::new();
        for k in 0..pairs {
            let (i, j) = (perm[2 * k], perm[2 * k + 1]);
            plant(&mut pos, &tris, i, j, rng.uniform(0.01, 0.25));
            expected.push((i.min(j) as u32, i.max(j) as u32));
        }
        expected.sort();
        let found = intersections(&pos, &tris);
        prop_assert_eq!(found, expected);
    }

    #[test]
    fn flat_and_parallel_sheets_do_not_intersect(seed in any::<u64>(), nx in 2usize..20, ny in 2usize..20) {
        // A jittered flat grid (every pair coplanar: the 2-D path) and a second sheet slightly
        // above it: no intersecting pair.
        let mut rng = Rng(seed);
        let mut mesh = grid(nx, ny, 1.0, |u, v| [u, v, 0.0]);
        for p in mesh.0.iter_mut() {
            p[0] += rng.uniform(-0.2, 0.2);
            p[1] += rng.uniform(-0.2, 0.2);
        }
        let top = grid(nx, ny, 1.0, |u, v| [u + 0.3, v + 0.4, 1e-6]);
        let flat = mesh.clone();
        prop_assert_eq!(count_intersections(&flat.0, &flat.1), 0);
        merge(&mut mesh, top);
        prop_assert_eq!(count_intersections(&mesh.0, &mesh.1), 0);
        // Dropping one node of the top sheet through the bottom sheet creates crossings.
        let k = flat.0.len() + (ny / 2) * (nx + 1) + nx / 2;
        mesh.0[k][2] = -0.5;
        let found = intersections(&mesh.0, &mesh.1);
        prop_assert!(!found.is_empty());
        // Every reported pair really intersects and shares no node.
        for (i, j) in found {
            let (ti, tj) = (mesh.1[i as usize], mesh.1[j as usize]);
            prop_assert!(!ti.iter().any(|x| tj.contains(x)));
            prop_assert!(triangles_intersect(ti.map(|n| mesh.0[n as usize]), tj.map(|n| mesh.0[n as usize])));
        }
    }
}
