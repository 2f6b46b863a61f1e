//! The adaptive Verlet margin (`ContactOptions::adaptive_margin`) and the extension of the
//! edge–edge list by newly bent edges change the cost only: along the same trajectory the
//! forces, energies and pair counts have the same bits as with the fixed margin
//! `margin_factor·gap` and as with a fresh broad phase at every step (the force-carrying pairs are accumulated in (vertex, triangle) /
//! (edge, edge) order whatever the candidate list holds), for one and two threads.

mod common;
use cleft_contact::{ContactOptions, SelfContact, Stiffness};
use common::*;

const GAP: f64 = 0.001;
const STEPS: usize = 160;

/// Two 48×48 sheets of 2 cm cells (4 802 nodes: above the size below which every loop runs
/// on the calling thread), jittered ±gap in z (bent edges), the upper one starting 6 gaps up.
fn sheets() -> (Vec<P>, Vec<[u32; 3]>) {
    let h = 0.02;
    let mut mesh = grid(48, 48, h, |u, v| [u, v, 0.0]);
    merge(
        &mut mesh,
        grid(48, 48, h, |u, v| [u + 0.0071, v + 0.0043, 6.0 * GAP]),
    );
    let mut rng = Rng(7);
    for p in mesh.0.iter_mut() {
        p[2] += rng.uniform(-1.0, 1.0) * GAP;
    }
    mesh
}

/// Positions at step `k`: the upper sheet comes down by 0.06·gap per step to 0.6·gap above
/// the lower one, slides by 0.03·gap per step and carries a travelling wave of amplitude
/// 0.8·gap (edges bend and unbend: newly bent edges join the edge–edge list); the lower
/// sheet breathes with a standing wave. Per-step displacements up to ~0.1·gap: the fixed
/// margin (0.5·gap) is exceeded every few steps.
fn at(x0: &[P], n_lower: usize, k: usize) -> Vec<P> {
    let t = k as f64;
    let drop = (0.06 * GAP * t).min(5.4 * GAP);
    x0.iter()
        .enumerate()
        .map(|(i, p)| {
            let mut q = *p;
            if i < n_lower {
                q[2] += 0.3 * GAP * (20.0 * q[0] + 0.05 * t).sin() * (15.0 * q[1]).cos();
            } else {
                q[0] += 0.03 * GAP * t;
                q[2] += 0.8 * GAP * (30.0 * q[0] - 0.1 * t).sin() - drop;
            }
            q
        })
        .collect()
}

/// Force bits, energy bits, (vertex–triangle, edge–edge) pairs of one step.
type StepBits = (Vec<[u64; 3]>, u64, (usize, usize));

struct Run {
    steps: Vec<StepBits>,
    list_builds: u64,
    edge_extensions: usize,
    max_margin: f64,
}

/// `fresh`: a new broad phase at every step (no Verlet list at all: the reference).
fn run(adaptive: bool, fresh: bool, threads: usize) -> Run {
    run_with(adaptive, fresh, threads, false)
}

/// As [`run`]; `varied`: every node its own gap, between 0.3 and 1 gap
/// (`SelfContact::set_node_gaps`; a pair keeps the smallest of its nodes').
fn run_with(adaptive: bool, fresh: bool, threads: usize, varied: bool) -> Run {
    let (x0, tris) = sheets();
    let n_lower = 49 * 49;
    let opts = ContactOptions {
        stiffness: Stiffness::Constant(1e3),
        adaptive_margin: adaptive,
        ..ContactOptions::default()
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut c = SelfContact::new(x0.len(), &tris, GAP, opts).unwrap();
        if varied {
            let mut rng = Rng(11);
            let gaps: Vec<f64> = (0..x0.len()).map(|_| rng.uniform(0.3, 1.0) * GAP).collect();
            c.set_node_gaps(&gaps).unwrap();
        }
        let mut out = Run {
            steps: Vec::new(),
            list_builds: 0,
            edge_extensions: 0,
            max_margin: 0.0,
        };
        for k in 0..STEPS {
            let x = at(&x0, n_lower, k);
            let mut f = vec![[0.0; 3]; x.len()];
            if fresh {
                c.invalidate();
            }
            let s = c.compute(&x, &mut f).unwrap();
            out.edge_extensions += s.edge_list_rebuilt as usize;
            out.max_margin = out.max_margin.max(s.margin);
            out.steps.push((
                f.iter().map(|v| v.map(f64::to_bits)).collect(),
                s.energy.to_bits(),
                (s.vertex_triangle_pairs, s.edge_edge_pairs),
            ));
        }
        out.list_builds = c.list_builds();
        out
    })
}

