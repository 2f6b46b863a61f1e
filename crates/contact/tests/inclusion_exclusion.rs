//! `VertexRule::InclusionExclusion`: every face, edge and node within the gap contributes
//! `½k(g − d)²` with Euler-characteristic weights. Checked here against closed forms: a vertex
//! pressed onto a flat sheet gets k(g − z) once wherever it lands; one beside a free edge is
//! pushed once, away from the edge; the energy along a path across a concave crease is
//! continuous (the ownership rule jumps there by ½k(g − d)², shown too so the check can fail);
//! and the forces are the energy's gradient (central differences).

mod common;
use cleft_contact::{ContactOptions, SelfContact, Stiffness, VertexRule};
use common::{forces_with_rule, grid};

const IE: VertexRule = VertexRule::InclusionExclusion;

/// Forces and energy with the sheet's nodes (all but the probe's three) excluded as contact
/// vertices, so only the probe's tip is pressed: a sheet node within the gap of the tip would
/// otherwise see the tip as well (a vertex–vertex contact is seen from both vertices, by
/// either rule).
fn tip_only(pos: &[[f64; 3]], tris: &[[u32; 3]], gap: f64, k: f64) -> (Vec<[f64; 3]>, f64) {
    let opts = ContactOptions {
        stiffness: Stiffness::Constant(k),
        vertex_rule: IE,
        ..ContactOptions::default()
    };
    let mut c = SelfContact::new(pos.len(), tris, gap, opts).unwrap();
    let mut excluded = vec![true; pos.len()];
    excluded[pos.len() - 3..]
        .iter_mut()
        .for_each(|e| *e = false);
    c.set_node_excluded(&excluded).unwrap();
    let mut f = vec![[0.0; 3]; pos.len()];
    let s = c.compute(pos, &mut f).unwrap();
    (f, s.energy)
}

/// A probe triangle standing on its tip at `tip`, rising steeply (no other feature near).
fn with_probe(
    mut pos: Vec<[f64; 3]>,
    mut tris: Vec<[u32; 3]>,
    tip: [f64; 3],
) -> (Vec<[f64; 3]>, Vec<[u32; 3]>, usize) {
    let n = pos.len() as u32;
    pos.push(tip);
    pos.push([tip[0] + 0.1, tip[1], tip[2] + 0.5]);
    pos.push([tip[0], tip[1] + 0.1, tip[2] + 0.5]);
    tris.push([n, n + 1, n + 2]);
    (pos, tris, n as usize)
}

#[test]
fn vertex_on_a_flat_sheet_is_counted_once_wherever_it_lands() {
    let (gap, k): (f64, f64) = (0.05, 1.0e4);
    let z = 0.4 * gap;
    let want = k * (gap - z);
    for (what, x, y) in [
        ("face interior", 1.7, 1.3),
        (
            "next to the diagonal edge",
            1.5 + 0.1 * gap,
            1.5 - 0.1 * gap,
        ),
        ("on the diagonal edge", 1.5, 1.5),
        ("on a grid-line edge", 2.0, 1.4),
        ("next to a grid-line edge", 2.0 - 0.2 * gap, 1.4),
        ("over an interior node", 2.0, 2.0),
        ("next to an interior node", 2.0 + 0.3 * gap, 2.0 - 0.2 * gap),
    ] {
        let (pos, tris) = grid(4, 4, 1.0, |u, v| [u, v, 0.0]);
        let (pos, tris, tip) = with_probe(pos, tris, [x, y, z]);
        let (f, energy) = tip_only(&pos, &tris, gap, k);
        let t = f[tip];
        assert!(
            t[0].abs() < 1e-9 * want && t[1].abs() < 1e-9 * want,
            "{what}: {t:?}"
        );
        assert!(
            (t[2] - want).abs() < 1e-9 * want,
            "{what}: tip force {} vs k(g − z) = {want}",
            t[2]
        );
        let sheet_z: f64 = f[..tip].iter().map(|fi| fi[2]).sum();
        assert!(
            (sheet_z + want).abs() < 1e-9 * want,
            "{what}: sheet {sheet_z}"
        );
        let e = 0.5 * k * (gap - z).powi(2);
        assert!(
            (energy - e).abs() < 1e-9 * e,
            "{what}: energy {energy} vs {e}"
        );
    }
}

