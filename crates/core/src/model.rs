//! The static model: nodes, film triangles, bars, lumped masses, rigid bodies and named sets,
//! stored as struct-of-arrays with indices (no pointers). Everything that changes during a run
//! lives in [`crate::State`].
//!
//! Build one with [`ModelBuilder`]; `build()` validates it (degenerate triangles and bars, bad
//! node indices, bad parameters) and precomputes what the element kernels need: per triangle the
//! inverse reference edge matrix `Dm⁻¹`, the shape-function gradients `∇N_a` and the reference area
//! `A0`; the lumped masses; and the node → element incidence (CSR) used by the deterministic
//! parallel gather.

use std::collections::BTreeMap;

use crate::error::{CoreError, Result};
use crate::materials::{Cable, FilmLaw, LawInput, MembraneLaw, StrainHistory};
use crate::rigid::RigidBody;

/// A film material section: law, thickness, density.
#[derive(Clone, Debug)]
pub struct FilmSection {
    /// The constitutive law (strains in the triangle's reference axes = material axes).
    pub law: FilmLaw,
    /// Thickness `t`, m.
    pub thickness: f64,
    /// Density `ρ`, kg/m³.
    pub density: f64,
    /// Upper bound of the plane-stress stiffness matrix `C` (Pa, Voigt `(11, 22, 12)` with
    /// engineering shear), used for the stable time step and the fictitious masses. By default
    /// [`probe_stiffness`] measures it from the law; override it with [`FilmSection::with_stiffness`].
    pub stiffness: [[f64; 3]; 3],
    /// Largest plane-wave modulus over all directions, Pa (cached from
    /// [`FilmLaw::wave_modulus`]; at least `max(C11, C22)` of `stiffness`).
    pub wave: f64,
}

impl FilmSection {
    /// A section whose stiffness bound is probed from the law.
    pub fn new(law: FilmLaw, thickness: f64, density: f64) -> Self {
        let stiffness = probe_stiffness(&law);
        let wave = law.wave_modulus().max(stiffness[0][0]).max(stiffness[1][1]);
        FilmSection {
            law,
            thickness,
            density,
            stiffness,
            wave,
        }
    }

    /// Replace the probed stiffness bound.
    pub fn with_stiffness(mut self, c: [[f64; 3]; 3]) -> Self {
        self.stiffness = c;
        self.wave = self.law.wave_modulus().max(c[0][0]).max(c[1][1]);
        self
    }

    /// The plane-wave modulus `M`: `E/(1−ν²)` for an isotropic film, so the dilatational wave
    /// speed is `c_d = √(M/ρ)` (PROCEDURES.md §0).
    #[inline]
    pub fn wave_modulus(&self) -> f64 {
        self.wave
    }
}

/// The taut (unwrinkled) tangent of a law by central differences about a small equibiaxial
/// pre-strain `E = (1e-4, 1e-4, 0)` at `t = 0` with no history. Equibiaxial tension is taut for
/// every criterion, and `t = 0` is the stiffest instant of a viscoelastic film (instantaneous
/// compliance `D0`), so this bounds the stiffness over the whole run. Entries are clamped to be
/// symmetric (mean of `C_ij` and `C_ji`).
pub fn probe_stiffness(law: &FilmLaw) -> [[f64; 3]; 3] {
    let e0 = [1e-4, 1e-4, 0.0];
    let h = 1e-6;
    let hist = StrainHistory::default();
    let mut c = [[0.0; 3]; 3];
    for j in 0..3 {
        let mut ep = e0;
        let mut em = e0;
        ep[j] += h;
        em[j] -= h;
        let sp = law
            .respond(&LawInput {
                strain: ep,
                time: 0.0,
                history: &hist,
            })
            .stress;
        let sm = law
            .respond(&LawInput {
                strain: em,
                time: 0.0,
                history: &hist,
            })
            .stress;
        for i in 0..3 {
            c[i][j] = (sp[i] - sm[i]) / (2.0 * h);
        }
    }
    for i in 0..3 {
        for j in 0..i {
            let m = 0.5 * (c[i][j] + c[j][i]);
            c[i][j] = m;
            c[j][i] = m;
        }
    }
    c
}

