//! Contact cost against the element force stage, measured interleaved in one process (so a
//! loaded machine slows both alike): a sheet of 2·n × m cells (spacing 2 cm) folded onto
//! itself, layers 0.8·gap apart (gap 5 mm: every node of the upper layer in contact), moved
//! as in `cargo bench -p cleft-contact --bench contact` (z oscillation 0.2·gap, period 200
//! steps, upper layer sliding 0.004·gap per step). Per step: `Simulation::evaluate` (film
//! element forces, the force stage without contact) and `SelfContact::compute` at the same
//! positions.
//!
//! Run: `cargo bench -p cleft-core --bench contact_stage -- [TRIANGLES,...]`
//! (default 10000,54400). `CLEFT_BENCH_NO_EDGE_EDGE=1` turns the edge–edge pairs off (their
//! share of the cost); `CLEFT_BENCH_OFF_POOL=1` runs the steps from the main thread instead of
//! a pool thread (how this bench ran before session 25); after the table line, the inner-list refreshes, the bend passes and the mean
//! candidate and inner-list lengths per step.

use std::time::{Duration, Instant};

use cleft_core::contact::{ContactOptions, SelfContact};
use cleft_core::materials::FilmLaw;
use cleft_core::{FilmSection, ModelBuilder, Simulation};

/// Nodes, triangles and the flat reference (u, v) of every node.
type Sheet = (Vec<[f64; 3]>, Vec<[u32; 3]>, Vec<[f64; 2]>);

/// Folded sheet: nodes, triangles and the flat reference (u, v) of every node.
fn folded(n: usize, m: usize, h: f64, sep: f64, jitter: f64) -> Sheet {
    let nx = 2 * n;
    let fold = n as f64 * h;
    let (mut pos, mut uv) = (Vec::new(), Vec::new());
    let mut seed = 1u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for j in 0..=m {
        for i in 0..=nx {
            let (u, v) = (i as f64 * h, j as f64 * h);
            let mut p = if i < n {
                [u, v, 0.0]
            } else if i > n {
                [2.0 * fold - u, v + h / 3.0, sep]
            } else {
                [fold + 0.25 * h, v + h / 6.0, 0.5 * sep]
            };
            p[2] += jitter * rnd();
            pos.push(p);
            uv.push([u, v]);
        }
    }
    let id = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    let mut tris = Vec::new();
    for j in 0..m {
        for i in 0..nx {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if (i + j) % 2 == 0 {
                tris.push([a, b, c]);
                tris.push([a, c, d]);
            } else {
                tris.push([a, b, d]);
                tris.push([b, c, d]);
            }
        }
    }
    (pos, tris, uv)
}

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with('-'))
        .map(|a| a.split(',').filter_map(|s| s.parse().ok()).collect())
        .unwrap_or_else(|| vec![10_000, 54_400]);
    println!("rayon threads: {}", rayon::current_num_threads());
    println!(
        "{:>8} {:>12} {:>12} {:>8} {:>10} {:>10} {:>10} {:>9}",
        "tris", "element ms", "contact ms", "ratio", "broad ms", "narrow ms", "active", "rebuilds"
    );
    // As `Simulation::run_step` runs a step: on a thread of rayon's pool, so that each
    // parallel pass is split on that thread's deque rather than handed in from outside.
    let off_pool = std::env::var_os("CLEFT_BENCH_OFF_POOL").is_some();
    for target in sizes {
        if off_pool {
            measure(target);
        } else {
            rayon::scope(|_| measure(target));
        }
    }
}

/// One table line (and the line of counts after it) for a sheet of about `target` triangles.
fn measure(target: usize) {
    let (n, m) = if target == 54_400 {
        (136, 100)
    } else {
        let s = ((target / 4) as f64).sqrt().round() as usize;
        (s, s)
    };
    let (h, gap) = (0.02, 0.005);
    let (pos0, tris, uv) = folded(n, m, h, 0.8 * gap, 0.1 * gap);
    let mut b = ModelBuilder::new();
    // Balloon-like film: E = 400 MPa, ν = 0.3, 25 µm, 920 kg/m³ (isotropic law).
    let f = b.add_film(FilmSection::new(
        FilmLaw::isotropic(4.0e8, 0.3),
        25e-6,
        920.0,
    ));
    for p in &pos0 {
        b.add_node(*p);
    }
    for t in &tris {
        b.add_triangle(*t, t.map(|k| uv[k as usize]), f);
    }
    let mut sim = Simulation::new(b.build().expect("model"));
    let nn = pos0.len();
    let upper: Vec<bool> = pos0.iter().map(|p| p[2] > 0.6 * gap).collect();
    let opts = ContactOptions {
        // Without edge–edge pairs: splits off their cost (bend pass, edge lists).
        edge_edge: std::env::var_os("CLEFT_BENCH_NO_EDGE_EDGE").is_none(),
        ..ContactOptions::default()
    };
    let mut contact = SelfContact::new(nn, &tris, gap, opts).unwrap();
    contact
        .set_nodal_masses(&sim.model.node_mass, 1e-6)
        .unwrap();
    let mut fc = vec![[0.0; 3]; nn];
    // warm-up (first list, first evaluation)
    sim.evaluate();
    contact.compute(&sim.state.x, &mut fc).unwrap();
    let steps = 400;
    let (mut te, mut tc) = (Duration::ZERO, Duration::ZERO);
    let (mut tb, mut tn) = (Duration::ZERO, Duration::ZERO);
    let (mut rebuilds, mut active) = (0, 0);
    let (mut inner_refreshes, mut bend_passes) = (0, 0);
    let (mut cand_sum, mut inner_sum) = (0usize, 0usize);
    for s in 0..steps {
        let ph = 2.0 * std::f64::consts::PI * s as f64 / 200.0;
        for (i, p) in sim.state.x.iter_mut().enumerate() {
            let phi = (i % 97) as f64 * 0.3;
            p[2] = pos0[i][2] + 0.2 * gap * (ph + phi).sin();
            if upper[i] {
                p[0] = pos0[i][0] + 0.004 * gap * s as f64;
            }
        }
        let t = Instant::now();
        sim.evaluate();
        te += t.elapsed();
        fc.iter_mut().for_each(|f| *f = [0.0; 3]);
        let t = Instant::now();
        let st = contact.compute(&sim.state.x, &mut fc).unwrap();
        tc += t.elapsed();
        rebuilds += st.list_rebuilt as usize;
        inner_refreshes += st.inner_list_rebuilt as usize;
        bend_passes += st.bends_refreshed as usize;
        cand_sum += st.candidates;
        inner_sum += st.inner_candidates;
        tb += st.broad_phase;
        tn += st.narrow_phase;
        active = st.active_pairs();
    }
    let (e, c) = (
        te.as_secs_f64() * 1e3 / steps as f64,
        tc.as_secs_f64() * 1e3 / steps as f64,
    );
    println!(
        "{:>8} {:>12.3} {:>12.3} {:>8.2} {:>10.3} {:>10.3} {:>10} {:>9}",
        tris.len(),
        e,
        c,
        c / e,
        tb.as_secs_f64() * 1e3 / steps as f64,
        tn.as_secs_f64() * 1e3 / steps as f64,
        active,
        rebuilds
    );
    println!(
        "{:>8} inner refreshes {inner_refreshes}, bend passes {bend_passes}, mean candidates {}, inner {}",
        "",
        cand_sum / steps,
        inner_sum / steps
    );
}