#[test]
fn vertex_beside_a_free_edge_is_pushed_once_away_from_it() {
    // The sheet ends at x = 4; the tip is 0.3 g beyond that edge and 0.2 g above the sheet's
    // plane, so its closest point is on the free edge at distance d = √(0.3² + 0.2²)·g.
    let (gap, k): (f64, f64) = (0.05, 1.0e4);
    let (dx, dz) = (0.3 * gap, 0.2 * gap);
    let d = dx.hypot(dz);
    // y = 1.4: beside the middle of a free edge; y = 2: beside a node on the free edge.
    for y in [1.4, 2.0] {
        let (pos, tris) = grid(4, 4, 1.0, |u, v| [u, v, 0.0]);
        let (pos, tris, tip) = with_probe(pos, tris, [4.0 + dx, y, dz]);
        let (f, _) = tip_only(&pos, &tris, gap, k);
        let want = k * (gap - d);
        let t = f[tip];
        for (got, dir) in [(t[0], dx / d), (t[1], 0.0), (t[2], dz / d)] {
            assert!(
                (got - want * dir).abs() < 1e-9 * want,
                "y = {y}: {t:?} vs {want}·({}, 0, {})",
                dx / d,
                dz / d
            );
        }
    }
}

/// A V-shaped valley: two 2×4 strips of unit cells meeting at the crease x = 0, each rising
/// at `slope` (z = slope·|x|), and the energy of a probe tip at height `h` moved across it.
fn valley_energy(rule: VertexRule, x: f64, h: f64, gap: f64, k: f64) -> f64 {
    let slope = 0.15;
    let (pos, tris) = grid(4, 4, 1.0, |u, v| {
        let x = u - 2.0;
        [x, v, slope * x.abs()]
    });
    let (pos, tris, _) = with_probe(pos, tris, [x, 1.4, h]);
    forces_with_rule(&pos, &tris, gap, k, rule).1.energy
}

#[test]
fn energy_across_a_concave_crease_is_continuous() {
    // The tip, 0.6 g above the crease line, moves across; it leaves the left face's region
    // (its projection crosses the crease) a little left of x = 0 and enters the right face's
    // region a little right of it. Over a path step of 1e-5 g the energy may change by
    // about |∇E|·step; a jump of ½k(g − d)² with d the distance to the crease is 1e4 times
    // more.
    let (gap, k): (f64, f64) = (0.05, 1.0e4);
    let h = 0.6 * gap;
    let step = 1e-5 * gap;
    let scale = 0.5 * k * gap * gap;
    let largest_jump = |rule| {
        let mut worst = 0.0f64;
        let mut prev = valley_energy(rule, -0.2 * gap, h, gap, k);
        let n = (0.4 * gap / step) as usize;
        for i in 1..=n {
            let e = valley_energy(rule, -0.2 * gap + i as f64 * step, h, gap, k);
            worst = worst.max((e - prev).abs());
            prev = e;
        }
        worst / scale
    };
    let ie = largest_jump(IE);
    assert!(ie < 1e-3, "inclusion–exclusion: energy step {ie} of ½kg²");
    let own = largest_jump(VertexRule::Ownership);
    assert!(own > 1e-2, "ownership jumps at the crease: {own} of ½kg²");
}

#[test]
fn forces_are_the_gradient_of_the_energy() {
    // Probe tips near a valley's crease, on its faces, near nodes; sheet nodes perturbed off
    // the plane. One gap and one stiffness: the energy is exactly the potential of the forces.
    let (gap, k): (f64, f64) = (0.05, 1.0e4);
    let mut rng = common::Rng(7);
    for case in 0..12 {
        let (mut pos, tris) = grid(4, 4, 1.0, |u, v| {
            let x = u - 2.0;
            [x, v, 0.15 * x.abs()]
        });
        for p in pos.iter_mut() {
            p[2] += rng.uniform(-0.2, 0.2) * gap;
        }
        let x = rng.uniform(-0.5, 0.5) * gap + if case % 3 == 0 { 1.0 } else { 0.0 };
        let y = 1.0 + rng.uniform(-0.4, 0.4) * gap + if case % 2 == 0 { 0.0 } else { 0.5 };
        let z = 0.15 * x.abs() + rng.uniform(0.2, 0.8) * gap;
        let (pos, tris, tip) = with_probe(pos, tris, [x, y, z]);
        let (f, _) = forces_with_rule(&pos, &tris, gap, k, IE);
        let hstep = 1e-7 * gap;
        for node in [tip, 1 + 5, 2 + 5, 2 + 10] {
            for d in 0..3 {
                let mut p = pos.clone();
                p[node][d] += hstep;
                let ep = forces_with_rule(&p, &tris, gap, k, IE).1.energy;
                p[node][d] -= 2.0 * hstep;
                let em = forces_with_rule(&p, &tris, gap, k, IE).1.energy;
                let fd = -(ep - em) / (2.0 * hstep);
                let tol = 1e-6 * k * gap + 1e-5 * fd.abs();
                assert!(
                    (f[node][d] - fd).abs() < tol,
                    "case {case}, node {node}, axis {d}: force {} vs −∂E/∂x {fd}",
                    f[node][d]
                );
            }
        }
    }
}
