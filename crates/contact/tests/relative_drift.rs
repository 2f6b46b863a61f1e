//! The narrow phase skips a vertex's candidates while their clearance at the last inner refresh
//! exceeds how far their nodes have moved *relative to each other* since
//! (`ContactStats::near_vertices`). Two sheets carried along as one body are skipped between
//! inner refreshes although every node has moved farther than their clearance, which the
//! largest displacement alone could not prove; the same sheets sliding over each other are
//! evaluated. Either way the forces have the bits of a fresh broad phase at every step.

mod common;
use cleft_contact::{ContactOptions, ContactStats, SelfContact, Stiffness};
use common::*;

const GAP: f64 = 0.001;
const STEPS: usize = 40;
/// Per-step displacement: 0.06 gap, so between two inner refreshes (some node moved
/// 0.2 gap, the default inner margin at the fixed margin 0.5 gap) the largest displacement
/// exceeds half the hovering film's clearance of 0.1 gap.
const STEP: f64 = 0.06 * GAP;

/// A 40 × 40 sheet of 2 cm cells and a second one 1.1 gaps above it (clearance 0.1 gap),
/// except for a dimple in its middle that reaches 0.7 gap (pairs within the gap). Returns
/// the positions, the triangles and the number of lower nodes.
fn sheets() -> (Vec<P>, Vec<[u32; 3]>, usize) {
    let h = 0.02;
    let mut mesh = grid(40, 40, h, |u, v| [u, v, 0.0]);
    let n_lower = mesh.0.len();
    merge(
        &mut mesh,
        grid(40, 40, h, |u, v| {
            let r2 = (u - 0.4).powi(2) + (v - 0.4).powi(2);
            [
                u + 0.0071,
                v + 0.0043,
                GAP * (1.1 - 0.4 * (-r2 / 0.003).exp()),
            ]
        }),
    );
    (mesh.0, mesh.1, n_lower)
}

/// Force bits and statistics of every step of a run along `at(x0, k)`; `fresh` invalidates
/// the lists before every step.
fn run(fresh: bool, at: &dyn Fn(&[P], usize) -> Vec<P>) -> Vec<(Vec<[u64; 3]>, ContactStats)> {
    let (x0, tris, _) = sheets();
    let opts = ContactOptions {
        stiffness: Stiffness::Constant(1e3),
        adaptive_margin: false,
        ..ContactOptions::default()
    };
    let mut c = SelfContact::new(x0.len(), &tris, GAP, opts).unwrap();
    (0..STEPS)
        .map(|k| {
            let x = at(&x0, k);
            let mut f = vec![[0.0; 3]; x.len()];
            if fresh {
                c.invalidate();
            }
            let s = c.compute(&x, &mut f).unwrap();
            (f.iter().map(|v| v.map(f64::to_bits)).collect(), s)
        })
        .collect()
}

/// Largest displacement of any node since the step of the last inner refresh, per step.
fn drift_since_refresh(
    at: &dyn Fn(&[P], usize) -> Vec<P>,
    steps: &[(Vec<[u64; 3]>, ContactStats)],
) -> Vec<f64> {
    let (x0, _, _) = sheets();
    let mut x_ref = at(&x0, 0);
    steps
        .iter()
        .enumerate()
        .map(|(k, (_, s))| {
            let x = at(&x0, k);
            if s.inner_list_rebuilt {
                x_ref = x.clone();
            }
            x.iter()
                .zip(&x_ref)
                .map(|(a, b)| {
                    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
                })
                .fold(0.0, f64::max)
        })
        .collect()
}

fn same_bits(a: &[(Vec<[u64; 3]>, ContactStats)], b: &[(Vec<[u64; 3]>, ContactStats)]) {
    for (k, ((fa, sa), (fb, sb))) in a.iter().zip(b).enumerate() {
        assert!(
            fa == fb,
            "step {k}: forces differ from a fresh broad phase's"
        );
        assert_eq!(sa.energy.to_bits(), sb.energy.to_bits(), "step {k}");
        assert_eq!(sa.active_pairs(), sb.active_pairs(), "step {k}");
    }
}

/// Both sheets carried along together, down and sideways: positions at step `k`.
fn carried(x0: &[P], k: usize) -> Vec<P> {
    let d = STEP * k as f64;
    x0.iter()
        .map(|p| [p[0] + 0.8 * d, p[1] + 0.36 * d, p[2] - 0.48 * d])
        .collect()
}

/// The upper sheet sliding over the lower one, which stays: positions at step `k`.
fn sliding(x0: &[P], k: usize) -> Vec<P> {
    let n_lower = sheets().2;
    let d = STEP * k as f64;
    x0.iter()
        .enumerate()
        .map(|(i, p)| {
            if i < n_lower {
                *p
            } else {
                [p[0] + d, p[1], p[2]]
            }
        })
        .collect()
}

#[test]
fn film_carried_as_one_body_is_skipped_and_sliding_film_is_evaluated() {
    let n = sheets().0.len();
    for (name, at) in [
        ("carried", &carried as &dyn Fn(&[P], usize) -> Vec<P>),
        ("sliding", &sliding),
    ] {
        let incremental = run(false, at);
        same_bits(&incremental, &run(true, at));
        assert!(
            incremental.iter().all(|(_, s)| s.active_pairs() > 0),
            "{name}: the dimple must press on the lower sheet at every step"
        );
        let drift = drift_since_refresh(at, &incremental);
        // Steps where the largest displacement alone could not prove the hovering film
        // beyond its gap: 2δ > its clearance (0.1 gap).
        let open: Vec<usize> = (0..STEPS)
            .filter(|&k| 2.0 * drift[k] > 0.1 * GAP * 1.01)
            .collect();
        assert!(
            open.len() >= STEPS / 4,
            "{name}: too few such steps: {open:?}"
        );
        let most = open
            .iter()
            .map(|&k| incremental[k].1.near_vertices)
            .max()
            .unwrap();
        if name == "carried" {
            // Only the dimple's vertices and those beneath it are evaluated.
            assert!(
                4 * most < n / 4,
                "carried: {most} of {n} vertices evaluated at a step where every node moved past the clearance"
            );
        } else {
            assert!(
                2 * most > n,
                "sliding: only {most} of {n} vertices evaluated; the sliding film's clearance is used up"
            );
        }
    }
}

/// The skin check measures the drift about the nodes' common translation ([`SelfContact`]'s
/// module docs, step 1): sheets carried along together keep the lists of the first step
/// (and the inner lists) however far they travel, while the same travel as sliding rebuilds
/// them. The forces are a fresh broad phase's at every step either way (the test above).
#[test]
fn film_carried_as_one_body_keeps_its_lists_and_sliding_film_rebuilds_them() {
    let count = |steps: &[(Vec<[u64; 3]>, ContactStats)]| {
        (
            steps.iter().filter(|(_, s)| s.list_rebuilt).count(),
            steps.iter().filter(|(_, s)| s.inner_list_rebuilt).count(),
        )
    };
    // 40 steps of 0.06 gap: 2.4 gaps of travel, almost five margins (0.5 gap, fixed).
    let (builds, refreshes) = count(&run(false, &carried));
    assert_eq!(
        (builds, refreshes),
        (1, 1),
        "carried: only the first step builds the lists"
    );
    let (builds, refreshes) = count(&run(false, &sliding));
    assert!(
        builds >= 2 && refreshes > builds,
        "sliding: {builds} list builds and {refreshes} inner refreshes; the relative motion must use up the margins"
    );
}
