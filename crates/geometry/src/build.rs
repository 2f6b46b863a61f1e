//! The mesh builder (PHYSICS.md §2.3): a design and a resolution to a [`BalloonMesh`], for the
//! full hull or for the half-lobe sector between the mirror plane through seam 0 and the one
//! through the crown of lobe 0.
//!
//! Stations `s_i = s_b + i·(s_t − s_b)/m`, `i = 0..=m`, between the fitting rims (`r(s_b) = r_fit`).
//! Across a lobe the nodes sit at equal arc-length fractions `f = j/(2k)`, `j = 0..2k`.
//! Each cell (quad) `(i, j)` of a lobe is split along one diagonal, "/" (`(i,j)–(i+1,j+1)`) or
//! "\"; with the mirror index `j' = j` for `j < k`, `2k−1−j` otherwise,
//!
//! ```text
//! "/"  ⇔  (i + j' even)  XOR  (j ≥ k)
//! ```
//!
//! which alternates the diagonals like a rhombus (diamond) tessellation and flips them across the
//! lobe centre line (`j → 2k−1−j`) and across the equator (`i → m−1−i`, `m` even), so every lobe
//! is mirror-symmetric about both.
//!
//! Numbering: nodes station by station (`i`), within a station lobe by lobe (`l`), then across
//! the lobe (`j`); film triangles and tendon bars the same way, division by division (the cells
//! of row `i` of every lobe, then row `i + 1`). So the solver's element pass reads the corner
//! positions of two neighbouring stations, and its node gather (each node sums its triangles and
//! bar ends in index order) reads element forces written a few records apart. Numbered lobe by
//! lobe instead (until 2026-12-23), the gather jumped from lobe to lobe by a lobe's whole block of
//! triangles, and by a seam's whole run of bars; on the 54 400-triangle hull the new numbering
//! takes about a fifth off the element force stage (two threads; 9% with one;
//! docs/PERFORMANCE.md, "Solver loop", item 7).
//!
//! Reference configuration: by default each triangle's initial 3-D shape laid flat in a frame whose
//! x axis is the meridional direction (the projection of `∂P/∂s` on the triangle plane), so the
//! initial shape is stress-free; optionally the flat gore `(s, −w)` of the design's widths.

use crate::design::{Design, ReferenceShape};
use crate::lobe_surface::LobeSurface;
use crate::mesh::{BalloonMesh, Vec3, cross, dot, norm, sub};
use crate::resolution::Resolution;

/// Builds the full-hull mesh.
pub fn build_hull(design: &Design, res: Resolution) -> BalloonMesh {
    build(design, res, false)
}

/// Builds the half-lobe sector mesh with its map to the full hull.
pub fn build_sector(design: &Design, res: Resolution) -> SectorMesh {
    let sector = build(design, res, true);
    let hull = build(design, res, false);
    let k = res.half_lobe_intervals() as u32;
    let image = (0..hull.n_nodes())
        .map(|g| {
            let (i, l, j) = (hull.node_station[g], hull.node_lobe[g], hull.node_across[g]);
            let (js, mirrored) = if j <= k {
                (j, false)
            } else {
                (2 * k - j, true)
            };
            NodeImage {
                sector_node: i * (k + 1) + js,
                lobe: l,
                mirrored,
            }
        })
        .collect();
    SectorMesh {
        sector,
        hull,
        image,
    }
}

/// Where a full-hull node comes from in the sector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NodeImage {
    /// Node of the sector.
    pub sector_node: u32,
    /// Rotate by `lobe·θ` about the z axis ...
    pub lobe: u32,
    /// ... after mirroring across the crown plane of lobe 0 (angle `θ/2`) if set.
    pub mirrored: bool,
}

/// A half-lobe sector, the full hull of the same construction, and the map between them.
#[derive(Debug, Clone)]
pub struct SectorMesh {
    /// The sector: lobe 0, from the seam (`j = 0`, mirror plane at angle 0) to the crown
    /// (`j = k`, mirror plane at `θ/2`).
    pub sector: BalloonMesh,
    /// The full hull built from the same design and resolution.
    pub hull: BalloonMesh,
    /// For each hull node, the sector node and the symmetry operation that gives it.
    pub image: Vec<NodeImage>,
}

