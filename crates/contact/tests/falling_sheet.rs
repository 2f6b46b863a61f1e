//! A self-contained dynamic test: a mass–spring "hammock" held on two edges sags under
//! gravity onto a fixed sheet below it. With contact it comes to rest on the sheet with no
//! intersecting triangle pair; the same run without contact sags through the sheet and ends
//! with intersections (so the check can fail).

mod common;
use cleft_contact::{ContactOptions, SelfContact, count_intersections};
use common::{P, grid, merge};

struct Run {
    intersections: usize,
    lowest_hammock_z: f64,
    max_active_pairs: usize,
}

fn run(contact_on: bool) -> Run {
    let h = 0.1;
    let gap = 0.01;
    // Hammock: 12×12 cells over [0, 1.2]², held at x = 0 and x = 1.2, at z = 0.05.
    let mut mesh = grid(12, 12, h, |u, v| [u, v, 0.05]);
    let n_top = mesh.0.len();
    // Fixed sheet: 16×14 cells at z = 0, wider than the hammock (so the sagging hammock must
    // cross it), shifted so its nodes do not line up with the hammock's.
    merge(&mut mesh, grid(16, 14, h, |u, v| [u - 0.17, v - 0.07, 0.0]));
    let (mut x, tris) = mesh;
    let n = x.len();
    let fixed: Vec<bool> = (0..n)
        .map(|i| i >= n_top || x[i][0] < 1e-9 || x[i][0] > 1.2 - 1e-9)
        .collect();

    // Springs along every edge, rest length = initial length.
    let mut springs: Vec<(usize, usize, f64)> = Vec::new();
    for t in &tris {
        for k in 0..3 {
            let (a, b) = (t[k] as usize, t[(k + 1) % 3] as usize);
            if a < b
                || !tris
                    .iter()
                    .any(|s| s.contains(&(b as u32)) && s.contains(&(a as u32)) && s != t)
            {
                let l = dist(x[a], x[b]);
                springs.push((a.min(b), a.max(b), l));
            }
        }
    }
    springs.sort_by_key(|p| (p.0, p.1));
    springs.dedup_by(|p, q| p.0 == q.0 && p.1 == q.1);

    let m = 1e-3; // kg per node
    let ks = 40.0; // N/m per spring
    let dt = 1e-3; // s: 0.2·√(m/k_s) — stable for the spring net
    let g = 9.81;
    let damping = 2.0; // 1/s, mass-proportional
    let masses = vec![m; n];
    let mut contact = SelfContact::new(n, &tris, gap, ContactOptions::default()).unwrap();
    contact.set_nodal_masses(&masses, dt).unwrap();

    let mut v = vec![[0.0; 3]; n];
    let mut f = vec![[0.0; 3]; n];
    let mut max_active = 0;
    for _ in 0..4000 {
        for fi in f.iter_mut() {
            *fi = [0.0, 0.0, -m * g];
        }
        for &(a, b, l0) in &springs {
            let d = [x[b][0] - x[a][0], x[b][1] - x[a][1], x[b][2] - x[a][2]];
            let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            let s = ks * (l - l0) / l;
            for k in 0..3 {
                f[a][k] += s * d[k];
                f[b][k] -= s * d[k];
            }
        }
        if contact_on {
            let st = contact.compute(&x, &mut f).unwrap();
            max_active = max_active.max(st.active_pairs());
        }
        for i in 0..n {
            if fixed[i] {
                continue;
            }
            for k in 0..3 {
                v[i][k] += dt * (f[i][k] / m - damping * v[i][k]);
                x[i][k] += dt * v[i][k];
            }
        }
    }
    Run {
        intersections: count_intersections(&x, &tris),
        lowest_hammock_z: x[..n_top]
            .iter()
            .map(|p| p[2])
            .fold(f64::INFINITY, f64::min),
        max_active_pairs: max_active,
    }
}

fn dist(a: P, b: P) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn contact_keeps_the_sagging_sheet_above_the_fixed_one() {
    let off = run(false);
    // Without contact the hammock sags well below the fixed sheet and crosses it.
    assert!(
        off.lowest_hammock_z < -0.02,
        "sag without contact: {}",
        off.lowest_hammock_z
    );
    assert!(off.intersections > 0);
    let on = run(true);
    assert_eq!(on.intersections, 0, "lowest z {}", on.lowest_hammock_z);
    assert!(on.max_active_pairs > 10);
    // It rests on the sheet: within the gap above z = 0 (penalty penetration allowed).
    assert!(
        on.lowest_hammock_z > -0.005 && on.lowest_hammock_z < 0.01,
        "lowest z {}",
        on.lowest_hammock_z
    );
}
