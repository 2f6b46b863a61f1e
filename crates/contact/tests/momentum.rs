//! The pair forces conserve linear and angular momentum, are the exact gradient of the
//! reported energy, and are bit-identical for any thread count.

mod common;
use cleft_contact::{ContactOptions, SelfContact, Stiffness};
use common::*;

/// Two 6×6 sheets 0.8·gap apart with random jitter: many vertex–triangle and edge–edge pairs.
fn two_sheets(seed: u64, gap: f64) -> (Vec<P>, Vec<[u32; 3]>) {
    let h = 0.1;
    let mut rng = Rng(seed);
    let mut a = grid(6, 6, h, |u, v| [u, v, 0.0]);
    let b = grid(6, 6, h, |u, v| [u + 0.031, v + 0.017, 0.8 * gap]);
    merge(&mut a, b);
    for p in a.0.iter_mut() {
        for x in p.iter_mut() {
            *x += rng.uniform(-0.25, 0.25) * gap;
        }
    }
    a
}

/// Crumpled sheets: two 8×8 sheets of 0.05 cells 0.5·gap apart with jitter ±gap (bends of
/// 10–30°): vertex–triangle pairs and edge–edge pairs with partial bend weights.
fn crumpled(seed: u64, gap: f64) -> (Vec<P>, Vec<[u32; 3]>) {
    let mut rng = Rng(seed);
    let mut mesh = grid(8, 8, 0.05, |u, v| [u, v, 0.0]);
    merge(
        &mut mesh,
        grid(8, 8, 0.05, |u, v| [u + 0.013, v + 0.029, 0.5 * gap]),
    );
    for p in mesh.0.iter_mut() {
        for x in p.iter_mut() {
            *x += rng.uniform(-1.0, 1.0) * gap;
        }
    }
    mesh
}

fn constant(k: f64) -> ContactOptions {
    ContactOptions {
        stiffness: Stiffness::Constant(k),
        ..ContactOptions::default()
    }
}

/// One triangle at z = 0 (legs of length 1) and a separate small triangle whose lowest
/// vertex (node 3) is `z` above the interior point (0.25, 0.25), the upper triangle rising
/// steeply so that no edge comes within a gap of 0.01: a single vertex–triangle pair.
fn single_pair(z: f64) -> (Vec<P>, [[u32; 3]; 2]) {
    let pos = vec![
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.25, 0.25, z],
        [0.25, 0.35, 0.5],
        [0.35, 0.25, 0.5],
    ];
    (pos, [[0, 1, 2], [3, 4, 5]])
}

#[test]
fn forces_conserve_linear_and_angular_momentum() {
    let gap = 0.01;
    for seed in 0..5 {
        let (pos, tris) = if seed % 2 == 0 {
            two_sheets(seed, gap)
        } else {
            crumpled(seed, gap)
        };
        let mut c = SelfContact::new(pos.len(), &tris, gap, constant(1e4)).unwrap();
        let mut f = vec![[0.0; 3]; pos.len()];
        let s = c.compute(&pos, &mut f).unwrap();
        // Flat sheets: vertex–face pairs only (edge–edge needs bent edges); crumpled: both.
        assert!(
            s.vertex_triangle_pairs > 20 && (seed % 2 == 0 || s.edge_edge_pairs > 3),
            "{s:?}"
        );
        let (mut lin, mut ang, mut scale) = ([0.0f64; 3], [0.0f64; 3], 0.0f64);
        for (x, f) in pos.iter().zip(&f) {
            for k in 0..3 {
                lin[k] += f[k];
            }
            ang[0] += x[1] * f[2] - x[2] * f[1];
            ang[1] += x[2] * f[0] - x[0] * f[2];
            ang[2] += x[0] * f[1] - x[1] * f[0];
            scale = scale.max(f.iter().map(|v| v.abs()).fold(0.0, f64::max));
        }
        // Each pair's forces sum to zero (Σ b = 1) and act along p − c: the residuals are
        // round-off of the size of ε·|f|·(number of pairs).
        for k in 0..3 {
            assert!(
                lin[k].abs() < 1e-12 * scale * s.active_pairs() as f64,
                "linear {lin:?} (max |f| {scale})"
            );
            assert!(
                ang[k].abs() < 1e-12 * scale * s.active_pairs() as f64,
                "angular {ang:?}"
            );
        }
        // The upper sheet (second half of the nodes) is pushed up in total.
        let up: f64 = f[pos.len() / 2..].iter().map(|f| f[2]).sum();
        assert!(up > 0.0);
    }
}

