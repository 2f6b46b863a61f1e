//! The balloon mesh as plain data (no solver types): nodes, film triangles with their stress-free
//! 2-D reference, tendon bars, fitting rims, and the node/element sets the procedures use.
//!
//! Built by [`crate::build`]. The same type holds the full hull and the half-lobe sector; for a
//! sector, [`BalloonMesh::copies`] is `2n`, tendon bars on the seam plane carry
//! [`BalloonMesh::tendon_share`] = ½ of a tendon, and [`BalloonMesh::mirror_normal`] names the
//! mirror plane each node lies on.

/// A 3-D point or vector.
pub type Vec3 = [f64; 3];

/// Which end fitting.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fitting {
    /// The bottom (nadir) fitting.
    Bottom,
    /// The top (apex) fitting.
    Top,
}

/// The membrane mesh of a balloon (or of a symmetric sector of it).
#[derive(Debug, Clone)]
pub struct BalloonMesh {
    /// Number of lobes of the balloon (also for a sector).
    pub lobes: usize,
    /// Divisions along the gore `m`.
    pub divisions: usize,
    /// Node intervals across half a lobe `k` (`q = 2k` triangles across half a lobe per division).
    pub half_lobe_intervals: usize,
    /// Initial node positions on the lobed shape (m).
    pub nodes: Vec<Vec3>,
    /// Station index `i ∈ 0..=m` of each node (0 at the bottom rim).
    pub node_station: Vec<u32>,
    /// Lobe index of each node (seam nodes belong to the lobe on their +θ side).
    pub node_lobe: Vec<u32>,
    /// Position across the lobe `j ∈ 0..2k` (0 on the seam, `k` on the lobe centre line).
    pub node_across: Vec<u32>,
    /// Arc length `s` along the tendon from the nadir of each node's station (m).
    pub node_s: Vec<f64>,
    /// Film triangles, counter-clockwise seen from outside (outward normal).
    pub triangles: Vec<[u32; 3]>,
    /// Reference (stress-free) 2-D coordinates of each triangle's nodes; the x axis is the
    /// meridional direction (up the gore), y completes a right-handed frame with the outward normal.
    pub reference: Vec<[[f64; 2]; 3]>,
    /// Lobe index of each triangle.
    pub triangle_lobe: Vec<u32>,
    /// Tendon bars (node pairs, bottom to top).
    pub bars: Vec<[u32; 2]>,
    /// Reference (unstressed) length of each bar = its initial length (m).
    pub bar_length: Vec<f64>,
    /// Seam index of each bar.
    pub bar_seam: Vec<u32>,
    /// Node ids of each seam (the tendon), bottom to top.
    pub seams: Vec<Vec<u32>>,
    /// Fraction of a tendon's stiffness and mass that each bar carries: 1 on the full hull,
    /// ½ in a half-lobe sector (the seam lies on a mirror plane shared by two sectors).
    pub tendon_share: f64,
    /// How many copies of this mesh make the full hull (1, or `2n` for a half-lobe sector); a
    /// sector carries `1/copies` of each fitting's mass and load.
    pub copies: usize,
    /// Rim nodes of the bottom fitting, in increasing angle.
    pub bottom_rim: Vec<u32>,
    /// Rim nodes of the top fitting, in increasing angle.
    pub top_rim: Vec<u32>,
    /// Initial centre of the bottom fitting disc (on the axis, at the tendon rim height).
    pub bottom_centre: Vec3,
    /// Initial centre of the top fitting disc.
    pub top_centre: Vec3,
    /// Fitting radius (m).
    pub fitting_radius: f64,
    /// Per node: the unit normal of the mirror plane it lies on (sector only; `None` elsewhere).
    pub mirror_normal: Vec<Option<Vec3>>,
    /// Whether the rims close all the way round (full hull) or span a sector only.
    pub closed_rims: bool,
}

pub(crate) fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub(crate) fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub(crate) fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
pub(crate) fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// Signed volume of the tetrahedron (origin, a, b, c): `a·(b×c)/6`.
pub fn tet_volume(a: Vec3, b: Vec3, c: Vec3) -> f64 {
    dot(a, cross(b, c)) / 6.0
}

impl BalloonMesh {
    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Rim nodes of a fitting.
    pub fn rim(&self, f: Fitting) -> &[u32] {
        match f {
            Fitting::Bottom => &self.bottom_rim,
            Fitting::Top => &self.top_rim,
        }
    }

