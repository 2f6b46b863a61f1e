//! Frozen bend weights (`crate::edge_weight`, "frozen bend weights"): between bend passes an
//! edge–edge pair's force depends on its four nodes only, so the corners of a bent edge's
//! faces get no force from it however fast the edge's rise changes with them.
//!
//! Regression (nasa-b1 clefting test, coarse mesh, 2026-12-17): a crease node of gathered
//! film, corner of the narrow faces (2.5 cm) of a 1.02 m meridional edge whose bend weight sat
//! at the start of its ramp (b = 1e-4 … 5e-2), received the weight's gradient term
//! `−½k(g − d)²∇b`: 1–8 N per pair, switching on and off as it moved 0.1 mm (a stiffness of
//! ~1e5 N/m against a fictitious mass sized for ~1e4), so it bounced every few iterations,
//! carried 94% of the kinetic energy and the relaxation stalled at a residual of 2e-3.

mod common;
use cleft_contact::edge_weight::{bend, bend_weight_of, normal, rise};
use cleft_contact::{BEND_REFRESH, ContactOptions, SelfContact, Stiffness};
use common::{P, crease};
use parry3d_f64::math::Vector;

const GAP: f64 = 0.04;

fn bend_weight_of_f(pos: &[P]) -> f64 {
    let v = |i: usize| Vector::new(pos[i][0], pos[i][1], pos[i][2]);
    let n1 = normal(v(3), v(4), v(5)).0;
    let n2 = normal(v(4), v(3), v(6)).0;
    bend_weight_of(rise(bend(n1, n2, false), (v(4) - v(3)).length()), GAP)
}

fn contact() -> SelfContact {
    let (pos, tris) = crease(2.2);
    let opts = ContactOptions {
        stiffness: Stiffness::Constant(3e3),
        ..ContactOptions::default()
    };
    SelfContact::new(pos.len(), &tris, GAP, opts).unwrap()
}

#[test]
fn a_corner_of_a_long_narrow_bent_edge_is_no_stiffer_than_its_pairs() {
    let (pos, _) = crease(2.2);
    let b = bend_weight_of_f(&pos);
    assert!(
        b > 0.0 && b < 0.2,
        "F's bend weight at the start of its ramp: {b}"
    );
    let mut c = contact();
    let mut f = vec![[0.0; 3]; pos.len()];
    let s = c.compute(&pos, &mut f).unwrap();
    assert!(s.bends_refreshed, "the first evaluation is a bend pass");
    assert!(s.edge_edge_pairs >= 1, "{s:?}");
    // Stiffness of corner 6 along the fold (central differences of its force, ±10 µm, far
    // below BEND_REFRESH·gap): with the weight's gradient in the force it was
    // ½k(g−d)²∂²b ≈ 1e5 N/m here (the rise of the 1 m edge moves (L/2)/(2h) = 10× faster
    // than the corner); the pairs' own stiffness is k = 3e3 N/m each.
    let (sb, cb) = 2.2f64.to_radians().sin_cos();
    let (s10, c10) = 10f64.to_radians().sin_cos();
    let fold = [-s10 * sb, c10 * sb, cb]; // ∂(corner 6)/∂β, normalised
    let delta = 1e-5;
    let mut at = |sign: f64| {
        let mut x = pos.clone();
        for k in 0..3 {
            x[6][k] += sign * delta * fold[k];
        }
        let mut f = vec![[0.0; 3]; x.len()];
        let s = c.compute(&x, &mut f).unwrap();
        assert!(!s.bends_refreshed);
        f[6]
    };
    let (fp, fm) = (at(1.0), at(-1.0));
    let stiffness = (0..3)
        .map(|k| ((fp[k] - fm[k]) / (2.0 * delta)).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(stiffness < 4.0 * 3e3, "corner 6: {stiffness} N/m");
}

#[test]
fn the_weights_hold_until_a_node_has_moved_a_tenth_of_its_gap() {
    let (pos, _) = crease(2.2);
    let mut c = contact();
    let mut f = vec![[0.0; 3]; pos.len()];
    assert!(c.compute(&pos, &mut f).unwrap().bends_refreshed);
    // Fold F's second face further (2.2° → 3.3°): its corner moves 0.5 mm < 0.1·gap, and the
    // weight the geometry would give now is several times larger; it is not taken yet.
    let (moved, _) = crease(3.3);
    let shift = (0..3)
        .map(|k| (moved[6][k] - pos[6][k]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(shift < BEND_REFRESH * GAP, "{shift}");
    assert!(bend_weight_of_f(&moved) > 3.0 * bend_weight_of_f(&pos));
    assert!(!c.compute(&moved, &mut f).unwrap().bends_refreshed);
    // Past a tenth of the gap the weights are taken afresh.
    let (far, _) = crease(12.0);
    let shift = (0..3)
        .map(|k| (far[6][k] - pos[6][k]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(shift > BEND_REFRESH * GAP, "{shift}");
    assert!(c.compute(&far, &mut f).unwrap().bends_refreshed);
}