#[test]
fn forces_are_minus_the_energy_gradient() {
    let gap = 0.01;
    let (pos, tris) = two_sheets(7, gap);
    check_gradient(&pos, &tris, gap, 40);
}

/// Crumpled sheets (jitter ±gap on 0.05 cells: bends of 10–30°, edge–edge pairs with partial
/// bend weights): the force still is the exact gradient, bend-weight terms included.
#[test]
fn forces_are_minus_the_energy_gradient_on_crumpled_sheets() {
    let gap = 0.01;
    let (pos, tris) = crumpled(5, gap);
    let mut c = SelfContact::new(pos.len(), &tris, gap, constant(1e4)).unwrap();
    let mut f = vec![[0.0; 3]; pos.len()];
    let s = c.compute(&pos, &mut f).unwrap();
    assert!(s.edge_edge_pairs > 5, "{s:?}");
    check_gradient(&pos, &tris, gap, 200);
}

fn check_gradient(pos: &[P], tris: &[[u32; 3]], gap: f64, samples: usize) {
    let pos = pos.to_vec();
    let mut c = SelfContact::new(pos.len(), tris, gap, constant(1e4)).unwrap();
    let mut f = vec![[0.0; 3]; pos.len()];
    c.compute(&pos, &mut f).unwrap();
    let mut scratch = vec![[0.0; 3]; pos.len()];
    let mut energy = |x: &[P]| c.compute(x, &mut scratch).unwrap().energy;
    let eps = 1e-8;
    let mut rng = Rng(3);
    let mut checked = 0;
    for _ in 0..samples {
        let i = rng.below(pos.len());
        let k = rng.below(3);
        if f[i][k].abs() < 1e-3 {
            continue;
        }
        let mut xp = pos.clone();
        xp[i][k] += eps;
        let mut xm = pos.clone();
        xm[i][k] -= eps;
        let de = (energy(&xp) - energy(&xm)) / (2.0 * eps);
        assert!(
            (de + f[i][k]).abs() < 1e-5 * f[i][k].abs().max(1.0),
            "node {i} dir {k}: −dE/dx {} vs f {}",
            -de,
            f[i][k]
        );
        checked += 1;
    }
    assert!(checked > 5);
}

#[test]
fn same_bits_for_one_and_two_threads() {
    let gap = 0.01;
    // A mesh large enough for several parallel chunks (4 941 nodes, above the size below which
    // every loop runs on the calling thread), folded, with bent edges (jitter ±gap at 2 cm
    // cells) so both kinds of pairs are present.
    let (pos, tris) = folded_sheet(40, 60, 0.02, 0.8 * gap, gap, 11);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut c = SelfContact::new(pos.len(), &tris, gap, constant(1e4)).unwrap();
            let mut f = vec![[0.0; 3]; pos.len()];
            let s = c.compute(&pos, &mut f).unwrap();
            assert!(s.edge_edge_pairs > 10, "{s:?}");
            (f, s.energy.to_bits(), s.active_pairs())
        })
    };
    let (f1, e1, n1) = run(1);
    let (f2, e2, n2) = run(2);
    assert!(n1 > 2000, "{n1} pairs");
    assert_eq!((e1, n1), (e2, n2));
    assert!(
        f1.iter()
            .zip(&f2)
            .all(|(a, b)| a.map(f64::to_bits) == b.map(f64::to_bits))
    );
}

#[test]
fn single_pair_force_matches_hand_computation() {
    // One triangle at z = 0 and a separate small triangle whose lowest vertex is 0.3·gap
    // above the interior point (0.25, 0.25): vertex–triangle penetration 0.7·gap, force
    // k·0.7·gap upward on the vertex, −b_i of it on the triangle nodes (b = ½, ¼, ¼ for legs
    // of length 1 at (0.25, 0.25)). No edge comes within the gap (the upper triangle rises
    // steeply), so this is the only pair.
    let gap = 0.01;
    let k = 1000.0;
    let z = 0.3 * gap;
    let (pos, tris) = single_pair(z);
    let mut c = SelfContact::new(6, &tris, gap, constant(k)).unwrap();
    let mut f = vec![[0.0; 3]; 6];
    let s = c.compute(&pos, &mut f).unwrap();
    assert_eq!((s.vertex_triangle_pairs, s.edge_edge_pairs), (1, 0));
    let fz = k * (gap - z);
    assert!((f[3][2] - fz).abs() < 1e-12 * fz);
    assert!((f[0][2] + 0.5 * fz).abs() < 1e-12 * fz);
    assert!((f[1][2] + 0.25 * fz).abs() < 1e-12 * fz);
    assert!((f[2][2] + 0.25 * fz).abs() < 1e-12 * fz);
    assert!((s.energy - 0.5 * k * (gap - z).powi(2)).abs() < 1e-15);
    assert!((s.max_penetration - (gap - z)).abs() < 1e-15);
    // Pushed through the face (z = −0.2·gap): the remembered side keeps the force upward,
    // now k·1.2·gap.
    let mut pos2 = pos.clone();
    pos2[3][2] = -0.2 * gap;
    let mut f = vec![[0.0; 3]; 6];
    let s = c.compute(&pos2, &mut f).unwrap();
    assert!(
        (f[3][2] - k * 1.2 * gap).abs() < 1e-12 * k * gap,
        "{:?} {s:?}",
        f[3]
    );
}