#[test]
fn adaptive_margin_changes_the_cost_not_the_forces() {
    let fresh = run(false, true, 2);
    let fixed = run(false, false, 2);
    let adaptive = run(true, false, 2);
    let serial = run(true, false, 1);
    // The trajectory makes contact: both kinds of pairs, at many steps.
    let (vt, ee): (usize, usize) = fixed
        .steps
        .iter()
        .map(|s| s.2)
        .fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    assert!(vt > 10_000 && ee > 100, "vt {vt}, ee {ee}");
    // The margin grew (the fixed one is 0.5·gap; the cap is a quarter of the median
    // altitude, 0.25·h/√2 = 3.5·gap flat, a little more with the jitter's tilt) and the
    // list was built less often.
    assert!(fixed.max_margin == 0.5 * GAP, "{}", fixed.max_margin);
    let cap = 0.25 * 0.02 / 2f64.sqrt();
    assert!(
        adaptive.max_margin > 0.5 * GAP && adaptive.max_margin <= 1.05 * cap,
        "{}",
        adaptive.max_margin
    );
    assert!(
        2 * adaptive.list_builds < fixed.list_builds,
        "builds: adaptive {}, fixed {}",
        adaptive.list_builds,
        fixed.list_builds
    );
    // Newly bent edges joined the edge–edge list between builds.
    eprintln!(
        "builds: fixed {}, adaptive {}; extensions {}; pairs vt {vt} ee {ee}",
        fixed.list_builds, adaptive.list_builds, adaptive.edge_extensions
    );
    assert!(adaptive.edge_extensions > 0);
    assert_same_bits(&fresh, &fixed, &adaptive, &serial);
}

/// Step by step: the fixed margin gives the bits of a fresh broad phase, the adaptive margin
/// those of the fixed one, one thread those of two.
fn assert_same_bits(fresh: &Run, fixed: &Run, adaptive: &Run, serial: &Run) {
    for (k, (((r, a), b), c)) in fresh
        .steps
        .iter()
        .zip(&fixed.steps)
        .zip(&adaptive.steps)
        .zip(&serial.steps)
        .enumerate()
    {
        assert!(
            r == a,
            "fixed margin differs from a fresh broad phase at step {k}"
        );
        assert_eq!(a.2, b.2, "pairs at step {k}");
        assert_eq!(a.1, b.1, "energy bits at step {k}");
        assert!(a.0 == b.0, "force bits differ at step {k}");
        assert!(b == c, "1 and 2 threads differ at step {k}");
    }
}

#[test]
fn node_gaps_keep_the_lists_complete() {
    // Per-pair radii in the Verlet and inner lists (a pair is kept within its own gap
    // + 2·margin): along the same trajectory, with a gap per node, the forces have the same
    // bits as with a fresh broad phase at every step, for the fixed and adaptive margins and
    // one or two threads; and fewer pairs carry force than with the one (largest) gap.
    let fresh = run_with(false, true, 2, true);
    let fixed = run_with(false, false, 2, true);
    let adaptive = run_with(true, false, 2, true);
    let serial = run_with(true, false, 1, true);
    let uniform = run(false, false, 2);
    let total = |r: &Run| {
        r.steps
            .iter()
            .map(|s| s.2)
            .fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1))
    };
    let (vt, ee) = total(&fixed);
    let (vt_u, ee_u) = total(&uniform);
    eprintln!("pairs with node gaps: vt {vt} ee {ee}; one gap: vt {vt_u} ee {ee_u}");
    assert!(vt > 1_000 && ee > 10, "vt {vt}, ee {ee}");
    assert!(vt < vt_u && ee <= ee_u);
    assert_same_bits(&fresh, &fixed, &adaptive, &serial);
}