impl SectorMesh {
    /// Full-hull node positions from sector node positions, by rotation and mirroring.
    pub fn replicate(&self, sector_positions: &[Vec3]) -> Vec<Vec3> {
        let theta = 2.0 * std::f64::consts::PI / self.hull.lobes as f64;
        let (sm, cm) = theta.sin_cos(); // mirror across the plane at θ/2: φ → θ − φ
        self.image
            .iter()
            .map(|im| {
                let mut p = sector_positions[im.sector_node as usize];
                if im.mirrored {
                    // reflection across the line at angle β = θ/2: [[cos 2β, sin 2β], [sin 2β, −cos 2β]]
                    p = [cm * p[0] + sm * p[1], sm * p[0] - cm * p[1], p[2]];
                }
                let (s, c) = (im.lobe as f64 * theta).sin_cos();
                [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]]
            })
            .collect()
    }
}

fn build(design: &Design, res: Resolution, sector: bool) -> BalloonMesh {
    let n = design.lobes;
    let m = res.divisions;
    let k = res.half_lobe_intervals();
    let surf = LobeSurface::new(design);
    let theta = surf.theta();
    let (sb, st) = design.film_range();
    let station = |i: usize| sb + (st - sb) * i as f64 / m as f64;
    let per_station = if sector { k + 1 } else { n * 2 * k };
    let lobes = if sector { 1 } else { n };
    let id = |i: usize, l: usize, j: usize| -> u32 {
        if sector {
            (i * (k + 1) + j) as u32
        } else {
            (i * per_station + (l * 2 * k + j) % per_station) as u32
        }
    };
    let f_of = |j: usize| j as f64 / (2 * k) as f64;

    let mut mesh = BalloonMesh {
        lobes: n,
        divisions: m,
        half_lobe_intervals: k,
        nodes: Vec::with_capacity((m + 1) * per_station),
        node_station: vec![],
        node_lobe: vec![],
        node_across: vec![],
        node_s: vec![],
        triangles: vec![],
        reference: vec![],
        triangle_lobe: vec![],
        bars: vec![],
        bar_length: vec![],
        bar_seam: vec![],
        seams: vec![],
        tendon_share: if sector { 0.5 } else { 1.0 },
        copies: if sector { 2 * n } else { 1 },
        bottom_rim: vec![],
        top_rim: vec![],
        bottom_centre: [0.0, 0.0, design.curve.z(sb)],
        top_centre: [0.0, 0.0, design.curve.z(st)],
        fitting_radius: design.r_fit,
        mirror_normal: vec![],
        closed_rims: !sector,
    };
    let seam_plane = [0.0, 1.0, 0.0];
    let crown_plane = [-(0.5 * theta).sin(), (0.5 * theta).cos(), 0.0];
    // Lobe 0's nodes at each station; lobe l is lobe 0 rotated by lθ (exactly cyclic).
    let jn = if sector { k + 1 } else { 2 * k };
    for i in 0..=m {
        let s = station(i);
        let base: Vec<Vec3> = (0..jn)
            .map(|j| {
                if j == 0 {
                    surf.tendon_point(s, 0)
                } else {
                    surf.point(s, f_of(j), 0)
                }
            })
            .collect();
        for l in 0..lobes {
            let (sl, cl) = (l as f64 * theta).sin_cos();
            for (j, p) in base.iter().enumerate() {
                debug_assert_eq!(id(i, l, j) as usize, mesh.nodes.len());
                mesh.nodes.push(if l == 0 {
                    *p
                } else {
                    [cl * p[0] - sl * p[1], sl * p[0] + cl * p[1], p[2]]
                });
                mesh.node_station.push(i as u32);
                mesh.node_lobe.push(l as u32);
                mesh.node_across.push(j as u32);
                mesh.node_s.push(s);
                mesh.mirror_normal.push(match (sector, j) {
                    (true, 0) => Some(seam_plane),
                    (true, j) if j == k => Some(crown_plane),
                    _ => None,
                });
            }
        }
    }
    let cells = if sector { k } else { 2 * k };
    let flat = design.reference == ReferenceShape::FlatPattern;
    // The reference shape of a triangle is the same in every lobe: compute it in lobe 0.
    let mut lobe0_reference = Vec::with_capacity(2 * m * cells);
    for i in 0..m {
        for j in 0..cells {
            for t in cell_triangles(i, j, k) {
                let ids = t.map(|(ii, jj)| id(ii, 0, jj));
                lobe0_reference.push(if flat {
                    flat_reference(design, &t, station, f_of)
                } else {
                    lobed_reference(&surf, &t, &ids, &mesh.nodes, 0, station, f_of)
                });
            }
        }
    }
    // Triangles and bars are numbered division by division, like the nodes (module docs,
    // "numbering"): row i of every lobe, then row i + 1.
    for i in 0..m {
        for l in 0..lobes {
            for j in 0..cells {
                for (q, t) in cell_triangles(i, j, k).into_iter().enumerate() {
                    mesh.triangles.push(t.map(|(ii, jj)| id(ii, l, jj)));
                    mesh.reference
                        .push(lobe0_reference[(i * cells + j) * 2 + q]);
                    mesh.triangle_lobe.push(l as u32);
                }
            }
        }
    }
    for l in 0..lobes {
        mesh.seams.push((0..=m).map(|i| id(i, l, 0)).collect());
    }
    for i in 0..m {
        for (l, seam) in mesh.seams.iter().enumerate() {
            let (a, b) = (seam[i], seam[i + 1]);
            mesh.bars.push([a, b]);
            mesh.bar_length
                .push(norm(sub(mesh.nodes[b as usize], mesh.nodes[a as usize])));
            mesh.bar_seam.push(l as u32);
        }
    }
    mesh.bottom_rim = (0..per_station as u32).collect();
    mesh.top_rim = (0..per_station as u32)
        .map(|j| (m * per_station) as u32 + j)
        .collect();
    mesh
}