/// A tendon type: axial stiffness law and mass per length.
#[derive(Clone, Copy, Debug)]
pub struct Tendon {
    /// No-compression axial law (`EA`).
    pub cable: Cable,
    /// Mass per unit length `μ`, kg/m.
    pub mass_per_length: f64,
}

/// Film triangles (struct-of-arrays).
#[derive(Clone, Debug, Default)]
pub struct Triangles {
    /// Node indices, counter-clockwise in the reference frame.
    pub nodes: Vec<[u32; 3]>,
    /// Reference 2-D coordinates of the three corners in the element's material frame.
    pub ref_xy: Vec<[[f64; 2]; 3]>,
    /// `Dm⁻¹`, with `Dm = [X2 − X1, X3 − X1]` (2×2, columns), row-major.
    pub dm_inv: Vec<[[f64; 2]; 2]>,
    /// `∇N_a` (reference frame) of the three corners.
    pub grad: Vec<[[f64; 2]; 3]>,
    /// Reference area `A0`, m².
    pub area0: Vec<f64>,
    /// Index into [`Model::films`].
    pub section: Vec<u32>,
    /// Smallest altitude of the reference triangle, m (the `L_e` of the stable time step).
    pub height: Vec<f64>,
}

/// Bars (tendons), struct-of-arrays.
#[derive(Clone, Debug, Default)]
pub struct Bars {
    /// The two nodes.
    pub nodes: Vec<[u32; 2]>,
    /// Unstressed length `L0`, m.
    pub l0: Vec<f64>,
    /// Index into [`Model::tendons`].
    pub tendon: Vec<u32>,
}

/// One entry of the node → element incidence: which element buffer slot feeds this node.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Incidence {
    /// Element index (triangle or bar, see `kind`).
    pub element: u32,
    /// Local corner (0..3 for a triangle, 0..2 for a bar).
    pub local: u8,
    /// 0 = film triangle, 1 = bar.
    pub kind: u8,
}

/// Node → element incidence in CSR form, in a fixed order (all triangles by index, then all bars),
/// so the per-node sums are the same bits whatever the thread count.
///
/// The same incidence is also stored split by kind as flat slot indices (`3·triangle + corner`,
/// `2·bar + end`, in the order of `entries`), which is what the hot gathers read: one `u32` per
/// corner into a contiguous corner-force buffer, and no branch on the kind.
#[derive(Clone, Debug, Default)]
pub struct NodeIncidence {
    /// `offsets[n]..offsets[n + 1]` indexes `entries` for node `n`.
    pub offsets: Vec<u32>,
    /// The entries.
    pub entries: Vec<Incidence>,
    /// `corner_offsets[n]..corner_offsets[n + 1]` indexes `corners` for node `n`.
    pub corner_offsets: Vec<u32>,
    /// Triangle corners at each node as `3·triangle + local corner`.
    pub corners: Vec<u32>,
    /// `end_offsets[n]..end_offsets[n + 1]` indexes `ends` for node `n`.
    pub end_offsets: Vec<u32>,
    /// Bar ends at each node as `2·bar + local end`.
    pub ends: Vec<u32>,
}

impl NodeIncidence {
    /// The entries of one node.
    #[inline]
    pub fn of(&self, node: usize) -> &[Incidence] {
        &self.entries[self.offsets[node] as usize..self.offsets[node + 1] as usize]
    }
    /// The triangle-corner slots (`3·triangle + corner`) of one node, in incidence order.
    #[inline]
    pub fn corners_of(&self, node: usize) -> &[u32] {
        &self.corners[self.corner_offsets[node] as usize..self.corner_offsets[node + 1] as usize]
    }
    /// The bar-end slots (`2·bar + end`) of one node, in incidence order.
    #[inline]
    pub fn ends_of(&self, node: usize) -> &[u32] {
        &self.ends[self.end_offsets[node] as usize..self.end_offsets[node + 1] as usize]
    }
}

