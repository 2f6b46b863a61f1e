//! Monotone bend weights (`crate::edge_weight`, "monotone bend weights"): within a step a
//! bend pass never lowers an edge's bend weight, and `restart_bend_weights` (the start of a
//! step) takes them afresh from the geometry.
//!
//! Regression (nasa-b1 clefting test, coarse mesh, 2026-12-18, VALIDATION stall item 19): with
//! weights that followed the geometry down as well as up, the gathered film of the seed's
//! crease lost and regained edge–edge weight pass after pass (a pass every ~6 iterations), each
//! change a step `Δb·k(g − d)` in a pair's force; the seed stalled at a residual of 2.7e-3 with
//! 4.6 lobes ingested. With the weights held monotone within the step it reached 8 lobes and
//! 1e-4–1e-3 in the same 60 000 iterations.

mod common;
use cleft_contact::{ContactOptions, SelfContact, Stiffness};
use common::{P, crease};

const GAP: f64 = 0.04;

fn contact_with(edge_edge: bool) -> SelfContact {
    let (pos, tris) = crease(2.2);
    let opts = ContactOptions {
        stiffness: Stiffness::Constant(3e3),
        edge_edge,
        ..ContactOptions::default()
    };
    SelfContact::new(pos.len(), &tris, GAP, opts).unwrap()
}

fn contact() -> SelfContact {
    contact_with(true)
}

/// Contact energy of one evaluation at `pos`, and whether it ran a bend pass.
fn energy(c: &mut SelfContact, pos: &[P]) -> (f64, bool) {
    let mut f = vec![[0.0; 3]; pos.len()];
    let s = c.compute(pos, &mut f).unwrap();
    (s.energy, s.bends_refreshed)
}

#[test]
fn a_pass_keeps_the_weight_an_edge_had_and_a_restart_takes_it_afresh() {
    let (flat, _) = crease(2.2);
    let (folded, _) = crease(12.0);
    // The energy at the slightly bent crease with weights taken from it.
    let (fresh, pass) = energy(&mut contact(), &flat);
    assert!(pass && fresh > 0.0, "{fresh}");
    // Folded first (F's weight near its full value), then unfolded past a tenth of the gap
    // (corner 6 moves ≈ 4 mm > 0.1·gap): the pass at the unfolded crease keeps the larger weight.
    let mut c = contact();
    let (at_fold, _) = energy(&mut c, &folded);
    let (kept, pass) = energy(&mut c, &flat);
    assert!(pass, "moving 4 mm is a bend pass");
    // The edge–edge pair's share: the energy less that of the vertex–triangle pairs alone.
    let (vt, _) = energy(&mut contact_with(false), &flat);
    let (ee_fresh, ee_kept) = (fresh - vt, kept - vt);
    assert!(ee_fresh > 0.0, "{fresh} J, vertex–triangle {vt} J");
    // (0.065 J against 0.042 J here: F's weight at the fold is 1, at 2.2° about two thirds.)
    assert!(
        ee_kept > 1.25 * ee_fresh,
        "edge–edge energy with the fold's weight kept: {ee_kept} J against {ee_fresh} J \
         (folded {at_fold} J)"
    );
    // A new step: the weights come from the geometry again, to the bit.
    c.restart_bend_weights();
    let (restarted, pass) = energy(&mut c, &flat);
    assert!(pass);
    assert_eq!(restarted.to_bits(), fresh.to_bits());
}