/// The two triangles of cell `(i, j)` as `(station, across)` corners, counter-clockwise from
/// outside; the diagonal rule of the module docs.
fn cell_triangles(i: usize, j: usize, k: usize) -> [[(usize, usize); 3]; 2] {
    let jm = if j < k { j } else { 2 * k - 1 - j };
    let slash = (i + jm).is_multiple_of(2) ^ (j >= k);
    let (a, b, c, d) = ((i, j), (i, j + 1), (i + 1, j + 1), (i + 1, j));
    if slash {
        [[a, b, c], [a, c, d]]
    } else {
        [[a, b, d], [b, c, d]]
    }
}

/// The initial triangle laid flat, x along the meridian.
fn lobed_reference(
    surf: &LobeSurface,
    t: &[(usize, usize); 3],
    ids: &[u32; 3],
    nodes: &[Vec3],
    lobe: usize,
    station: impl Fn(usize) -> f64,
    f_of: impl Fn(usize) -> f64,
) -> [[f64; 2]; 3] {
    let p = ids.map(|i| nodes[i as usize]);
    let nrm = cross(sub(p[1], p[0]), sub(p[2], p[0]));
    let nn = norm(nrm);
    let nrm = [nrm[0] / nn, nrm[1] / nn, nrm[2] / nn];
    let sc = t.iter().map(|&(i, _)| station(i)).sum::<f64>() / 3.0;
    let fc = t.iter().map(|&(_, j)| f_of(j)).sum::<f64>() / 3.0;
    let h = 1e-6 * surf.design.curve.length();
    let d = sub(surf.point(sc + h, fc, lobe), surf.point(sc - h, fc, lobe));
    let dn = dot(d, nrm);
    let e = [d[0] - dn * nrm[0], d[1] - dn * nrm[1], d[2] - dn * nrm[2]];
    let en = norm(e);
    let ex = [e[0] / en, e[1] / en, e[2] / en];
    let ey = cross(nrm, ex);
    p.map(|q| {
        let r = sub(q, p[0]);
        [dot(r, ex), dot(r, ey)]
    })
}

/// The flat gore: `x = s`, `y = −w`, `w = (f − ½)·d(s)`.
fn flat_reference(
    design: &Design,
    t: &[(usize, usize); 3],
    station: impl Fn(usize) -> f64,
    f_of: impl Fn(usize) -> f64,
) -> [[f64; 2]; 3] {
    let xy = t.map(|(i, j)| {
        let s = station(i);
        [s, -(f_of(j) - 0.5) * design.gore_width(s)]
    });
    xy.map(|q| [q[0] - xy[0][0], q[1] - xy[0][1]])
}