/// The static model.
#[derive(Clone, Debug)]
pub struct Model {
    /// Initial (and default reference) 3-D positions, m.
    pub x0: Vec<[f64; 3]>,
    /// Physical lumped mass per node (film `ρtA0/3`, bars `μL0/2`, point masses), kg.
    pub node_mass: Vec<f64>,
    /// Extra point masses given by the builder (already included in `node_mass`), kg.
    pub point_mass: Vec<f64>,
    /// Film triangles.
    pub triangles: Triangles,
    /// Film sections referenced by the triangles.
    pub films: Vec<FilmSection>,
    /// Bars.
    pub bars: Bars,
    /// Tendon types referenced by the bars.
    pub tendons: Vec<Tendon>,
    /// Rigid bodies (fittings). Their tied nodes move with them.
    pub bodies: Vec<RigidBody>,
    /// For each node, the rigid body it is tied to (`u32::MAX` = none).
    pub node_body: Vec<u32>,
    /// Named node sets.
    pub node_sets: BTreeMap<String, Vec<u32>>,
    /// Named triangle sets.
    pub triangle_sets: BTreeMap<String, Vec<u32>>,
    /// Named bar sets.
    pub bar_sets: BTreeMap<String, Vec<u32>>,
    /// Node → element incidence for the gather.
    pub incidence: NodeIncidence,
}

/// Sentinel of [`Model::node_body`] for a node that is not tied to a body.
pub const NO_BODY: u32 = u32::MAX;