    /// The fitting disc as a fan of triangles `(centre, a, b)` over consecutive rim nodes, oriented
    /// outward (down at the bottom, up at the top). `None` stands for the disc centre.
    pub fn fitting_fan(&self, f: Fitting) -> Vec<[u32; 2]> {
        let rim = self.rim(f);
        let n = rim.len();
        let edges = if self.closed_rims { n } else { n - 1 };
        (0..edges)
            .map(|a| {
                let (p, q) = (rim[a], rim[(a + 1) % n]);
                match f {
                    Fitting::Bottom => [q, p],
                    Fitting::Top => [p, q],
                }
            })
            .collect()
    }

    /// Enclosed volume by the divergence theorem over the film triangles and the two fitting
    /// discs (fans from the given disc centres), `V = Σ a·(b×c)/6` about the origin; for a sector
    /// (whose mirror planes contain the axis and so add nothing) multiply by [`Self::copies`]
    /// for the hull. `positions` are the current node positions.
    pub fn enclosed_volume(
        &self,
        positions: &[Vec3],
        bottom_centre: Vec3,
        top_centre: Vec3,
    ) -> f64 {
        let mut v = 0.0;
        for t in &self.triangles {
            v += tet_volume(
                positions[t[0] as usize],
                positions[t[1] as usize],
                positions[t[2] as usize],
            );
        }
        for (f, c) in [(Fitting::Bottom, bottom_centre), (Fitting::Top, top_centre)] {
            for [a, b] in self.fitting_fan(f) {
                v += tet_volume(c, positions[a as usize], positions[b as usize]);
            }
        }
        v
    }

    /// Volume of the initial (unstrained) shape, for the whole hull.
    pub fn initial_volume(&self) -> f64 {
        self.enclosed_volume(&self.nodes, self.bottom_centre, self.top_centre) * self.copies as f64
    }

    /// Film area of the reference configuration (sum of the flat reference triangles).
    pub fn reference_area(&self) -> f64 {
        self.reference
            .iter()
            .map(|r| {
                0.5 * ((r[1][0] - r[0][0]) * (r[2][1] - r[0][1])
                    - (r[2][0] - r[0][0]) * (r[1][1] - r[0][1]))
            })
            .sum()
    }

    /// Triangles of lobe `l`.
    pub fn lobe_triangles(&self, l: usize) -> Vec<u32> {
        (0..self.triangles.len() as u32)
            .filter(|&t| self.triangle_lobe[t as usize] == l as u32)
            .collect()
    }

    /// Nodes with `z < height` in `positions`.
    pub fn nodes_below(&self, positions: &[Vec3], height: f64) -> Vec<u32> {
        (0..positions.len() as u32)
            .filter(|&i| positions[i as usize][2] < height)
            .collect()
    }

    /// Triangles whose centroid has `z < height` in `positions`.
    pub fn triangles_below(&self, positions: &[Vec3], height: f64) -> Vec<u32> {
        (0..self.triangles.len() as u32)
            .filter(|&t| {
                let tr = self.triangles[t as usize];
                tr.iter().map(|&i| positions[i as usize][2]).sum::<f64>() / 3.0 < height
            })
            .collect()
    }

    /// The node nearest to `point`.
    pub fn nearest_node(&self, positions: &[Vec3], point: Vec3) -> u32 {
        let mut best = (f64::INFINITY, 0u32);
        for (i, p) in positions.iter().enumerate() {
            let d = norm(sub(*p, point));
            if d < best.0 {
                best = (d, i as u32);
            }
        }
        best.1
    }

    /// A small patch around `point`: every node within `radius` of it, and at least the nearest
    /// node (so a pin never comes out empty).
    pub fn patch_around(&self, positions: &[Vec3], point: Vec3, radius: f64) -> Vec<u32> {
        let mut v: Vec<u32> = (0..positions.len() as u32)
            .filter(|&i| norm(sub(positions[i as usize], point)) <= radius)
            .collect();
        if v.is_empty() {
            v.push(self.nearest_node(positions, point));
        }
        v
    }

    /// Nodes on any seam (tendon nodes).
    pub fn seam_nodes(&self) -> Vec<u32> {
        let mut v: Vec<u32> = self.seams.iter().flatten().copied().collect();
        v.sort_unstable();
        v.dedup();
        v
    }
}
