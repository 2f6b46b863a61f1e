//! On a graded mesh (a gap and a stiffness per node) the force on a vertex sliding over the
//! film is continuous: gap and stiffness are interpolated at the closest point,
//! `g = min(g_v, Σ bᵢgᵢ)` and `k = min(k_v, 1/Σ(bᵢ/kᵢ))`. Regression test of the nasa-b1
//! clefting-test stall: the smallest of the pair's four node values jumped where the closest
//! point passed onto a neighbouring triangle (here by half the force at x = 1), and a folded
//! vertex at the graded mesh round the bottom fitting flipped between two forces.

mod common;
use cleft_contact::{ContactOptions, SelfContact, Stiffness};
use common::grid;

/// Sheet node gaps and masses: 0.05 m and 1 kg for x ≤ 1, 0.03 m and 4 kg for x ≥ 2 (the
/// grid has nodes at integer x). With the stiffness rule `k = 0.05·m`, that is 0.05 and 0.2 N/m.
const G_LEFT: f64 = 0.05;
const G_RIGHT: f64 = 0.03;
const M_LEFT: f64 = 1.0;
const M_RIGHT: f64 = 4.0;
const FACTOR: f64 = 0.05;

/// Tip force, total force on the sheet, energy and pair counts of a probe whose tip is at
/// `(x, y, z)` over the 4×4 sheet of unit cells at z = 0.
fn press(x: f64, y: f64, z: f64) -> ([f64; 3], [f64; 3], f64, (usize, usize)) {
    let (mut pos, mut tris) = grid(4, 4, 1.0, |u, v| [u, v, 0.0]);
    let n = pos.len();
    let mut gaps: Vec<f64> = pos
        .iter()
        .map(|p| if p[0] < 1.5 { G_LEFT } else { G_RIGHT })
        .collect();
    let mut masses: Vec<f64> = pos
        .iter()
        .map(|p| if p[0] < 1.5 { M_LEFT } else { M_RIGHT })
        .collect();
    // The probe: a triangle standing on its tip, rising steeply; its nodes have a larger gap
    // and mass than the sheet's, so the sheet's values are the ones that count.
    pos.push([x, y, z]);
    pos.push([x + 0.1, y, 0.5]);
    pos.push([x, y + 0.1, 0.5]);
    tris.push([n as u32, n as u32 + 1, n as u32 + 2]);
    gaps.extend([0.06; 3]);
    masses.extend([10.0; 3]);
    let opts = ContactOptions {
        stiffness: Stiffness::MassScaled { factor: FACTOR },
        ..ContactOptions::default()
    };
    let mut c = SelfContact::new(pos.len(), &tris, 0.06, opts).unwrap();
    c.set_node_gaps(&gaps).unwrap();
    c.set_nodal_masses(&masses, 1.0).unwrap();
    let mut f = vec![[0.0; 3]; pos.len()];
    let s = c.compute(&pos, &mut f).unwrap();
    let mut sheet = [0.0; 3];
    for fi in &f[..n] {
        for d in 0..3 {
            sheet[d] += fi[d];
        }
    }
    (
        f[n],
        sheet,
        s.energy,
        (s.vertex_triangle_pairs, s.edge_edge_pairs),
    )
}

/// The expected gap and stiffness below the tip at `x`, by hand: the node values are affine
/// in x between x = 1 and x = 2 (nodes at x = 1 on the left, at x = 2 on the right), so the
/// barycentric interpolation on any triangle there is the linear blend with weight `x − 1`
/// on the right; the stiffness is the weighted harmonic mean of the node values.
fn expected(x: f64) -> (f64, f64) {
    let (kl, kr) = (FACTOR * M_LEFT, FACTOR * M_RIGHT);
    let w = (x - 1.0).clamp(0.0, 1.0);
    let g = (1.0 - w) * G_LEFT + w * G_RIGHT;
    let k = 1.0 / ((1.0 - w) / kl + w / kr);
    (g, k)
}

#[test]
fn a_vertex_sliding_over_a_graded_sheet_feels_a_continuous_force() {
    let (y, z) = (1.4, 0.01);
    let n = 2000;
    let mut prev: Option<f64> = None;
    let mut largest_step: f64 = 0.0;
    for i in 0..=n {
        let x = 0.5 + 2.0 * i as f64 / n as f64;
        let (tip, sheet, energy, pairs) = press(x, y, z);
        let (g, k) = expected(x);
        let want = k * (g - z);
        assert_eq!(pairs, (1, 0), "x = {x}: one owner pair");
        assert!(
            (tip[2] - want).abs() < 1e-9 * want && tip[0].abs() < 1e-12 && tip[1].abs() < 1e-12,
            "x = {x}: tip force {tip:?}, want k(g − z) = {want} (g {g}, k {k})"
        );
        assert!(
            (sheet[2] + tip[2]).abs() < 1e-12 * want,
            "x = {x}: {sheet:?}"
        );
        let e = 0.5 * k * (g - z).powi(2);
        assert!(
            (energy - e).abs() < 1e-9 * e,
            "x = {x}: energy {energy} vs {e}"
        );
        if let Some(p) = prev {
            largest_step = largest_step.max((tip[2] - p).abs());
        }
        prev = Some(tip[2]);
    }
    // Steps of 1 mm: the force changes by at most its slope (≈ 0.02 N/m per mm here) per
    // step; the smallest-of-four rule jumped by 0.001 N (half the force) at x = 1.
    assert!(
        largest_step < 5e-5,
        "largest step of the tip force {largest_step} N"
    );
}