#[test]
fn remembered_side_survives_list_builds_and_inner_refreshes() {
    // The pair of `single_pair_force_matches_hand_computation`, pushed through the face, then
    // slid across it below the face (z = −0.2·gap) in steps that refresh the inner list and
    // rebuild the candidate list: the side the pair took before it was pushed through is kept
    // (the narrow phase keeps it in the inner list between refreshes), so the force stays
    // upward, k·1.2·gap, at every step.
    let gap = 0.01;
    let k = 1000.0;
    let (mut pos, tris) = single_pair(0.3 * gap);
    let mut c = SelfContact::new(6, &tris, gap, constant(k)).unwrap();
    let mut f = vec![[0.0; 3]; 6];
    c.compute(&pos, &mut f).unwrap();
    pos[3][2] = -0.2 * gap;
    let (mut refreshes, mut builds) = (0, 0);
    for step in 0..40 {
        if step > 0 {
            // slide the upper triangle along x (0.5·gap per step, 0.2 in all)
            for p in &mut pos[3..] {
                p[0] += 0.5 * gap;
            }
        }
        if step == 20 {
            c.invalidate();
        }
        let mut f = vec![[0.0; 3]; 6];
        let s = c.compute(&pos, &mut f).unwrap();
        refreshes += s.inner_list_rebuilt as usize;
        builds += s.list_rebuilt as usize;
        assert_eq!(s.vertex_triangle_pairs, 1, "step {step}: {s:?}");
        assert!(
            (f[3][2] - k * 1.2 * gap).abs() < 1e-9 * k * gap,
            "step {step}: {:?} {s:?}",
            f[3]
        );
    }
    assert!(
        refreshes >= 3 && builds >= 2,
        "{refreshes} refreshes, {builds} builds"
    );
}

#[test]
fn stiffness_rows_of_a_single_pair_match_hand_computation() {
    // The pair of `single_pair_force_matches_hand_computation`: weights w = (1, −½, −¼, −¼)
    // along u = z, stiffness k. Its stiffness k w wᵀ ⊗ u uᵀ has row sums k |w_i| Σ|w_j| with
    // Σ|w_j| = 2: 2k on the vertex, k, ½k, ½k on the triangle's nodes.
    let gap = 0.01;
    let k = 1000.0;
    let (pos, tris) = single_pair(0.3 * gap);
    let mut c = SelfContact::new(6, &tris, gap, constant(k)).unwrap();
    let mut f = vec![[0.0; 3]; 6];
    c.compute(&pos, &mut f).unwrap();
    let mut rows = vec![1.0; 6];
    c.add_stiffness_rows(&mut rows);
    let want = [
        1.0 + k,
        1.0 + 0.5 * k,
        1.0 + 0.5 * k,
        1.0 + 2.0 * k,
        1.0,
        1.0,
    ];
    for (i, (r, w)) in rows.iter().zip(want).enumerate() {
        assert!((r - w).abs() < 1e-9 * w, "node {i}: {r} vs {w}");
    }
    // The scene rotated by 45° about x: u = (0, −1, 1)/√2, ‖u‖∞‖u‖₁ = 1 again, same rows.
    let (cth, sth) = (
        std::f64::consts::FRAC_1_SQRT_2,
        std::f64::consts::FRAC_1_SQRT_2,
    );
    let rot: Vec<[f64; 3]> = pos
        .iter()
        .map(|p| [p[0], cth * p[1] - sth * p[2], sth * p[1] + cth * p[2]])
        .collect();
    let mut c = SelfContact::new(6, &tris, gap, constant(k)).unwrap();
    c.compute(&rot, &mut f).unwrap();
    let mut rows = vec![1.0; 6];
    c.add_stiffness_rows(&mut rows);
    for (i, (r, w)) in rows.iter().zip(want).enumerate() {
        assert!((r - w).abs() < 1e-9 * w, "rotated, node {i}: {r} vs {w}");
    }
}