impl Model {
    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.x0.len()
    }
    /// Number of film triangles.
    pub fn n_triangles(&self) -> usize {
        self.triangles.nodes.len()
    }
    /// Number of bars.
    pub fn n_bars(&self) -> usize {
        self.bars.nodes.len()
    }
    /// A named node set, or an error listing the known names.
    pub fn node_set(&self, name: &str) -> Result<&[u32]> {
        self.node_sets
            .get(name)
            .map(|v| v.as_slice())
            .ok_or_else(|| CoreError::UnknownSet {
                kind: "node",
                name: name.to_string(),
                known: self
                    .node_sets
                    .keys()
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }
    /// A named triangle set.
    pub fn triangle_set(&self, name: &str) -> Result<&[u32]> {
        self.triangle_sets
            .get(name)
            .map(|v| v.as_slice())
            .ok_or_else(|| CoreError::UnknownSet {
                kind: "triangle",
                name: name.to_string(),
                known: self
                    .triangle_sets
                    .keys()
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }
    /// A named bar set.
    pub fn bar_set(&self, name: &str) -> Result<&[u32]> {
        self.bar_sets
            .get(name)
            .map(|v| v.as_slice())
            .ok_or_else(|| CoreError::UnknownSet {
                kind: "bar",
                name: name.to_string(),
                known: self.bar_sets.keys().cloned().collect::<Vec<_>>().join(", "),
            })
    }
    /// Total physical mass, kg (nodes; rigid-body own masses excluded).
    pub fn total_node_mass(&self) -> f64 {
        self.node_mass.iter().sum()
    }
}

/// Builds a [`Model`] element by element; `build()` validates and precomputes.
#[derive(Clone, Debug, Default)]
pub struct ModelBuilder {
    x0: Vec<[f64; 3]>,
    point_mass: Vec<f64>,
    tri_nodes: Vec<[u32; 3]>,
    tri_ref: Vec<[[f64; 2]; 3]>,
    tri_section: Vec<u32>,
    films: Vec<FilmSection>,
    bar_nodes: Vec<[u32; 2]>,
    bar_l0: Vec<f64>,
    bar_tendon: Vec<u32>,
    tendons: Vec<Tendon>,
    bodies: Vec<RigidBody>,
    node_sets: BTreeMap<String, Vec<u32>>,
    triangle_sets: BTreeMap<String, Vec<u32>>,
    bar_sets: BTreeMap<String, Vec<u32>>,
}

impl ModelBuilder {
    /// An empty builder.
    pub fn new() -> Self {
        Self::default()
    }
    /// Add a node at its initial position; returns its index.
    pub fn add_node(&mut self, x: [f64; 3]) -> u32 {
        self.x0.push(x);
        self.point_mass.push(0.0);
        (self.x0.len() - 1) as u32
    }
    /// Number of nodes added so far.
    pub fn n_nodes(&self) -> usize {
        self.x0.len()
    }
    /// Initial position of a node added earlier.
    pub fn node_position(&self, node: u32) -> [f64; 3] {
        self.x0[node as usize]
    }
    /// Add a film section; returns its index.
    pub fn add_film(&mut self, section: FilmSection) -> u32 {
        self.films.push(section);
        (self.films.len() - 1) as u32
    }
    /// Add a tendon type; returns its index.
    pub fn add_tendon(&mut self, tendon: Tendon) -> u32 {
        self.tendons.push(tendon);
        (self.tendons.len() - 1) as u32
    }
    /// Add a film triangle with its reference coordinates in the material frame (axis 1 =
    /// meridian / machine direction), counter-clockwise; returns its index.
    pub fn add_triangle(&mut self, nodes: [u32; 3], ref_xy: [[f64; 2]; 3], film: u32) -> u32 {
        self.tri_nodes.push(nodes);
        self.tri_ref.push(ref_xy);
        self.tri_section.push(film);
        (self.tri_nodes.len() - 1) as u32
    }
    /// Add a bar of unstressed length `l0`; returns its index.
    pub fn add_bar(&mut self, nodes: [u32; 2], l0: f64, tendon: u32) -> u32 {
        self.bar_nodes.push(nodes);
        self.bar_l0.push(l0);
        self.bar_tendon.push(tendon);
        (self.bar_nodes.len() - 1) as u32
    }
    /// Add a point mass to a node (kg).
    pub fn add_point_mass(&mut self, node: u32, mass: f64) {
        self.point_mass[node as usize] += mass;
    }
    /// Add a rigid body; returns its index. Its tied nodes must not be tied to another body.
    pub fn add_body(&mut self, body: RigidBody) -> u32 {
        self.bodies.push(body);
        (self.bodies.len() - 1) as u32
    }
    /// Define (or replace) a named node set.
    pub fn add_node_set(&mut self, name: &str, nodes: Vec<u32>) {
        self.node_sets.insert(name.to_string(), nodes);
    }
    /// Define (or replace) a named triangle set.
    pub fn add_triangle_set(&mut self, name: &str, tris: Vec<u32>) {
        self.triangle_sets.insert(name.to_string(), tris);
    }
    /// Define (or replace) a named bar set.
    pub fn add_bar_set(&mut self, name: &str, bars: Vec<u32>) {
        self.bar_sets.insert(name.to_string(), bars);
    }

    /// Validate and precompute.
    pub fn build(self) -> Result<Model> {
        let n = self.x0.len();
        for (i, f) in self.films.iter().enumerate() {
            check_positive(&format!("film section {i}: thickness"), f.thickness)?;
            check_nonnegative(&format!("film section {i}: density"), f.density)?;
            check_positive(
                &format!("film section {i}: stiffness C11"),
                f.stiffness[0][0],
            )?;
        }
        for (i, t) in self.tendons.iter().enumerate() {
            check_positive(&format!("tendon {i}: EA"), t.cable.ea)?;
            check_nonnegative(&format!("tendon {i}: mass per length"), t.mass_per_length)?;
        }
        let check_node = |kind: &str, index: usize, node: u32| -> Result<()> {
            if (node as usize) < n {
                Ok(())
            } else {
                Err(CoreError::BadNode {
                    kind: kind.to_string(),
                    index,
                    node,
                    n_nodes: n,
                })
            }
        };
        let nt = self.tri_nodes.len();
        let mut tris = Triangles {
            nodes: self.tri_nodes,
            ref_xy: self.tri_ref,
            section: self.tri_section,
            dm_inv: Vec::with_capacity(nt),
            grad: Vec::with_capacity(nt),
            area0: Vec::with_capacity(nt),
            height: Vec::with_capacity(nt),
        };
        let mut node_mass = self.point_mass.clone();
        for i in 0..nt {
            let nodes = tris.nodes[i];
            for &a in &nodes {
                check_node("film triangle", i, a)?;
            }
            if nodes[0] == nodes[1] || nodes[1] == nodes[2] || nodes[0] == nodes[2] {
                return Err(CoreError::DegenerateTriangle {
                    index: i,
                    nodes,
                    area: 0.0,
                });
            }
            let s = tris.section[i] as usize;
            if s >= self.films.len() {
                return Err(CoreError::BadReference {
                    kind: "film triangle",
                    index: i,
                    what: "film section",
                    value: s,
                    count: self.films.len(),
                });
            }
            let [p1, p2, p3] = tris.ref_xy[i];
            let (a11, a21) = (p2[0] - p1[0], p2[1] - p1[1]);
            let (a12, a22) = (p3[0] - p1[0], p3[1] - p1[1]);
            let det = a11 * a22 - a12 * a21;
            let area = 0.5 * det;
            let scale = edge_len(p1, p2).max(edge_len(p2, p3)).max(edge_len(p3, p1));
            if area.is_nan() || area <= 1e-12 * scale * scale || !area.is_finite() {
                return Err(CoreError::DegenerateTriangle {
                    index: i,
                    nodes,
                    area,
                });
            }
            let inv = [[a22 / det, -a12 / det], [-a21 / det, a11 / det]];
            let g2 = inv[0];
            let g3 = inv[1];
            let g1 = [-(g2[0] + g3[0]), -(g2[1] + g3[1])];
            tris.dm_inv.push(inv);
            tris.grad.push([g1, g2, g3]);
            tris.area0.push(area);
            tris.height.push(2.0 * area / scale);
            let f = &self.films[s];
            let m = f.density * f.thickness * area / 3.0;
            for &a in &nodes {
                node_mass[a as usize] += m;
            }
        }
        let nb = self.bar_nodes.len();
        for i in 0..nb {
            let [a, b] = self.bar_nodes[i];
            check_node("bar", i, a)?;
            check_node("bar", i, b)?;
            let l0 = self.bar_l0[i];
            if !(l0 > 0.0) || !l0.is_finite() || a == b {
                return Err(CoreError::DegenerateBar { index: i, l0 });
            }
            let t = self.bar_tendon[i] as usize;
            if t >= self.tendons.len() {
                return Err(CoreError::BadReference {
                    kind: "bar",
                    index: i,
                    what: "tendon",
                    value: t,
                    count: self.tendons.len(),
                });
            }
            let m = 0.5 * self.tendons[t].mass_per_length * l0;
            node_mass[a as usize] += m;
            node_mass[b as usize] += m;
        }
        for (name, set) in &self.node_sets {
            for (k, &a) in set.iter().enumerate() {
                check_node(&format!("node set '{name}' entry"), k, a)?;
            }
        }
        for (name, set) in &self.triangle_sets {
            for (k, &t) in set.iter().enumerate() {
                if t as usize >= nt {
                    return Err(CoreError::BadParameter {
                        field: format!("triangle set '{name}' entry {k}"),
                        value: t as f64,
                        reason: "triangle index out of range",
                    });
                }
            }
        }
        for (name, set) in &self.bar_sets {
            for (k, &t) in set.iter().enumerate() {
                if t as usize >= nb {
                    return Err(CoreError::BadParameter {
                        field: format!("bar set '{name}' entry {k}"),
                        value: t as f64,
                        reason: "bar index out of range",
                    });
                }
            }
        }
        let mut node_body = vec![NO_BODY; n];
        for (bi, body) in self.bodies.iter().enumerate() {
            check_positive(&format!("rigid body {bi}: mass"), body.mass.max(1e-300))?;
            for (k, &a) in body.tied_nodes.iter().enumerate() {
                check_node(&format!("rigid body {bi} tied node"), k, a)?;
                if node_body[a as usize] != NO_BODY {
                    return Err(CoreError::ConflictingConstraint {
                        node: a,
                        first: format!("tied to rigid body {}", node_body[a as usize]),
                        second: format!("tied to rigid body {bi}"),
                    });
                }
                node_body[a as usize] = bi as u32;
            }
        }
        let incidence = build_incidence(n, &tris.nodes, &self.bar_nodes);
        Ok(Model {
            x0: self.x0,
            node_mass,
            point_mass: self.point_mass,
            triangles: tris,
            films: self.films,
            bars: Bars {
                nodes: self.bar_nodes,
                l0: self.bar_l0,
                tendon: self.bar_tendon,
            },
            tendons: self.tendons,
            bodies: self.bodies,
            node_body,
            node_sets: self.node_sets,
            triangle_sets: self.triangle_sets,
            bar_sets: self.bar_sets,
            incidence,
        })
    }
}

fn edge_len(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

fn check_positive(field: &str, v: f64) -> Result<()> {
    if v > 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(CoreError::BadParameter {
            field: field.to_string(),
            value: v,
            reason: "must be positive and finite",
        })
    }
}

fn check_nonnegative(field: &str, v: f64) -> Result<()> {
    if v >= 0.0 && v.is_finite() {
        Ok(())
    } else {
        Err(CoreError::BadParameter {
            field: field.to_string(),
            value: v,
            reason: "must be ≥ 0 and finite",
        })
    }
}

fn build_incidence(n: usize, tris: &[[u32; 3]], bars: &[[u32; 2]]) -> NodeIncidence {
    let mut count = vec![0u32; n + 1];
    for t in tris {
        for &a in t {
            count[a as usize + 1] += 1;
        }
    }
    for b in bars {
        for &a in b {
            count[a as usize + 1] += 1;
        }
    }
    for i in 0..n {
        count[i + 1] += count[i];
    }
    let offsets = count.clone();
    let mut fill = count;
    let mut entries = vec![
        Incidence {
            element: 0,
            local: 0,
            kind: 0
        };
        offsets[n] as usize
    ];
    for (e, t) in tris.iter().enumerate() {
        for (l, &a) in t.iter().enumerate() {
            let slot = &mut fill[a as usize];
            entries[*slot as usize] = Incidence {
                element: e as u32,
                local: l as u8,
                kind: 0,
            };
            *slot += 1;
        }
    }
    for (e, b) in bars.iter().enumerate() {
        for (l, &a) in b.iter().enumerate() {
            let slot = &mut fill[a as usize];
            entries[*slot as usize] = Incidence {
                element: e as u32,
                local: l as u8,
                kind: 1,
            };
            *slot += 1;
        }
    }
    let mut corner_offsets = Vec::with_capacity(n + 1);
    let mut end_offsets = Vec::with_capacity(n + 1);
    let mut corners = Vec::with_capacity(3 * tris.len());
    let mut ends = Vec::with_capacity(2 * bars.len());
    corner_offsets.push(0);
    end_offsets.push(0);
    for a in 0..n {
        for e in &entries[offsets[a] as usize..offsets[a + 1] as usize] {
            if e.kind == 0 {
                corners.push(3 * e.element + e.local as u32);
            } else {
                ends.push(2 * e.element + e.local as u32);
            }
        }
        corner_offsets.push(corners.len() as u32);
        end_offsets.push(ends.len() as u32);
    }
    NodeIncidence {
        offsets,
        entries,
        corner_offsets,
        corners,
        end_offsets,
        ends,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn film() -> FilmSection {
        FilmSection::new(FilmLaw::isotropic(1e9, 0.3), 1e-4, 1000.0)
    }

    #[test]
    fn probed_stiffness_is_plane_stress() {
        let c = probe_stiffness(&FilmLaw::isotropic(1e9, 0.3));
        let f = 1e9 / (1.0 - 0.09);
        assert!((c[0][0] / f - 1.0).abs() < 1e-6);
        assert!((c[0][1] / (0.3 * f) - 1.0).abs() < 1e-6);
        assert!((c[2][2] / (0.35 * f) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn degenerate_triangle_is_named() {
        let mut b = ModelBuilder::new();
        let f = b.add_film(film());
        for x in [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
        ] {
            b.add_node(x);
        }
        b.add_triangle([0, 1, 3], [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], f);
        b.add_triangle([0, 1, 2], [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], f);
        match b.build() {
            Err(CoreError::DegenerateTriangle { index: 1, .. }) => {}
            other => panic!("expected degenerate triangle 1, got {other:?}"),
        }
    }

    #[test]
    fn masses_and_incidence() {
        let mut b = ModelBuilder::new();
        let f = b.add_film(film());
        for x in [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            b.add_node(x);
        }
        b.add_triangle([0, 1, 2], [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], f);
        let t = b.add_tendon(Tendon {
            cable: Cable { ea: 1.0 },
            mass_per_length: 2.0,
        });
        b.add_bar([1, 2], 2f64.sqrt(), t);
        let m = b.build().unwrap();
        let mf = 1000.0 * 1e-4 * 0.5 / 3.0;
        assert!((m.node_mass[0] - mf).abs() < 1e-15);
        assert!((m.node_mass[1] - mf - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(m.incidence.of(1).len(), 2);
        assert_eq!(m.incidence.of(1)[1].kind, 1);
        assert_eq!(m.incidence.corners_of(1), &[1]);
        assert_eq!(m.incidence.ends_of(1), &[0]);
        assert_eq!(m.incidence.corners_of(2), &[2]);
        assert_eq!(m.incidence.ends_of(2), &[1]);
        assert!((m.triangles.area0[0] - 0.5).abs() < 1e-15);
    }
}
