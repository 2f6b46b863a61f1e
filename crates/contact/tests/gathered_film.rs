//! `ContactOptions::exclusion_rings`: a wrinkled film gathered in-plane below the gap does not
//! push its own neighbourhood apart, while the layers of a fold still meet.

mod common;
use cleft_contact::{ContactError, ContactOptions, SelfContact, Stiffness};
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
