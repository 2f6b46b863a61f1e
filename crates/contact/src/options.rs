//! Options of the self-contact: stiffness rule, Verlet margin, BVH maintenance.

use crate::ContactError;

/// How the penalty stiffness `k` of a contact pair is chosen.
///
/// The contact force of a pair is `f = k (gap − d)` along the separating direction, with
/// potential energy `½ k (gap − d)²` (its exact gradient).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stiffness {
    /// One stiffness for every pair, in N/m.
    Constant(f64),
    /// `k_i = factor · m_i / Δt²` per node, from the nodal masses `m_i` and the time step `Δt`
    /// given by [`crate::SelfContact::set_nodal_masses`]; a vertex–triangle pair takes
    /// `min(k_v, 1/Σ bᵢ/kᵢ)` at its closest point (weights `b`), an edge–edge pair the
    /// smallest `k_i` of its four nodes.
    ///
    /// Why this rule: a node of mass `m` on a spring `k` integrated by central differences is
    /// stable for `Δt < 2 √(m/k)`, i.e. `k < 4 m/Δt²`. A node can sit in several pairs at once
    /// (a vertex over a face is in one vertex–triangle pair and, through its edges, in a few
    /// edge–edge pairs; the nodes of the other side take barycentric fractions w ≤ 1, adding
    /// `Σ w² k`); counting up to ~8 overlapping pairs, `factor = 0.05` keeps the added
    /// stiffness ≤ `0.4 m/Δt²`, a tenth of the stability limit, leaving the rest of the
    /// budget to the membrane. The same rule serves a dynamic relaxation whose fictitious
    /// masses are `m = ½ Δt² Σ k` (compas_dr style): contact then adds at most a few percent
    /// of the diagonal stiffness the masses were sized for. It is stiff enough: a node that
    /// approaches with per-step displacement `δ = v Δt` is stopped within
    /// `δ/√factor ≈ 4.5 δ`, so keeping `δ < gap/5` keeps the surfaces apart.
    MassScaled {
        /// Fraction of `m/Δt²`; default 0.05 (see above).
        factor: f64,
    },
}

impl Default for Stiffness {
    fn default() -> Self {
        Stiffness::MassScaled { factor: 0.05 }
    }
}

/// Options of [`crate::SelfContact`]. `ContactOptions::default()` documents each default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactOptions {
    /// Stiffness rule; default `MassScaled { factor: 0.05 }`.
    pub stiffness: Stiffness,
    /// Verlet margin ("skin") as a fraction of the gap; default 0.5. With
    /// [`adaptive_margin`](Self::adaptive_margin) this is the smallest margin.
    ///
    /// The candidate list holds every pair closer than `gap + 2·margin` when it is built; it
    /// stays complete until some node has moved more than `margin` from where it was then
    /// (two sides approach by at most `2·margin`), and only then is the broad phase run again.
    /// A larger margin means rarer rebuilds but more candidates per step; 0.5·gap suits
    /// motions whose per-step displacement is a small fraction of the gap. The margin only
    /// sets the cost: the pairs within the gap, hence the forces, do not depend on it.
    pub margin_factor: f64,
    /// Let the margin adapt to the cost (default true): doubled at a list build when the
    /// amortised work of the builds exceeds the work of a step and the list is sparse, halved
    /// when the list is crowded or the inner list outweighs the rebuilds it saves (the rule
    /// and its constants: `SelfContact::compute`, `MARGIN_*` in `self_contact.rs`); never
    /// below `margin_factor·gap` nor above a quarter of the median triangle altitude. Why:
    /// the gap is set by the *smallest* triangles (a fraction of their altitude), so on a
    /// mesh with a few tiny triangles (the fittings of a balloon) a margin tied to the gap is
    /// far below the per-step motion of a relaxation, and the broad phase runs nearly every
    /// step (measured: every ~10 evaluations of the nasa-b1 clefting test, 8× its time
    /// without contact). The rule counts work (triangles, vertices, BVH hits, list entries),
    /// never time, so it is deterministic, and it changes only the cost, never which pairs
    /// are within the gap.
    pub adaptive_margin: bool,
    /// Inner margin of the narrow phase, as a fraction of the gap; default 0.2 (≤
    /// `margin_factor`). When the adaptive margin has grown, the inner margin grows in
    /// proportion (it stays `inner_margin_factor/margin_factor` of the margin).
    ///
    /// The narrow phase walks only the vertex–triangle candidates closer than
    /// `gap + 2·inner margin`, a sub-list refreshed from the Verlet list (exact distances, no
    /// BVH query) whenever a node has moved more than the inner margin since the last refresh;
    /// it stays complete for the same reason as the Verlet list. With every upper node of a
    /// folded sheet in contact, 0.2 halves the pairs walked per step (≈ 3 instead of 6 per
    /// vertex) while a refresh, about the cost of one step over the whole Verlet list, is
    /// needed only every ~20 steps of the benchmark's motion (far rarer in a relaxation).
    pub inner_margin_factor: f64,
    /// Rebuild the BVH (binned SAH) when its surface-area cost `Σ area(internal node) /
    /// area(root)` has grown past this multiple of its value right after the last rebuild;
    /// otherwise the leaves are updated in place and refitted in parallel. Default 1.5: past it
    /// the queries visit noticeably more nodes, and a rebuild costs about as much as one list
    /// build.
    pub bvh_rebuild_ratio: f64,
    /// Also rebuild the BVH after this many list builds without one; default 64.
    pub bvh_rebuild_every: u32,
    /// Vertex–triangle pairs on; default true.
    pub vertex_triangle: bool,
    /// Edge–edge pairs on; default true.
    pub edge_edge: bool,
    /// How far apart in the mesh two nodes of a pair must be (default 1): 1 leaves out only
    /// pairs sharing a node; 2 also pairs with nodes joined by an edge; 3 also pairs with
    /// nodes that have a common neighbour. At most 3.
    ///
    /// Why more than 1 for a wrinkling film: a tension-field film shortens across its
    /// wrinkles at no cost, so a wrinkled or slack region can gather to a fraction of its
    /// reference spacing (the nasa-b1 clefting test gathers 20 cm hoop spacings to 2.5 cm
    /// where lobes are drawn into the cleft: the excess film of real wrinkles is not in the
    /// model). A gap sized from the reference altitudes then reaches triangles a ring or two
    /// away, and contact pushes the node's own neighbourhood apart: a compression stiffness
    /// the wrinkling model does not have, switching on and off as the gathered film shifts.
    /// Leaving out the near rings keeps contact to film brought together by folding. What it
    /// gives up: within `rings − 1` elements of a crease the two layers of a fold are not kept
    /// apart (further out they are; `contact::intersections` still reports any crossing).
    /// Measured on the nasa-b1 clefting test at thesis resolution with 3: the seed stalled
    /// just the same, and the gathered hull passed through itself (463 intersecting pairs,
    /// 460 of them less than three edges apart), so the clefting test keeps 1.
    pub exclusion_rings: u8,
    /// How a vertex's pairs with the film near it are counted; default
    /// [`VertexRule::Ownership`].
    pub vertex_rule: VertexRule,
}

