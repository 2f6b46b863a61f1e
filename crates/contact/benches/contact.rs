//! Contact cost per step on a folded sheet, and the cost of the exact intersection check.
//!
//! Run: `cargo bench -p cleft-contact --bench contact` (plain timing, release profile).
//! Optional argument: a comma-separated list of triangle counts (default 10000,50000,54400,200000).
//!
//! The sheet (spacing h = 2 cm) is folded onto itself with the layers 0.8·gap apart
//! (gap = 5 mm), so every node of the upper layer is in contact with the lower one. Each step
//! moves the mesh slowly, as a relaxation does: the nodes oscillate in z (amplitude 0.2·gap,
//! period 200 steps) and the upper layer slides in x by 0.004·gap per step; a list rebuild
//! happens when a node has moved more than the margin (0.5·gap) since the last one.
//! A second table repeats the run with the layers 3·gap apart (no pairs): the cost of film
//! that is not in contact (skin check + empty narrow phase).

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::{Duration, Instant};

use cleft_contact::{ContactOptions, SelfContact, Stiffness, count_intersections};

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with('-'))
        .map(|a| a.split(',').filter_map(|s| s.parse().ok()).collect())
        .unwrap_or_else(|| vec![10_000, 50_000, 54_400, 200_000]);
    println!("rayon threads: {}", rayon::current_num_threads());
    println!(
        "{:>8} {:>8} {:>9} {:>9} {:>10} {:>10} {:>10} {:>9} {:>9} {:>9} {:>11} {:>12}",
        "tris",
        "nodes",
        "cands",
        "active",
        "step ms",
        "ns/tri",
        "narrow ms",
        "rebuilds",
        "build ms",
        "ee lists",
        "first ms",
        "intersect ms"
    );
    for sep_over_gap in [0.8, 3.0] {
        println!(
            "-- layers {sep_over_gap}·gap apart{}",
            if sep_over_gap > 2.0 {
                " (beyond gap + 2·margin: no candidates, the cost of film not in contact)"
            } else {
                " (every upper node in contact)"
            }
        );
        let mut per_tri = Vec::new();
        for &target in &sizes {
            // 4·n·m triangles with n·m ≈ target/4, m = 100 for 54 400, else square.
            let (n, m) = if target == 54_400 {
                (136, 100)
            } else {
                let s = ((target / 4) as f64).sqrt().round() as usize;
                (s, s)
            };
            let h = 0.02;
            let gap = 0.005;
            let (pos0, tris) = common::folded_sheet(n, m, h, sep_over_gap * gap, 0.1 * gap, 1);
            let nn = pos0.len();
            let upper: Vec<bool> = pos0
                .iter()
                .map(|p| p[2] > 0.75 * sep_over_gap * gap)
                .collect();
            let opts = ContactOptions {
                stiffness: Stiffness::Constant(1.0),
                ..ContactOptions::default()
            };
            let mut c = SelfContact::new(nn, &tris, gap, opts).unwrap();
            let mut f = vec![[0.0; 3]; nn];
            let t = Instant::now();
            let first = c.compute(&pos0, &mut f).unwrap();
            let first_ms = t.elapsed().as_secs_f64() * 1e3;

            let mut pos = pos0.clone();
            let steps = 400;
            let (mut total, mut narrow) = (Duration::ZERO, Duration::ZERO);
            let (mut rebuilds, mut rebuild_time) = (0, Duration::ZERO);
            let mut ee_lists = 0;
            let mut last = first;
            for s in 0..steps {
                let ph = 2.0 * std::f64::consts::PI * s as f64 / 200.0;
                for (i, p) in pos.iter_mut().enumerate() {
                    let phi = (i % 97) as f64 * 0.3;
                    p[2] = pos0[i][2] + 0.2 * gap * (ph + phi).sin();
                    if upper[i] {
                        p[0] = pos0[i][0] + 0.004 * gap * s as f64;
                    }
                }
                for x in f.iter_mut() {
                    *x = [0.0; 3];
                }
                let t = Instant::now();
                let st = c.compute(&pos, &mut f).unwrap();
                let dt = t.elapsed();
                total += dt;
                narrow += st.narrow_phase;
                if st.list_rebuilt {
                    rebuilds += 1;
                    rebuild_time += dt;
                }
                ee_lists += st.edge_list_rebuilt as usize;
                last = st;
            }
            let step_ms = total.as_secs_f64() * 1e3 / steps as f64;
            let ns_tri = total.as_secs_f64() * 1e9 / steps as f64 / tris.len() as f64;
            per_tri.push(ns_tri);
            let t = Instant::now();
            let ni = count_intersections(&pos, &tris);
            let inter_ms = t.elapsed().as_secs_f64() * 1e3;
            println!(
                "{:>8} {:>8} {:>9} {:>9} {:>10.3} {:>10.1} {:>10.3} {:>9} {:>9.2} {:>9} {:>11.1} {:>9.1} ({ni})",
                tris.len(),
                nn,
                last.candidates,
                last.active_pairs(),
                step_ms,
                ns_tri,
                narrow.as_secs_f64() * 1e3 / steps as f64,
                rebuilds,
                if rebuilds > 0 {
                    rebuild_time.as_secs_f64() * 1e3 / rebuilds as f64
                } else {
                    0.0
                },
                ee_lists,
                first_ms,
                inter_ms,
            );
        }
        let (lo, hi) = per_tri
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        println!("per-triangle cost max/min over sizes: {:.2}", hi / lo);
    }
}
