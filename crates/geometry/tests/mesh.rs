//! The mesh builder: counts, symmetry of the tessellation, closedness, cyclic symmetry, the
//! stress-free reference, the sector and its replication, and the lobed volume of REFERENCE.md.

use cleft_geometry::{BalloonMesh, Design, Resolution, build_hull, build_sector};
use std::collections::{HashMap, HashSet};
use std::path::PathBuf;

fn design(name: &str) -> Design {
    Design::load(
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../data/designs")
            .join(format!("{name}.toml")),
    )
    .unwrap()
}

fn res(m: usize, q: usize) -> Resolution {
    Resolution::new(m, q).unwrap()
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn reference_thesis_counts_54400_film_triangles_13600_bars_for_nasa_b1() {
    let mesh = build_hull(&design("nasa-b1"), Resolution::THESIS);
    assert_eq!(mesh.triangles.len(), 54_400);
    assert_eq!(mesh.bars.len(), 13_600);
    assert_eq!(mesh.n_nodes(), 69 * 200 * 2);
    assert_eq!(mesh.bottom_rim.len(), 400);
    assert_eq!(mesh.top_rim.len(), 400);
    assert_eq!(mesh.seams.len(), 200);
    assert_eq!(mesh.lobe_triangles(17).len(), 68 * 4);
}

/// (station, across) of the corners of a triangle of lobe `l`, seam nodes of the next lobe at 2k.
fn grid(mesh: &BalloonMesh, t: usize) -> Vec<(u32, u32)> {
    let l = mesh.triangle_lobe[t];
    let k2 = 2 * mesh.half_lobe_intervals as u32;
    let mut v: Vec<(u32, u32)> = mesh.triangles[t]
        .iter()
        .map(|&n| {
            let n = n as usize;
            (
                mesh.node_station[n],
                if mesh.node_lobe[n] == l {
                    mesh.node_across[n]
                } else {
                    k2
                },
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn tessellation_is_symmetric_about_lobe_centre_line_and_equator() {
    for (m, q) in [(34, 2), (12, 4), (8, 6)] {
        let mesh = build_hull(&design("test-48"), res(m, q));
        let k2 = 2 * mesh.half_lobe_intervals as u32;
        let lobe3: HashSet<Vec<(u32, u32)>> = (0..mesh.triangles.len())
            .filter(|&t| mesh.triangle_lobe[t] == 3)
            .map(|t| grid(&mesh, t))
            .collect();
        assert_eq!(lobe3.len(), 2 * m * q);
        let mirror = |f: &dyn Fn((u32, u32)) -> (u32, u32)| -> HashSet<Vec<(u32, u32)>> {
            lobe3
                .iter()
                .map(|t| {
                    let mut v: Vec<_> = t.iter().map(|&c| f(c)).collect();
                    v.sort();
                    v
                })
                .collect()
        };
        assert_eq!(mirror(&|(i, j)| (i, k2 - j)), lobe3, "centre line {m}x{q}");
        assert_eq!(
            mirror(&|(i, j)| (m as u32 - i, j)),
            lobe3,
            "equator {m}x{q}"
        );
        // and the diagonals alternate from one division to the next (rhombi, not all parallel)
        let slash = |i: u32| {
            lobe3
                .iter()
                .any(|t| t.contains(&(i, 0)) && t.contains(&(i + 1, 1)))
        };
        assert_ne!(slash(0), slash(1));
    }
}

#[test]
fn hull_is_closed_and_consistently_oriented_with_boundary_only_at_the_rims() {
    let mesh = build_hull(&design("test-48"), res(10, 4));
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for t in &mesh.triangles {
        for e in 0..3 {
            *directed.entry((t[e], t[(e + 1) % 3])).or_default() += 1;
        }
    }
    let rim: HashSet<u32> = mesh
        .bottom_rim
        .iter()
        .chain(&mesh.top_rim)
        .copied()
        .collect();
    let mut boundary = 0;
    for (&(a, b), &c) in &directed {
        assert_eq!(c, 1, "edge {a}-{b} used twice in one direction");
        if !directed.contains_key(&(b, a)) {
            assert!(
                rim.contains(&a) && rim.contains(&b),
                "open edge {a}-{b} off the rims"
            );
            boundary += 1;
        }
    }
    assert_eq!(boundary, mesh.bottom_rim.len() + mesh.top_rim.len());
    // outward orientation: the enclosed volume is positive
    assert!(mesh.initial_volume() > 0.0);
}

#[test]
fn built_hull_is_cyclically_symmetric() {
    let d = design("nasa-b4");
    let mesh = build_hull(&d, res(34, 2));
    let theta = 2.0 * std::f64::consts::PI / d.lobes as f64;
    let per_lobe: Vec<Vec<usize>> = (0..d.lobes)
        .map(|l| {
            (0..mesh.n_nodes())
                .filter(|&n| mesh.node_lobe[n] as usize == l)
                .collect()
        })
        .collect();
    let mut worst: f64 = 0.0;
    for l in 0..d.lobes {
        let (s, c) = (-(l as f64) * theta).sin_cos();
        for (a, b) in per_lobe[l].iter().zip(&per_lobe[0]) {
            let p = mesh.nodes[*a];
            worst = worst.max(dist(
                [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]],
                mesh.nodes[*b],
            ));
        }
    }
    assert!(worst < 1e-12 * d.curve.radius, "{worst}");
}

#[test]
fn lobed_reference_is_the_initial_triangle_laid_flat_with_x_meridional() {
    let d = design("nasa-b1");
    let mesh = build_hull(&d, res(34, 4));
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let r = mesh.reference[t];
        for e in 0..3 {
            let (a, b) = (e, (e + 1) % 3);
            let l3 = dist(mesh.nodes[tri[a] as usize], mesh.nodes[tri[b] as usize]);
            let l2 = ((r[a][0] - r[b][0]).powi(2) + (r[a][1] - r[b][1]).powi(2)).sqrt();
            assert!((l3 - l2).abs() < 1e-12 * l3.max(1e-3), "triangle {t}");
        }
        let area = 0.5
            * ((r[1][0] - r[0][0]) * (r[2][1] - r[0][1])
                - (r[2][0] - r[0][0]) * (r[1][1] - r[0][1]));
        assert!(area > 0.0, "triangle {t} has a reflected reference");
    }
    // x is meridional: a triangle's edge along a seam (same across index, next station) is ±x
    let t = (0..mesh.triangles.len())
        .find(|&t| {
            let g = grid(&mesh, t);
            g[0].1 == 0 && g[1].1 == 0
        })
        .unwrap();
    let tri = mesh.triangles[t];
    let r = mesh.reference[t];
    let seam: Vec<usize> = (0..3)
        .filter(|&a| {
            mesh.node_across[tri[a] as usize] == 0
                && mesh.node_lobe[tri[a] as usize] == mesh.triangle_lobe[t]
        })
        .collect();
    let dy = r[seam[1]][1] - r[seam[0]][1];
    let dx = r[seam[1]][0] - r[seam[0]][0];
    // (x is the meridian at the centroid, a sixth of the lobe from the seam: nearly parallel)
    assert!(
        dx > 0.0 && dy.abs() < 2e-2 * dx,
        "seam edge not along x: {dx} {dy}"
    );
}

#[test]
fn flat_pattern_reference_has_the_gore_widths() {
    let text = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/designs/nasa-b4.toml"),
    )
    .unwrap();
    let d = Design::from_toml_str(
        &text.replace(
            "r_fit_m = 0.406",
            "r_fit_m = 0.406\nreference = \"flat-pattern\"",
        ),
        "b4-flat",
    )
    .unwrap();
    let mesh = build_hull(&d, res(68, 2));
    // the flat gore area is ∫ d(s) ds over the film (trapezoid over the stations)
    let (sb, st) = d.film_range();
    let h = (st - sb) / 68.0;
    let trap: f64 = (0..68)
        .map(|i| {
            0.5 * h * (d.gore_width(sb + i as f64 * h) + d.gore_width(sb + (i + 1) as f64 * h))
        })
        .sum();
    assert!((mesh.reference_area() / d.lobes as f64 / trap - 1.0).abs() < 1e-12);
    // it is longer in the crown than the lobed reference (the naive gore pre-strains the crown)
    let lobed = build_hull(&design("nasa-b4"), res(68, 2));
    assert!(mesh.reference_area() > lobed.reference_area());
}

#[test]
fn sector_replicates_to_the_hull_and_has_the_hull_volume() {
    let d = design("test-48");
    let r = res(12, 4);
    let sm = build_sector(&d, r);
    let rep = sm.replicate(&sm.sector.nodes);
    for (a, b) in rep.iter().zip(&sm.hull.nodes) {
        assert!(dist(*a, *b) < 1e-12 * d.curve.radius);
    }
    let vs = sm.sector.initial_volume();
    let vh = sm.hull.initial_volume();
    assert!((vs / vh - 1.0).abs() < 1e-12, "{vs} {vh}");
    assert_eq!(
        sm.sector.triangles.len() * 2 * d.lobes,
        sm.hull.triangles.len()
    );
    assert_eq!(sm.sector.tendon_share, 0.5);
    // every flagged node lies on its mirror plane; seam and crown nodes are flagged
    for (n, p) in sm.sector.nodes.iter().enumerate() {
        let j = sm.sector.node_across[n] as usize;
        match sm.sector.mirror_normal[n] {
            Some(nv) => assert!((p[0] * nv[0] + p[1] * nv[1] + p[2] * nv[2]).abs() < 1e-12),
            None => assert!(j > 0 && j < sm.sector.half_lobe_intervals),
        }
    }
    // each sector triangle appears in the hull (lobe 0)
    let hull: HashSet<[u32; 3]> = sm
        .hull
        .triangles
        .iter()
        .map(|t| {
            let mut t = *t;
            t.sort();
            t
        })
        .collect();
    for t in &sm.sector.triangles {
        let mut h = t.map(|n| {
            sm.image
                .iter()
                .position(|im| im.sector_node == n && im.lobe == 0 && !im.mirrored)
                .unwrap() as u32
        });
        h.sort();
        assert!(hull.contains(&h));
    }
}

#[test]
fn rims_are_at_the_fitting_radius_and_sets_work() {
    let d = design("test-48");
    let mesh = build_hull(&d, res(34, 2));
    for &n in mesh.bottom_rim.iter().chain(&mesh.top_rim) {
        if mesh.node_across[n as usize] == 0 {
            let p = mesh.nodes[n as usize];
            assert!(((p[0] * p[0] + p[1] * p[1]).sqrt() - d.r_fit).abs() < 1e-12);
        }
    }
    let zeq = d.curve.half_height();
    // the equator station (17 of 34) sits at z_eq; below it are stations 0..16 = 17 of 35
    assert_eq!(
        mesh.nodes_below(&mesh.nodes, zeq - 1e-9).len() * 35,
        mesh.n_nodes() * 17
    );
    assert_eq!(
        mesh.triangles_below(&mesh.nodes, zeq).len() * 2,
        mesh.triangles.len()
    );
    let p = mesh.nodes[1234];
    let patch = mesh.patch_around(&mesh.nodes, p, 0.2);
    assert!(patch.contains(&1234) && patch.len() > 3);
    assert!(
        patch
            .iter()
            .all(|&n| dist(mesh.nodes[n as usize], p) <= 0.2)
    );
    assert_eq!(mesh.seam_nodes().len(), 48 * 35);
}

/// Volume of the unstrained lobed hull (divergence theorem, fitting discs included) converges
/// towards REFERENCE.md's fine-mesh values: CA 98.1° 6876.9 m³, CR 0.284 m 6856.2 m³; the thesis
/// mesh (2 triangles across half a lobe) is about 30 m³ low.
#[test]
fn reference_unstrained_nasa_b1_hull_volume_converges_to_6876_9_ca_and_6856_2_cr() {
    let b1 = design("nasa-b1");
    for (d, target) in [
        (b1.clone(), 6876.9),
        (b1.with_alternative("constant-radius").unwrap(), 6856.2),
    ] {
        let v = |m, q| build_hull(&d, res(m, q)).initial_volume();
        let seq = [v(34, 2), v(68, 2), v(68, 4), v(136, 8), v(272, 16)];
        assert!(seq.windows(2).all(|w| w[0] < w[1]), "{seq:?}");
        let v136_16 = v(136, 16);
        // Richardson: errors ∝ 1/m² and 1/q², halving each removes 3/4 of it
        let extrapolated = seq[4] + (seq[4] - v136_16) / 3.0 + (v136_16 - seq[3]) / 3.0;
        assert!(
            (seq[4] / target - 1.0).abs() < 2e-4,
            "{} vs {target}",
            seq[4]
        );
        assert!(
            (extrapolated / target - 1.0).abs() < 2e-4,
            "{extrapolated} vs {target}"
        );
        let deficit = target - seq[1];
        assert!(
            deficit > 20.0 && deficit < 40.0,
            "thesis mesh deficit {deficit}"
        );
    }
}

/// The hull numbers its triangles and bars division by division, as its nodes (build.rs,
/// "numbering"): the lowest station of each element never falls along the index, and every
/// lobe's row `i` comes before any lobe's row `i + 1`. The solver's node gather reads each
/// node's elements in index order, and this keeps them a few records apart (a node's triangles
/// within two rows of the hull) instead of a lobe's block apart.
#[test]
fn hull_numbers_triangles_and_bars_division_by_division() {
    let mesh = build_hull(&design("nasa-b1"), res(8, 2));
    let low = |nodes: &[u32]| {
        nodes
            .iter()
            .map(|&n| mesh.node_station[n as usize])
            .min()
            .unwrap()
    };
    let tri_rows: Vec<u32> = mesh.triangles.iter().map(|t| low(t)).collect();
    let bar_rows: Vec<u32> = mesh.bars.iter().map(|b| low(b)).collect();
    assert!(
        tri_rows.windows(2).all(|w| w[0] <= w[1]),
        "triangle rows out of order"
    );
    assert!(
        bar_rows.windows(2).all(|w| w[0] <= w[1]),
        "bar rows out of order"
    );
    let per_row = mesh.triangles.len() / mesh.divisions;
    for (t, &row) in tri_rows.iter().enumerate() {
        assert_eq!(row as usize, t / per_row, "triangle {t}");
    }
    // a node's triangles lie within the two rows it borders
    let mut span: HashMap<u32, (usize, usize)> = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for &n in tri {
            let e = span.entry(n).or_insert((t, t));
            e.0 = e.0.min(t);
            e.1 = e.1.max(t);
        }
    }
    assert!(span.values().all(|&(a, b)| b - a < 2 * per_row));
}