/// How the vertex–triangle pairs of one vertex are combined (module docs of
/// `self_contact.rs`, "Feature ownership" and "Inclusion–exclusion").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum VertexRule {
    /// One pair per owned feature (face, edge or node whose Voronoi region holds the vertex):
    /// exact on flat and convex film; where the vertex leaves one face of a concave crease the
    /// energy jumps by `½k(g − d)²`.
    #[default]
    Ownership,
    /// Every face, edge and node within the gap contributes `φ(d) = ½k(g − d)²` with the weight
    /// of an Euler-characteristic count (faces +1, an edge `−(n_e − 1)`, a node
    /// `1 − n_T + Σ(n_e − 1)`, `n` the active triangles through it): once on flat and convex
    /// film wherever the closest point lies, continuous (C¹) everywhere, concave creases
    /// included, since every term is.
    InclusionExclusion,
}

impl VertexRule {
    /// Every rule.
    pub const ALL: [VertexRule; 2] = [VertexRule::Ownership, VertexRule::InclusionExclusion];

    /// `"ownership"` or `"inclusion-exclusion"` (the CLI's and Python's spelling).
    pub fn name(self) -> &'static str {
        match self {
            VertexRule::Ownership => "ownership",
            VertexRule::InclusionExclusion => "inclusion-exclusion",
        }
    }

    /// The rule called `name` (see [`VertexRule::name`]), if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == name)
    }
}

impl Default for ContactOptions {
    fn default() -> Self {
        ContactOptions {
            stiffness: Stiffness::default(),
            margin_factor: 0.5,
            adaptive_margin: true,
            inner_margin_factor: 0.2,
            bvh_rebuild_ratio: 1.5,
            bvh_rebuild_every: 64,
            vertex_triangle: true,
            edge_edge: true,
            exclusion_rings: 1,
            vertex_rule: VertexRule::Ownership,
        }
    }
}

impl ContactOptions {
    /// Checks every field; the error names the field.
    pub fn validate(&self) -> Result<(), ContactError> {
        let bad = |field, value, why| Err(ContactError::BadOption { field, value, why });
        match self.stiffness {
            Stiffness::Constant(k) if !(k.is_finite() && k > 0.0) => {
                return bad(
                    "stiffness.Constant",
                    k,
                    "a positive finite stiffness in N/m",
                );
            }
            Stiffness::MassScaled { factor } if !(factor.is_finite() && factor > 0.0) => {
                return bad(
                    "stiffness.MassScaled.factor",
                    factor,
                    "a positive fraction of m/Δt², e.g. 0.05",
                );
            }
            _ => {}
        }
        if !(self.margin_factor.is_finite() && self.margin_factor > 0.0) {
            return bad(
                "margin_factor",
                self.margin_factor,
                "a positive fraction of the gap, e.g. 0.5",
            );
        }
        if !(self.inner_margin_factor > 0.0 && self.inner_margin_factor <= self.margin_factor) {
            return bad(
                "inner_margin_factor",
                self.inner_margin_factor,
                "a positive fraction of the gap, at most margin_factor, e.g. 0.2",
            );
        }
        if !(self.bvh_rebuild_ratio.is_finite() && self.bvh_rebuild_ratio >= 1.0) {
            return bad(
                "bvh_rebuild_ratio",
                self.bvh_rebuild_ratio,
                "a ratio ≥ 1, e.g. 1.5",
            );
        }
        if !(1..=3).contains(&self.exclusion_rings) {
            return bad(
                "exclusion_rings",
                self.exclusion_rings as f64,
                "1 (pairs sharing a node), 2 (also neighbours) or 3 (also common neighbours)",
            );
        }
        if self.bvh_rebuild_every == 0 {
            return bad("bvh_rebuild_every", 0.0, "at least 1");
        }
        Ok(())
    }
}
