//! `ContactOptions::exclusion_rings`: a wrinkled film gathered in-plane below the gap does not
//! push its own neighbourhood apart, while the layers of a fold still meet; and
//! `VertexRule::InclusionExclusion` does not push a flat gathered film apart even with every
//! pair but those sharing a node kept.

mod common;
use cleft_contact::{ContactError, ContactOptions, SelfContact, Stiffness, VertexRule};
use common::{folded_sheet, grid};

fn options(exclusion_rings: u8) -> ContactOptions {
    ContactOptions {
        stiffness: Stiffness::Constant(1e4),
        exclusion_rings,
        ..ContactOptions::default()
    }
}

fn pairs(pos: &[[f64; 3]], tris: &[[u32; 3]], gap: f64, rings: u8) -> (usize, usize) {
    let mut c = SelfContact::new(pos.len(), tris, gap, options(rings)).unwrap();
    let mut f = vec![[0.0; 3]; pos.len()];
    let s = c.compute(pos, &mut f).unwrap();
    (s.vertex_triangle_pairs, s.edge_edge_pairs)
}

#[test]
fn a_gathered_film_touches_only_its_near_rings_and_they_can_be_left_out() {
    // 10 cm cells gathered to 2 cm across (x): flat, no fold, but every node is 2 cm from its
    // x-neighbours, within a 3 cm gap of the triangles round them (which do not contain it).
    let gap = 0.03;
    let (pos, tris) = grid(12, 6, 0.1, |u, v| [0.2 * u, v, 0.0]);
    let (vt, _) = pairs(&pos, &tris, gap, 1);
    assert!(
        vt > 50,
        "sharing-a-node rule: {vt} vertex–triangle pairs in a flat film"
    );
    // The nearest triangle with no node within one edge of the vertex is two cells away (4 cm).
    assert_eq!(pairs(&pos, &tris, gap, 2), (0, 0));
    // Gathered to 1 cm with a 2.5 cm gap: the triangles two rings away are 2 cm off, those
    // three rings away 3 cm.
    let (pos, tris) = grid(12, 6, 0.1, |u, v| [0.1 * u, v, 0.0]);
    let gap = 0.025;
    let (vt, _) = pairs(&pos, &tris, gap, 2);
    assert!(vt > 50, "two rings: {vt} vertex–triangle pairs");
    assert_eq!(pairs(&pos, &tris, gap, 3), (0, 0));
}

#[test]
fn inclusion_exclusion_leaves_a_flat_gathered_film_alone_where_ownership_pushes_it_apart() {
    // The gathered films of the test above, every pair but those sharing a node kept
    // (`exclusion_rings` 1). A vertex of a flat film lies in the film itself: seen from it, the
    // film outside its own star is the film less that star, and inclusion–exclusion with the
    // weights of the whole film (an interior edge −1, an interior node +1) counts it as one
    // minus one, zero, as long as the film stays flat (reasoned; this test takes two uniform
    // gatherings). So no force and no energy, to round-off, although hundreds of faces, edges and
    // nodes lie within the gap of some vertex. The ownership rule counts each owned feature
    // once and pushes the gathered film apart (a compression stiffness the tension-field film
    // does not have; `exclusion_rings` docs): its forces show that the film is within the gap
    // of itself, so this check can fail. Weights counted per vertex from the triangles round
    // it that take part (its own star left out) would count the film outside the star as one,
    // and push as the ownership rule does (reasoned, not built).
    for (gathered_to, gap) in [(0.2, 0.03), (0.1, 0.025)] {
        let (pos, tris) = grid(12, 6, 0.1, |u, v| [gathered_to * u, v, 0.0]);
        let run = |rule: VertexRule| {
            let opts = ContactOptions {
                vertex_rule: rule,
                ..options(1)
            };
            let mut c = SelfContact::new(pos.len(), &tris, gap, opts).unwrap();
            let mut f = vec![[0.0; 3]; pos.len()];
            let s = c.compute(&pos, &mut f).unwrap();
            let norm: f64 = f
                .iter()
                .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
                .sum();
            (s.vertex_triangle_pairs, s.energy, norm)
        };
        let (own_pairs, own_energy, own_force) = run(VertexRule::Ownership);
        assert!(
            own_pairs > 100 && own_energy > 10.0 && own_force > 1000.0,
            "ownership, gathered to {gathered_to}: {own_pairs} pairs, {own_energy} J, {own_force} N"
        );
        let (ie_terms, ie_energy, ie_force) = run(VertexRule::InclusionExclusion);
        assert!(ie_terms > 1000, "{ie_terms} inclusion–exclusion terms");
        assert!(
            ie_energy.abs() < 1e-12 * own_energy && ie_force < 1e-9 * own_force,
            "inclusion–exclusion, gathered to {gathered_to}: {ie_energy} J, Σ|f| = {ie_force} N"
        );
    }
}

#[test]
fn the_layers_of_a_fold_still_meet_with_the_near_rings_left_out() {
    // A sheet folded flat, its halves 0.6·gap apart: every upper node over the lower layer.
    let gap = 0.01;
    let (pos, tris) = folded_sheet(10, 8, 0.05, 0.6 * gap, 0.0, 1);
    let (all, _) = pairs(&pos, &tris, gap, 1);
    // Both layers' vertices over the other layer: ≈ 2 × 9 × 9 pairs; leaving out the near
    // rings drops only pairs at the fold line.
    assert!(all > 150, "{all}");
    for rings in [2, 3] {
        let (kept, _) = pairs(&pos, &tris, gap, rings);
        assert!(kept > 130 && kept <= all, "{rings} rings: {kept} of {all}");
    }
}

#[test]
fn exclusion_rings_outside_one_to_three_are_refused() {
    let (pos, tris) = grid(2, 2, 0.1, |u, v| [u, v, 0.0]);
    for rings in [0, 4] {
        let e = SelfContact::new(pos.len(), &tris, 0.01, options(rings)).unwrap_err();
        assert!(
            matches!(
                e,
                ContactError::BadOption {
                    field: "exclusion_rings",
                    ..
                }
            ),
            "{e:?}"
        );
    }
}
