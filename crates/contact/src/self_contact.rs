//! [`SelfContact`]: frictionless penalty self-contact of a triangulated film.
//!
//! Per step ([`SelfContact::compute`]):
//! 1. *Skin check* (O(n)): the largest displacement of any node since the candidate list was
//!    built, or the half-diagonal of the box of all nodes' displacements where that is
//!    smaller (their largest displacement about a common translation, [`DriftBoxes`]). While it is
//!    ≤ `margin`, the list is still complete (Verlet list) and the broad
//!    phase is skipped — the common case of a relaxation. With edge–edge pairs on, the edges'
//!    bend weights are refreshed (a bend pass: triangle normals, then one dot product per
//!    edge) when some node has moved [`BEND_REFRESH`] × its gap since the last pass, and
//!    frozen in between ([`crate::edge_weight`], "frozen bend weights"), and a pass never
//!    lowers a weight within a step ("monotone bend weights"); an edge that has
//!    become bent since the list was built joins the edge–edge list (queried and inserted
//!    into the edge tree at the positions of the last build, no new broad phase). The
//!    margin adapts
//!    (`ContactOptions::adaptive_margin`, [`SelfContact::compute`]'s `adapt_margin`): doubled
//!    while the amortised build work exceeds the step work and the list is sparse, up to a
//!    quarter of the median triangle altitude; halved when the list is crowded or the inner
//!    list outweighs the builds it saves.
//!
//!    Eligibility on a curved film: an edge's rise `(L/2)·sin(β/2)` is compared with the gap,
//!    so on a coarse balloon mesh with a sub-millimetre gap (set by the tiny triangles at the
//!    fittings) practically every edge is bent (nasa-b1 at 12x2: 14 754 of 14 800). That is
//!    the force model (a ridge of such an edge can let another edge slip between its
//!    vertices), so the broad phase keeps them all; what keeps it cheap is that the list is
//!    built rarely (adaptive margin), that edges which join between builds are merged in
//!    without a new broad phase and stay eligible afterwards, and that the bend pass runs
//!    only after a tenth of a gap of motion.
//! 2. *Broad phase* (only when the skin is exceeded or after a topology/mask change):
//!    triangle boxes fattened by `r = gap + 2·margin` (`gap` the largest pair gap) are written into a
//!    parry BVH (`insert_or_update_batch_partially_parallel` + `refit_parallel`, or a rebuild
//!    when its SAH cost has degraded) and each contact vertex is queried as a point against
//!    it. Edge–edge candidates are searched only among *eligible* edges — free edges and
//!    edges whose ridge rise exceeds `RISE_ELIGIBLE·gap` (see [`crate::edge_weight`]) — in a
//!    BVH built afresh over them: a flat film has almost none. Pairs sharing a node are
//!    dropped, the rest kept if their exact distance is `< r`; lists are sorted by
//!    (vertex, triangle) / (edge, edge) and the remembered side of each vertex–triangle pair
//!    is carried over from the old list.
//! 3. *Narrow phase* (fixed chunks of contact vertices / of the edge list): exact closest
//!    points; each force-carrying pair contributes `k (gap − d)` along the separating
//!    direction, distributed by barycentric weights.
//! 4. *Accumulation* (sequential, in list order): the forces are added to `forces_out` and the
//!    energies summed, so the result has the same bits for any number of threads. Meshes
//!    below `SEQUENTIAL_BELOW` nodes run every loop on the calling thread (same chunks).
//!
//! # Feature ownership (no double counting)
//! A vertex's candidates are classified together. Each triangle's closest point to the vertex
//! lies in its face, on one of its edges or at one of its nodes. A *face* pair always counts.
//! An *edge* or *node* counts once (for the first triangle reporting it) and only if every
//! candidate triangle containing that edge / node reports the same feature — the vertex lies
//! in the feature's own Voronoi wedge; otherwise a face (or edge) of that patch is closer and
//! owns the contact. So a vertex pressed onto a flat sheet gets `k (gap − d)` once wherever it
//! lands (face, shared edge, node: `tests/ownership.rs`), and over a convex ridge one pair
//! along the ridge's normal. The feature nearest the vertex always passes the test, so a
//! vertex within the gap always has a pair, and on flat and convex patches the hand-over
//! between features happens at equal distance (continuous energy). Known limit: a vertex of
//! another part inside a concave crease sits in both faces' regions (two pairs, correct);
//! where it leaves one face's region that face's pair ends at `d = dist(vertex, crease edge)`
//! rather than at the gap, a jump of `½k(gap − d)²` in energy.
//!
//! # Inclusion–exclusion ([`VertexRule::InclusionExclusion`], `ContactOptions::vertex_rule`)
//! No ownership: every triangle within the vertex's gap contributes `φ(d) = ½k(g − d)²` with its
//! own closest point, every edge of those triangles `−(n_e − 1)·φ(d_e)` and every node
//! `(1 − n_T + Σ_{e∋n}(n_e − 1))·φ(d_n)` (`n` counting active triangles; features containing
//! the vertex are left out, like the pairs sharing a node). Where several features share the
//! closest point `q` their `φ` are equal and their weights sum to the Euler characteristic of
//! `q`'s star, one, so a vertex over flat or convex film is counted once wherever it lands,
//! free edges included (`tests/inclusion_exclusion.rs`). Each term is C¹ in the positions, so
//! the energy is C¹ everywhere — at a concave crease too, where it counts between one and two
//! (`φ_A + φ_B − φ_crease`) instead of jumping — and the forces are its exact gradient (with one
//! gap and stiffness; with node gaps the law is interpolated at each term's closest point, as
//! [`vt_law`] does). The face term over a face's interior keeps the remembered side.
//! The weights are those of the whole film, not recounted per vertex without its own star: so
//! for a vertex lying in a flat film the terms of the film round it cancel (one minus one),
//! however close its neighbours have been drawn, and a wrinkled film gathered in-plane below
//! the gap is not pushed apart, where the ownership rule pushes it (a compression stiffness
//! the tension-field film does not have; `tests/gathered_film.rs`).
//!
//! A vertex–vertex contact is seen from both vertices (each is a vertex within the gap of the
//! other surface), as two offset vertices each over the other's face are.
//!
//! Edge–edge pairs own only crossings of two ridges (or free edges) whose closest points are
//! inside both edges; their energy is weighted to fade smoothly where the closest point nears
//! an endpoint (there the vertex's own pairs own it), where the edges turn parallel, and where
//! either edge flattens ([`crate::edge_weight`]); forces are the exact gradient, weight
//! included.
//!
//! Separating direction: a vertex whose closest point lies inside a triangle's face is pushed
//! along the face normal, with the side it was on remembered (refreshed every step while the
//! pair is farther than the gap), so a vertex that was driven through a face is still pushed
//! back to its own side (`d` is then negative and the force larger than `k·gap`). Every other
//! configuration (closest point on an edge or a corner, edge–edge) uses the unsigned
//! direction `(p − q)/|p − q|`.

use std::time::{Duration, Instant};

use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::Vector;
use parry3d_f64::partitioning::{
    Bvh, BvhBuildStrategy, BvhLeafUpdateStatus, BvhWorkspace, TraversalAction,
};
use rayon::prelude::*;

use crate::ContactError;
use crate::distance::{
    PointTriangle, point_triangle, point_triangle_lower_bound, segment_segment,
    segment_segment_lower_bound,
};
use crate::edge_weight::{
    RISE_ELIGIBLE, RISE_FULL, RISE_MIN, bend, bend_weight_of, edge_pair_weight, normal,
};
use crate::intersect::exact_box;
use crate::options::{ContactOptions, Stiffness, VertexRule};
use crate::topology::{Masks, masks, triangle_edges, unique_edges, validate_mesh};

type P = [f64; 3];

/// Fixed chunk length of every parallel loop: the work split, and hence the order in which
/// results are combined, does not depend on the number of threads.
const CHUNK: usize = 1024;

/// Meshes with fewer nodes than this run every loop on the calling thread. Handing work to
/// the rayon pool from outside it costs a thread wake-up and a blocking wait (≈ 10 µs, far
/// more on a loaded machine) per loop, which for a few hundred nodes is more than the work
/// itself (measured: a 136-triangle balloon sector ran 4.4× slower with parallel contact
/// loops than without contact). The chunks are the same either way, so are the bits.
const SEQUENTIAL_BELOW: usize = 4 * CHUNK;

/// Adaptive margin ([`ContactOptions::adaptive_margin`]): the margin is halved when its
/// list's amortised build work is below this fraction of the work of a step and the inner
/// lists outweigh the per-node work (the list, not the rebuilds, is what costs), or when the
/// list is crowded ([`MARGIN_SHRINK_ABOVE`]). Work is counted, not timed (deterministic): a
/// build costs one unit per triangle, contact vertex, eligible edge and BVH leaf hit (an
/// exact pair test), a step one per node (skin check) and per inner-list entry (narrow
/// phase). The margin doubles when the amortised build work exceeds the step work; 1/8
/// leaves room for doubling, which roughly halves the builds but can quadruple the inner
/// list, so the two rules do not chase each other.
const MARGIN_SHRINK_BELOW: f64 = 0.125;
/// The margin is also halved (not below `margin_factor·gap`) when the last list held more
/// than this many candidates per contact vertex. A folded sheet with every node of one
/// layer in contact holds ≈ 3 per contact vertex at the smallest margin; the nasa-b1 clefting
/// test at 12x2 (sliver rings at the fittings) holds 6 at 11 mm and 15 at 22 mm, where the
/// doubling stops (a quarter of this limit).
const MARGIN_SHRINK_ABOVE: f64 = 32.0;
/// Largest adaptive margin, as a fraction of the median triangle altitude at the first list
/// build: with `gap + 2·margin` below about half the typical altitude, a vertex of a film
/// not in contact finds few triangles other than its own within the list radius (the
/// nearest faces not containing it are about one altitude away), so a film at rest keeps a
/// nearly empty list however large the margin has grown. The median, not the minimum: the
/// smallest triangles (which set the gap) are few.
const MARGIN_CAP_ALTITUDE: f64 = 0.25;

/// The skin check (two squared distances per node) runs on the calling thread below this
/// many nodes: ≈ 3 ns a node, 50 µs at this size, less than a parallel loop's hand-over on a
/// loaded machine (measured ≈ 0.1 ms per step on the nasa-b1 clefting test, 4 800 nodes).
const SKIN_SEQUENTIAL_BELOW: usize = 16 * CHUNK;

/// Bend passes run when some node has moved this fraction of its own gap since the last one;
/// in between, the bend weights of the edges are frozen ([`crate::edge_weight`], "frozen
/// bend weights"). 0.1: half of [`RISE_MIN`], so an edge whose two faces' nodes move by
/// less than that changes its rise by a fraction of the ramp of a well-shaped mesh; cheap
/// (one pass over the triangles and edges, where every step watched the edges not eligible
/// before).
pub const BEND_REFRESH: f64 = 0.1;

/// One chunk of the skin check: positions, positions at the last list build and at the last
/// inner refresh; positions at the last bend pass and the node gaps; the displacements since
/// the last inner refresh (written).
type SkinChunk<'a> = (
    (((&'a [P], &'a [P]), &'a [P]), (&'a [P], &'a [f64])),
    &'a mut [P],
);

/// The boxes `[min, max]` of the nodes' displacements since the list build (`list`) and since
/// the inner refresh (`inner`): the skin check's second pass, run only where the largest
/// displacement has used up a margin.
///
/// A pair's distance changes by at most its nodes' largest displacement relative to each
/// other ([`Skip`]), and `u_i − u_j = (u_i − c) − (u_j − c)` for any vector `c`. With `c` the
/// centre of the displacements' box, `|u_i − c|` is at most the box's half-diagonal, so a
/// list stays complete while the smaller of the largest displacement and that half-diagonal
/// is within the margin: a part of the film carried along as a whole uses up no margin. The
/// test decides when lists are rebuilt, never which pairs carry force, so the forces are the
/// same bits. Every operation is a `min`/`max`, associative and commutative: the same result
/// for any split of the nodes.
#[derive(Clone, Copy)]
struct DriftBoxes {
    list: [[f64; 3]; 2],
    inner: [[f64; 3]; 2],
}

impl DriftBoxes {
    const EMPTY: DriftBoxes = DriftBoxes {
        list: [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]],
        inner: [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]],
    };

    fn join(a: DriftBoxes, b: DriftBoxes) -> DriftBoxes {
        let bx = |p: [[f64; 3]; 2], q: [[f64; 3]; 2]| {
            [
                std::array::from_fn(|k| p[0][k].min(q[0][k])),
                std::array::from_fn(|k| p[1][k].max(q[1][k])),
            ]
        };
        DriftBoxes {
            list: bx(a.list, b.list),
            inner: bx(a.inner, b.inner),
        }
    }

    /// The boxes of `x − x_ref` and `u_inner`. Positions are finite here (checked by the
    /// skin check's first pass: `min`/`max` would pass over a NaN).
    fn of(x: &[P], x_ref: &[P], u_inner: &[P], small: bool) -> DriftBoxes {
        let pass = |((xs, x0s), us): ((&[P], &[P]), &[P])| {
            let mut acc = Self::EMPTY;
            for ((x, x0), u) in xs.iter().zip(x0s).zip(us) {
                for k in 0..3 {
                    let d = x[k] - x0[k];
                    acc.list[0][k] = acc.list[0][k].min(d);
                    acc.list[1][k] = acc.list[1][k].max(d);
                    acc.inner[0][k] = acc.inner[0][k].min(u[k]);
                    acc.inner[1][k] = acc.inner[1][k].max(u[k]);
                }
            }
            acc
        };
        if small {
            pass(((x, x_ref), u_inner))
        } else {
            x.par_chunks(CHUNK)
                .zip(x_ref.par_chunks(CHUNK))
                .zip(u_inner.par_chunks(CHUNK))
                .map(pass)
                .reduce(|| Self::EMPTY, Self::join)
        }
    }

    /// Squared half-diagonal of a displacement box (0 for no nodes).
    fn half_diagonal2(b: &[[f64; 3]; 2]) -> f64 {
        (0..3)
            .map(|k| (0.5 * (b[1][k] - b[0][k])).max(0.0).powi(2))
            .sum()
    }
}

/// `for_each` over the sequential or the parallel form of the same iterator (same items).
macro_rules! for_each_split {
    ($small:expr, $seq:expr, $par:expr, $body:expr) => {{
        if $small {
            $seq.for_each($body)
        } else {
            $par.for_each($body)
        }
    }};
}

/// Candidate pairs as listed by [`SelfContact::candidates`]: `(vertex, triangle)` and
/// `(edge, edge)` by their node pairs.
pub type CandidatePairs = (Vec<(u32, u32)>, Vec<([u32; 2], [u32; 2])>);

/// What one [`SelfContact::compute`] call found and how long it took.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactStats {
    /// Vertex–triangle pairs closer than the gap (force-carrying).
    pub vertex_triangle_pairs: usize,
    /// Edge–edge pairs closer than the gap (force-carrying).
    pub edge_edge_pairs: usize,
    /// Candidate pairs in the current Verlet list (vertex–triangle + edge–edge).
    pub candidates: usize,
    /// Of which in the narrow phase's inner lists (closer than `gap + 2·inner margin` at the
    /// last inner refresh).
    pub inner_candidates: usize,
    /// Contact vertices whose vertex–triangle candidates the narrow phase evaluated (one of
    /// them may be within its gap); the others were skipped as provably beyond it, by their
    /// clearance at the last inner refresh and how far their nodes have moved since.
    pub near_vertices: usize,
    /// Deepest penetration of the gap, `max (gap − d)` over active pairs, m (0 when none).
    /// Larger than `gap` means a vertex is through a face.
    pub max_penetration: f64,
    /// Penalty energy `Σ ½ k (gap − d)²`, J.
    pub energy: f64,
    /// The candidate list was rebuilt this step (broad phase ran).
    pub list_rebuilt: bool,
    /// The BVHs were rebuilt (not only refitted) this step.
    pub bvh_rebuilt: bool,
    /// The narrow phase's inner list was refreshed this step.
    pub inner_list_rebuilt: bool,
    /// Only the edge–edge list was extended this step (an edge became bent since the last
    /// list build).
    pub edge_list_rebuilt: bool,
    /// The bend weights of the edges were recomputed at this step's positions (a bend pass:
    /// some node had moved [`BEND_REFRESH`] × its gap since the last one); they hold until
    /// the next pass.
    pub bends_refreshed: bool,
    /// Verlet margin of the list in use (m), see [`ContactOptions::adaptive_margin`].
    pub margin: f64,
    /// Time in the skin check and broad phase.
    pub broad_phase: Duration,
    /// Time in the narrow phase and accumulation.
    pub narrow_phase: Duration,
}

impl ContactStats {
    /// Active (force-carrying) pairs of both kinds.
    pub fn active_pairs(&self) -> usize {
        self.vertex_triangle_pairs + self.edge_edge_pairs
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct VtCand {
    v: u32,
    t: u32,
    /// Remembered side of the vertex w.r.t. the face normal: +1, −1, 0 = unknown.
    side: i8,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct EeCand {
    a: u32,
    b: u32,
}

/// One entry of a vertex–triangle inner list (`SelfContact::vt_inner`): the candidate, what
/// the narrow phase reads of it, and its clearance at the last inner refresh. The vertex, the
/// triangle and its corners are copied in at the refresh, so the narrow phase streams through
/// one array instead of reading the candidate and then the triangle table for each entry
/// (PERFORMANCE "Self-contact", session 28).
#[derive(Clone, Copy, Debug)]
struct InnerVt {
    /// Index of the candidate in its chunk (`vt_chunks[ci]`, where its side is kept).
    i: u32,
    /// The vertex.
    v: u32,
    /// The triangle.
    t: u32,
    /// The triangle's corners.
    tri: [u32; 3],
    /// Clearance `c₀ = d₀ − g` at the last inner refresh.
    c0: f64,
}

/// One chunk of the vertex–triangle narrow phase: candidates, inner list, output, scratch.
type VtChunkItem<'a> = (
    (
        (&'a mut Vec<VtCand>, &'a Vec<InnerVt>),
        (&'a mut Vec<Active>, &'a mut VtScratch),
    ),
    (&'a f64, &'a mut bool),
);

/// One chunk of the edge–edge narrow phase: candidates, inner list, output.
type EeChunkItem<'a> = (
    ((&'a [EeCand], &'a Vec<(u32, f64)>), &'a mut Vec<Active>),
    &'a f64,
);

/// One force-carrying pair, vertex–triangle (the vertex, then the triangle's corners) or
/// edge–edge (the two edges' nodes; the bend weights are frozen, so no other node gets a
/// force): node `nodes[i]` receives `f[i]`.
#[derive(Clone, Copy, Debug)]
struct Active {
    nodes: [u32; 4],
    f: [P; 4],
    energy: f64,
    pen: f64,
}

/// One BVH with its update buffers.
#[derive(Default)]
struct Tree {
    bvh: Bvh,
    updates: Vec<(Aabb, u32, f64)>,
    statuses: Vec<BvhLeafUpdateStatus>,
    /// SAH cost right after the last rebuild.
    sah_ref: f64,
    built: bool,
}

impl Tree {
    /// Writes the leaf boxes in `updates` into the tree: first call builds it; later calls
    /// update in place + parallel refit, or rebuild when the SAH cost grew past `ratio`
    /// or `force_rebuild`. Returns whether it was rebuilt.
    fn update(
        &mut self,
        ws: &mut BvhWorkspace,
        ratio: f64,
        force_rebuild: bool,
        small: bool,
    ) -> bool {
        if self.updates.is_empty() {
            return false;
        }
        if !self.built {
            let leaves: Vec<Aabb> = self.updates.iter().map(|u| u.0).collect();
            self.bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves);
            self.sah_ref = sah_cost(&self.bvh);
            self.built = true;
            return true;
        }
        if small {
            for &(aabb, leaf, margin) in &self.updates {
                self.bvh.insert_or_update_partially(aabb, leaf, margin);
            }
            self.bvh.refit(ws);
        } else {
            self.bvh
                .insert_or_update_batch_partially_parallel(&self.updates, &mut self.statuses);
            self.bvh.refit_parallel(ws);
        }
        let cost = sah_cost(&self.bvh);
        if force_rebuild || cost > ratio * self.sah_ref {
            self.bvh.rebuild(ws, BvhBuildStrategy::Binned);
            self.sah_ref = sah_cost(&self.bvh);
            true
        } else {
            false
        }
    }
}

/// `Σ area(internal node) / area(root)`: the expected number of internal nodes a random ray
/// visits (the SAH cost without the leaf term); it grows as a refitted tree degrades.
fn sah_cost(bvh: &Bvh) -> f64 {
    let area = |lo: Vector, hi: Vector| {
        let d = (hi - lo).max(Vector::ZERO);
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    };
    let root = bvh.root_aabb();
    let ra = area(root.mins, root.maxs);
    if ra <= 0.0 {
        return 1.0;
    }
    let mut sum = 0.0;
    bvh.traverse(|node| {
        if !node.is_leaf() {
            sum += area(node.mins(), node.maxs());
        }
        TraversalAction::Continue
    });
    sum / ra
}

/// Frictionless penalty self-contact of one triangulated surface (see the module docs).
///
/// Construct once per mesh; call [`compute`](Self::compute) every step. After the first
/// calls (warm-up) a step allocates nothing: all buffers keep their capacity.
pub struct SelfContact {
    n_nodes: usize,
    triangles: Vec<[u32; 3]>,
    edges: Vec<[u32; 2]>,
    edge_tris: Vec<[u32; 2]>,
    /// Global edge ids of each triangle's local edges (corner k → k+1).
    tri_edges: Vec<[u32; 3]>,
    tri_active: Vec<bool>,
    node_excluded: Vec<bool>,
    masks: Masks,
    /// The largest pair gap (m): what the broad phase, the margins and the narrow phase's
    /// skip tests are sized for (a pair's own gap is never larger).
    gap: f64,
    /// Gap of each node (m), from which the pairs take theirs
    /// ([`set_node_gaps`](SelfContact::set_node_gaps)). All `gap` unless set.
    node_gap: Vec<f64>,
    /// Gap of each edge, the smaller of its two nodes' (m): what its bend weight is
    /// measured against.
    edge_gap: Vec<f64>,
    opts: ContactOptions,
    /// Per-node stiffness candidate: `factor·m/Δt²` (or the constant).
    node_k: Vec<f64>,
    /// `[g_i, k_i, 1/k_i]` of every node, packed for the narrow phase's lookups of a pair's
    /// law ([`vt_law`]: one cache line per node instead of two arrays, and no division per
    /// corner). Derived from `node_gap` and `node_k` by
    /// [`refresh_law`](SelfContact::refresh_law) whenever either changes.
    node_law: Vec<[f64; 3]>,
    masses_set: bool,

    ws: BvhWorkspace,
    tri_tree: Tree,
    edge_tree: Tree,
    list_builds_since_bvh_rebuild: u32,

    x_ref: Vec<P>,
    list_valid: bool,
    /// Vertex–triangle candidates per chunk of `CHUNK` contact vertices, each sorted by
    /// (vertex, triangle); `vt_nchunks` of them in use.
    vt_chunks: Vec<Vec<VtCand>>,
    vt_old_chunks: Vec<Vec<VtCand>>,
    vt_nchunks: usize,
    /// Per chunk: indices into `vt_chunks[ci]` of the candidates within the inner radius
    /// `g + 2·inner margin` at the last inner refresh, `g` the pair's own gap (ascending, so
    /// grouped by vertex).
    ///
    /// Each entry carries the pair's clearance `c₀ = d₀ − g` at that refresh (`d₀` its exact
    /// distance): while every node has moved at most `δ` since, the pair is at least
    /// `d₀ − 2δ` apart, so the narrow phase skips it without computing its closest points
    /// when `c₀ ≥ 2δ` (and it remembers no side: a pair with a side was within the gap at its
    /// last evaluation and is always evaluated, so the skip changes nothing but the cost).
    /// The Verlet list is per pair in the same way: a pair is kept at a build when
    /// `d < g + 2·margin`, so pairs whose nodes have small gaps (fine triangles) do not
    /// crowd the lists with the radius the largest gap needs.
    vt_inner: Vec<Vec<InnerVt>>,
    /// Per chunk of the inner lists: the smallest clearance `c₀`, and (vertex–triangle)
    /// whether a candidate remembers a side. A chunk whose smallest `c₀` is at least `2δ` and
    /// that remembers no side is skipped whole: the narrow phase of a film not in contact
    /// then costs one comparison per chunk.
    vt_min: Vec<f64>,
    vt_sided: Vec<bool>,
    ee_min: Vec<f64>,
    /// The same for the edge–edge list: per chunk of `CHUNK` pairs of `ee`, the indices
    /// (within the chunk) of the pairs closer than `g + 2·inner margin` at the last inner
    /// refresh (`g` the pair's gap), with their clearance then.
    ee_inner: Vec<Vec<(u32, f64)>>,
    /// The skin check's drift bound since the last inner refresh (m): `δ` above ([`DriftBoxes`]).
    inner_drift: f64,
    /// Positions at the last inner refresh.
    x_inner: Vec<P>,
    /// Each node's displacement since the last inner refresh, as of the last skin check
    /// (read by the narrow phase only while `inner_drift > 0`, i.e. not just after a refresh).
    u_inner: Vec<P>,
    inner_valid: bool,
    ee: Vec<EeCand>,
    ee_chunks: Vec<Vec<EeCand>>,
    act_chunks: Vec<Vec<Active>>,
    ee_act_chunks: Vec<Vec<Active>>,
    cls_chunks: Vec<VtScratch>,
    /// Inclusion–exclusion weights ([`VertexRule::InclusionExclusion`]) of every edge,
    /// `−(n_e − 1)`, and every node, `1 − n_T + Σ_{e∋n}(n_e − 1)`, counting active triangles;
    /// from [`ie_weights`] whenever the masks change.
    ie_edge_w: Vec<f64>,
    ie_node_w: Vec<f64>,
    /// Per-edge: its second face runs through it in the same direction as the first.
    edge_flip: Vec<bool>,
    /// Each node's neighbours (joined by an edge), sorted: `nbr[nbr_start[i]..nbr_start[i+1]]`
    /// ([`ContactOptions::exclusion_rings`]).
    nbr_start: Vec<u32>,
    nbr: Vec<u32>,
    /// Unit normals of the triangles and bend weights of the edges at the current step
    /// (filled only when there are edge–edge candidates).
    tri_normal: Vec<Vector>,
    /// Squared rise ρ² of every edge (∞ on a free edge), m².
    edge_rise2: Vec<f64>,
    edge_bend: Vec<f64>,
    /// Edges taking part in the edge–edge broad phase: on, and with a rise above
    /// `RISE_ELIGIBLE·gap` (or free) at the last list build.
    edge_eligible: Vec<bool>,
    eligible_edges: Vec<u32>,
    /// Edges that once joined the edge–edge list between builds (they became bent): they stay
    /// eligible at the following builds, so an edge whose bend hovers about the threshold
    /// does not join the list again and again (cost only: an eligible edge that is flat has no
    /// force-carrying pairs).
    edge_sticky: Vec<bool>,
    /// `tri_normal` holds this step's normals (the bend pass ran this step); otherwise the
    /// narrow phase computes the normals it needs.
    bends_full: bool,
    /// Positions at the last bend pass: `edge_rise2` and `edge_bend` are those of these
    /// positions until some node has moved [`BEND_REFRESH`] × its gap from them
    /// ([`crate::edge_weight`], "frozen bend weights").
    x_bend: Vec<P>,
    bend_valid: bool,
    /// A bend pass has run since the step began ([`SelfContact::restart_bend_weights`]): the
    /// next passes keep every edge's bend weight at least what it is (weights never fall
    /// within a step; [`crate::edge_weight`], "monotone bend weights").
    bend_monotone: bool,

    list_builds: u64,
    bvh_rebuilds: u64,
    /// Verlet margin of the current list (m); `margin_factor·gap` unless the adaptive rule
    /// has changed it.
    margin: f64,
    /// Largest adaptive margin (m), from the mesh at the first list build (NaN before).
    margin_cap: f64,
    /// Evaluations so far, and at the last list build.
    evals: u64,
    evals_at_build: u64,
    /// Candidates (both kinds) right after the last list build.
    build_candidates: usize,
    /// Work of the last list build: triangles + contact vertices + eligible edges + BVH leaf
    /// hits (see [`MARGIN_SHRINK_BELOW`]).
    build_work: usize,
    /// BVH leaf hits of the build in progress (integer sums: the same for any split).
    hits_count: std::sync::atomic::AtomicUsize,
    /// Entries of the inner lists (both kinds) at the last evaluation.
    inner_len: usize,
    /// Scratch: edges that became bent since the last list build; BVH query hits.
    new_edges: Vec<u32>,
    hits: Vec<u32>,
    /// Scratch of [`merge_new_pairs`](Self::merge_new_pairs).
    ee_new: Vec<EeCand>,
    ee_merged: Vec<EeCand>,
    old_to_new: Vec<u32>,
    new_pos: Vec<u32>,
    inner_new: Vec<(u32, f64)>,
    inner_all: Vec<(u32, f64)>,
}

impl std::fmt::Debug for SelfContact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SelfContact")
            .field("n_nodes", &self.n_nodes)
            .field("triangles", &self.triangles.len())
            .field("edges", &self.edges.len())
            .field("gap", &self.gap)
            .field("options", &self.opts)
            .field("candidates", &self.candidate_count())
            .finish()
    }
}

impl SelfContact {
    /// A contact model for a mesh of `n_nodes` nodes and the given triangles, keeping the
    /// surfaces `gap` apart (m). All triangles are active and no node is excluded.
    ///
    /// The gap must be smaller than the distance between non-adjacent primitives of the mesh
    /// at rest (roughly half the shortest triangle altitude), or the flat film would be in
    /// contact with itself.
    pub fn new(
        n_nodes: usize,
        triangles: &[[u32; 3]],
        gap: f64,
        options: ContactOptions,
    ) -> Result<Self, ContactError> {
        validate_mesh(n_nodes, triangles)?;
        if !(gap.is_finite() && gap > 0.0) {
            return Err(ContactError::BadGap(gap));
        }
        options.validate()?;
        let (edges, edge_tris) = unique_edges(triangles);
        let tri_edges = triangle_edges(triangles, &edges);
        let edge_flip = edges
            .iter()
            .zip(&edge_tris)
            .map(|(e, ts)| {
                if ts[1] == u32::MAX {
                    return false;
                }
                // Direction in which triangle t runs through the edge: +1 for e[0] → e[1].
                let dir = |t: u32| {
                    let tri = triangles[t as usize];
                    let k = tri
                        .iter()
                        .position(|&n| n == e[0])
                        .expect("edge node in face");
                    if tri[(k + 1) % 3] == e[1] { 1 } else { -1 }
                };
                dir(ts[0]) == dir(ts[1])
            })
            .collect();
        let (nbr_start, nbr) = neighbours(n_nodes, &edges);
        let tri_active = vec![true; triangles.len()];
        let node_excluded = vec![false; n_nodes];
        let m = masks(
            n_nodes,
            triangles,
            &edges,
            &edge_tris,
            &tri_active,
            &node_excluded,
        );
        let mut s = SelfContact {
            n_nodes,
            triangles: triangles.to_vec(),
            edges,
            edge_tris,
            tri_edges,
            tri_active,
            node_excluded,
            masks: m,
            gap,
            node_gap: vec![gap; n_nodes],
            edge_gap: Vec::new(),
            opts: options,
            node_k: vec![0.0; n_nodes],
            node_law: Vec::new(),
            masses_set: false,
            ws: BvhWorkspace::default(),
            tri_tree: Tree::default(),
            edge_tree: Tree::default(),
            list_builds_since_bvh_rebuild: 0,
            x_ref: vec![[0.0; 3]; n_nodes],
            list_valid: false,
            vt_chunks: Vec::new(),
            vt_old_chunks: Vec::new(),
            vt_nchunks: 0,
            vt_inner: Vec::new(),
            vt_min: Vec::new(),
            vt_sided: Vec::new(),
            ee_min: Vec::new(),
            ee_inner: Vec::new(),
            inner_drift: 0.0,
            x_inner: vec![[0.0; 3]; n_nodes],
            u_inner: vec![[0.0; 3]; n_nodes],
            inner_valid: false,
            ee: Vec::new(),
            ee_chunks: Vec::new(),
            act_chunks: Vec::new(),
            ee_act_chunks: Vec::new(),
            cls_chunks: Vec::new(),
            ie_edge_w: Vec::new(),
            ie_node_w: Vec::new(),
            edge_flip,
            nbr_start,
            nbr,
            tri_normal: Vec::new(),
            edge_rise2: Vec::new(),
            edge_bend: Vec::new(),
            edge_eligible: Vec::new(),
            eligible_edges: Vec::new(),
            edge_sticky: Vec::new(),
            bends_full: false,
            x_bend: vec![[0.0; 3]; n_nodes],
            bend_valid: false,
            bend_monotone: false,
            list_builds: 0,
            bvh_rebuilds: 0,
            margin: options.margin_factor * gap,
            margin_cap: f64::NAN,
            evals: 0,
            evals_at_build: 0,
            build_candidates: 0,
            build_work: 0,
            hits_count: std::sync::atomic::AtomicUsize::new(0),
            inner_len: 0,
            new_edges: Vec::new(),
            hits: Vec::new(),
            ee_new: Vec::new(),
            ee_merged: Vec::new(),
            old_to_new: Vec::new(),
            new_pos: Vec::new(),
            inner_new: Vec::new(),
            inner_all: Vec::new(),
        };
        s.edge_gap = vec![gap; s.edges.len()];
        if let Stiffness::Constant(k) = options.stiffness {
            s.node_k.fill(k);
        }
        s.refresh_law();
        s.refresh_ie_weights();
        Ok(s)
    }

    /// The contact gap (m): the one gap of every pair, or the largest of the node gaps
    /// ([`set_node_gaps`](Self::set_node_gaps)).
    pub fn gap(&self) -> f64 {
        self.gap
    }

    /// The gap of each node (m).
    pub fn node_gaps(&self) -> &[f64] {
        &self.node_gap
    }

    /// Gives every node its own gap (m, positive and finite): a vertex–triangle pair then keeps
    /// its surfaces `min(g_v, Σ bᵢgᵢ)` apart (the triangle's node gaps interpolated at the
    /// closest point, capped by the vertex's: `vt_law`), an edge–edge pair the smallest gap of
    /// its four nodes, and an edge's bend weight is measured against the smaller gap of its
    /// two nodes. The candidate list is rebuilt at
    /// the next step; the margins restart from `margin_factor ·` the largest gap.
    ///
    /// Why per node: a single gap must be below about half the smallest triangle altitude
    /// of the whole mesh (else flat film touches itself across one element), so a few
    /// small triangles (the ones at a balloon's fittings) would set a sub-millimetre gap for
    /// a hull of 20 cm triangles — a gap a relaxation's per-iteration motion, or the pressure
    /// pressing two layers together against the mass-scaled penalty, gets through. With
    /// `g_i = f · (smallest altitude of the triangles at node i)` ([`crate::gaps_from_altitudes`])
    /// every pair's gap is below `f` times the altitude of the triangles round its vertex,
    /// so the flat-film condition holds pair by pair while the gap grows with the mesh.
    ///
    /// Interpolated, not the smallest of the pair's four nodes (the rule until 2026-12-14):
    /// that one jumped by `k·Δg` in force where a vertex passed onto a neighbouring triangle
    /// (`tests/graded_gaps.rs`). Tried before that: the vertex's own gap alone; on the nasa-b1
    /// thesis clefting test it ended with 8 intersecting pairs at the top fitting, put down
    /// then to a vertex with a large gap against the fitting's small triangles (hence the cap
    /// by the triangle's interpolated gap). Every rule had such pairs there (the smallest of
    /// four 8, then 4; the interpolated one 2): long sliver edges of neighbouring lobes
    /// crossing at a few degrees, which the parallel fade of edge–edge pairs let through
    /// until 2026-12-17 (module `edge_weight`), so that attribution is doubtful.
    pub fn set_node_gaps(&mut self, gaps: &[f64]) -> Result<(), ContactError> {
        if gaps.len() != self.n_nodes {
            return Err(ContactError::LengthMismatch {
                what: "node gaps",
                per: "node",
                expected: self.n_nodes,
                got: gaps.len(),
            });
        }
        if let Some(&g) = gaps.iter().find(|g| !(g.is_finite() && **g > 0.0)) {
            return Err(ContactError::BadGap(g));
        }
        self.node_gap.copy_from_slice(gaps);
        self.refresh_law();
        self.edge_gap.clear();
        self.edge_gap.extend(
            self.edges
                .iter()
                .map(|e| gaps[e[0] as usize].min(gaps[e[1] as usize])),
        );
        self.gap = gaps.iter().copied().fold(0.0, f64::max);
        self.margin = self.opts.margin_factor * self.gap;
        self.list_valid = false;
        self.inner_valid = false;
        self.bend_valid = false;
        self.bend_monotone = false;
        Ok(())
    }

    /// Re-derives `node_law` from `node_gap` and `node_k` (a zero stiffness, before the
    /// masses are set, has an infinite compliance; `compute` refuses to run then).
    fn refresh_law(&mut self) {
        self.node_law.clear();
        self.node_law.extend(
            self.node_gap
                .iter()
                .zip(&self.node_k)
                .map(|(&g, &k)| [g, k, 1.0 / k]),
        );
    }

    /// The Verlet margin of the current candidate list (m): `margin_factor · gap`, or what
    /// the adaptive rule has made of it ([`ContactOptions::adaptive_margin`]).
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// The inner margin of the narrow phase (m): the same fraction
    /// `inner_margin_factor/margin_factor` of the current margin.
    fn inner_margin(&self) -> f64 {
        self.margin * (self.opts.inner_margin_factor / self.opts.margin_factor)
    }

    /// The options in force.
    pub fn options(&self) -> &ContactOptions {
        &self.opts
    }

    /// Number of unique edges of the mesh.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Replaces the options (validated). The candidate list is rebuilt at the next step.
    /// Switching to `MassScaled` needs [`set_nodal_masses`](Self::set_nodal_masses) again.
    pub fn set_options(&mut self, options: ContactOptions) -> Result<(), ContactError> {
        options.validate()?;
        if options.stiffness != self.opts.stiffness {
            self.masses_set = false;
            if let Stiffness::Constant(k) = options.stiffness {
                self.node_k.fill(k);
                self.refresh_law();
            }
        }
        self.opts = options;
        self.margin = options.margin_factor * self.gap;
        self.list_valid = false;
        Ok(())
    }

    /// Sets the stiffness rule (validated). See [`Stiffness`].
    pub fn set_stiffness(&mut self, stiffness: Stiffness) -> Result<(), ContactError> {
        let mut o = self.opts;
        o.stiffness = stiffness;
        self.set_options(o)
    }

    /// Gives the nodal masses (kg, one per node, positive) and the time step `dt` (s) used by
    /// [`Stiffness::MassScaled`]: node `i` gets `k_i = factor·m_i/dt²`, a pair its stiffness
    /// from these (see [`Stiffness::MassScaled`]). For a relaxation with fictitious masses sized for `dt = 1`, pass `dt = 1`.
    /// Ignored (but validated) under `Stiffness::Constant`.
    pub fn set_nodal_masses(&mut self, masses: &[f64], dt: f64) -> Result<(), ContactError> {
        if masses.len() != self.n_nodes {
            return Err(ContactError::LengthMismatch {
                what: "masses",
                per: "node",
                expected: self.n_nodes,
                got: masses.len(),
            });
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ContactError::BadTimeStep(dt));
        }
        if let Some((node, &mass)) = masses
            .iter()
            .enumerate()
            .find(|(_, m)| !(m.is_finite() && **m > 0.0))
        {
            return Err(ContactError::BadMass { node, mass });
        }
        if let Stiffness::MassScaled { factor } = self.opts.stiffness {
            let c = factor / (dt * dt);
            for (k, m) in self.node_k.iter_mut().zip(masses) {
                *k = c * m;
            }
            self.refresh_law();
            self.masses_set = true;
        }
        Ok(())
    }

    /// Per-triangle "active" flags (one per triangle). An inactive triangle is no contact
    /// surface: no vertex is tested against it, its edges only take part if their other
    /// triangle is active, and its nodes are contact vertices only if they belong to another
    /// active triangle.
    pub fn set_triangle_active(&mut self, active: &[bool]) -> Result<(), ContactError> {
        if active.len() != self.triangles.len() {
            return Err(ContactError::LengthMismatch {
                what: "triangle_active",
                per: "triangle",
                expected: self.triangles.len(),
                got: active.len(),
            });
        }
        self.tri_active.copy_from_slice(active);
        self.refresh_masks();
        Ok(())
    }

    /// Per-node exclusions (one per node). An excluded node is never a contact vertex and its
    /// edges take no part in edge–edge pairs; it remains a corner of its triangles, so other
    /// vertices still meet those faces.
    pub fn set_node_excluded(&mut self, excluded: &[bool]) -> Result<(), ContactError> {
        if excluded.len() != self.n_nodes {
            return Err(ContactError::LengthMismatch {
                what: "node_excluded",
                per: "node",
                expected: self.n_nodes,
                got: excluded.len(),
            });
        }
        self.node_excluded.copy_from_slice(excluded);
        self.refresh_masks();
        Ok(())
    }

    fn refresh_masks(&mut self) {
        self.masks = masks(
            self.n_nodes,
            &self.triangles,
            &self.edges,
            &self.edge_tris,
            &self.tri_active,
            &self.node_excluded,
        );
        self.refresh_ie_weights();
        self.list_valid = false;
    }

    fn refresh_ie_weights(&mut self) {
        (self.ie_edge_w, self.ie_node_w) =
            ie_weights(self.n_nodes, &self.edges, &self.edge_tris, &self.tri_active);
    }

    /// Start of a step (a new load or constraint set): the next bend pass takes the weights
    /// the geometry gives, and the passes after it never lower an edge's weight until the
    /// next restart ([`crate::edge_weight`], "monotone bend weights").
    pub fn restart_bend_weights(&mut self) {
        self.bend_valid = false;
        self.bend_monotone = false;
    }

    /// Forces the broad phase at the next step (e.g. after positions were reset).
    pub fn invalidate(&mut self) {
        self.list_valid = false;
    }

    /// Candidate-list builds so far (broad-phase runs).
    pub fn list_builds(&self) -> u64 {
        self.list_builds
    }

    /// BVH rebuilds so far (the first build included).
    pub fn bvh_rebuilds(&self) -> u64 {
        self.bvh_rebuilds
    }

    /// One contact evaluation at `positions` (one per node): **adds** the contact forces (N)
    /// to `forces_out` (one per node) and returns the statistics, energy included.
    /// Deterministic: the same bits for any number of rayon threads.
    pub fn compute(
        &mut self,
        positions: &[P],
        forces_out: &mut [P],
    ) -> Result<ContactStats, ContactError> {
        let n = self.n_nodes;
        for (what, len) in [
            ("positions", positions.len()),
            ("forces_out", forces_out.len()),
        ] {
            if len != n {
                return Err(ContactError::LengthMismatch {
                    what,
                    per: "node",
                    expected: n,
                    got: len,
                });
            }
        }
        if matches!(self.opts.stiffness, Stiffness::MassScaled { .. }) && !self.masses_set {
            return Err(ContactError::MassesNotSet);
        }
        let mut stats = ContactStats::default();
        let t0 = Instant::now();
        self.evals += 1;

        // 1. Skin check: largest squared displacement since the list was built (an infinite
        //    value flags a non-finite position, looked up only then).
        let margin = self.margin;
        let small = n < SKIN_SEQUENTIAL_BELOW;
        // The third figure: the largest squared displacement since the last bend pass, in
        // units of BEND_REFRESH × the node's own gap.
        // Each node's displacement since the last inner refresh is kept for the narrow
        // phase's relative drifts ([`Skip`]).
        let skin = |((((xs, x0s), x1s), (xbs, gs)), us): SkinChunk<'_>| {
            let (mut m, mut mi, mut mb) = (0.0f64, 0.0f64, 0.0f64);
            for (((((x, x0), x1), xb), g), u) in xs
                .iter()
                .zip(x0s)
                .zip(x1s)
                .zip(xbs)
                .zip(gs)
                .zip(us.iter_mut())
            {
                let d2 = (x[0] - x0[0]).powi(2) + (x[1] - x0[1]).powi(2) + (x[2] - x0[2]).powi(2);
                *u = [x[0] - x1[0], x[1] - x1[1], x[2] - x1[2]];
                let di = u[0].powi(2) + u[1].powi(2) + u[2].powi(2);
                let db = (x[0] - xb[0]).powi(2) + (x[1] - xb[1]).powi(2) + (x[2] - xb[2]).powi(2);
                m = if d2.is_finite() {
                    m.max(d2)
                } else {
                    f64::INFINITY
                };
                mi = mi.max(di);
                mb = mb.max(db / (BEND_REFRESH * g).powi(2));
            }
            (m, mi, mb)
        };
        // f64::max is associative and commutative: the same result for any split.
        let max3 =
            |a: (f64, f64, f64), b: (f64, f64, f64)| (a.0.max(b.0), a.1.max(b.1), a.2.max(b.2));
        let (mut worst, mut worst_inner, worst_bend) = if small {
            skin((
                (
                    ((positions, &self.x_ref), &self.x_inner),
                    (&self.x_bend, &self.node_gap),
                ),
                &mut self.u_inner,
            ))
        } else {
            positions
                .par_chunks(CHUNK)
                .zip(self.x_ref.par_chunks(CHUNK))
                .zip(self.x_inner.par_chunks(CHUNK))
                .zip(
                    self.x_bend
                        .par_chunks(CHUNK)
                        .zip(self.node_gap.par_chunks(CHUNK)),
                )
                .zip(self.u_inner.par_chunks_mut(CHUNK))
                .map(skin)
                .reduce(|| (0.0, 0.0, 0.0), max3)
        };
        if !worst.is_finite()
            && let Some(node) = positions
                .iter()
                .position(|p| p.iter().any(|x| !x.is_finite()))
        {
            return Err(ContactError::NonFinitePosition { node });
        }
        // Where the largest displacement has used up a margin, the drift about the
        // displacements' common part ([`DriftBoxes`]), which bounds every pair's relative drift as
        // the largest one does, may not have: a second pass over the nodes then gives it.
        let inner_m = self.inner_margin();
        if (self.list_valid && worst > margin * margin)
            || (self.inner_valid && worst_inner > inner_m * inner_m)
        {
            let b = DriftBoxes::of(positions, &self.x_ref, &self.u_inner, small);
            worst = worst.min(DriftBoxes::half_diagonal2(&b.list));
            worst_inner = worst_inner.min(DriftBoxes::half_diagonal2(&b.inner));
        }
        // Bend weights of the edges (edge–edge pairs exist only between bent edges), frozen
        // between bend passes: a pass over all edges when some node has moved BEND_REFRESH ×
        // its gap since the last one (a rule of the motion alone, so the weights, hence the
        // forces, do not depend on the margins or on when the lists were built). An edge not
        // eligible at the last build that is bent now joins the edge–edge list.
        let will_build = !self.list_valid || worst > margin * margin;
        let mut ee_stale = false;
        self.bends_full = false;
        if self.opts.edge_edge && (!self.bend_valid || worst_bend > 1.0) {
            ee_stale = self.update_bends(positions);
            self.bends_full = true;
            self.x_bend.copy_from_slice(positions);
            self.bend_valid = true;
            stats.bends_refreshed = true;
            if ee_stale && !will_build {
                let (on, elig, bend) = (&self.masks.edge_on, &self.edge_eligible, &self.edge_bend);
                self.new_edges.clear();
                self.new_edges
                    .extend((0..self.edges.len() as u32).filter(|&e| {
                        on[e as usize] && !elig[e as usize] && bend[e as usize] > 0.0
                    }));
            }
        }
        if will_build {
            if self.list_valid {
                // Forced by the skin check: the margin may adapt (mask changes and
                // invalidations say nothing about the motion).
                self.adapt_margin();
            }
            stats.bvh_rebuilt = self.build_list(positions);
            stats.list_rebuilt = true;
        } else if ee_stale {
            self.extend_edge_list();
            stats.edge_list_rebuilt = true;
        }
        stats.margin = self.margin;
        let inner = self.inner_margin();
        if stats.list_rebuilt || !self.inner_valid || worst_inner > inner * inner {
            self.refresh_inner(positions);
            stats.inner_list_rebuilt = true;
            self.inner_drift = 0.0;
        } else {
            self.inner_drift = worst_inner.sqrt();
        }
        stats.candidates = self.candidate_count();
        let t1 = Instant::now();
        stats.broad_phase = t1 - t0;

        // 3. Narrow phase.
        self.narrow(positions, forces_out, &mut stats);
        stats.narrow_phase = t1.elapsed();
        Ok(stats)
    }

    /// The adaptive margin rule ([`ContactOptions::adaptive_margin`]), before a list build
    /// forced by the skin check. With `B` the work of the last build, `I` the evaluations it
    /// lasted and `S` the work of the last step (see [`MARGIN_SHRINK_BELOW`]): double the
    /// margin (up to [`MARGIN_CAP_ALTITUDE`] × the median altitude) when `B/I > S` (the
    /// rebuilds dominate) and the list holds at most a quarter of the crowding limit
    /// [`MARGIN_SHRINK_ABOVE`] per contact vertex (doubling the margin can about quadruple
    /// it, and should not make it crowded); halve it (not below `margin_factor·gap`) when the list was crowded
    /// (more than [`MARGIN_SHRINK_ABOVE`] candidates per contact vertex), or when
    /// `B/I < S/8` and the inner lists hold more entries than there are nodes. Depends on
    /// counts only: the same margins for any number of threads.
    fn adapt_margin(&mut self) {
        if !self.opts.adaptive_margin {
            return;
        }
        let floor = self.opts.margin_factor * self.gap;
        let cap = if self.margin_cap.is_finite() {
            self.margin_cap.max(floor)
        } else {
            floor
        };
        let interval = (self.evals - self.evals_at_build).max(1);
        let density = self.build_candidates as f64 / self.masks.vertices.len().max(1) as f64;
        let amortised = self.build_work as f64 / interval as f64;
        let step = (self.n_nodes + self.inner_len) as f64;
        let list_heavy = self.inner_len > self.n_nodes;
        if density > MARGIN_SHRINK_ABOVE || (amortised < MARGIN_SHRINK_BELOW * step && list_heavy) {
            self.margin = (0.5 * self.margin).max(floor);
        } else if amortised > step && 4.0 * density <= MARGIN_SHRINK_ABOVE {
            self.margin = (2.0 * self.margin).min(cap);
        }
    }

    /// `MARGIN_CAP_ALTITUDE` × the median altitude `2·area/longest edge` of the active
    /// triangles at `positions` (m).
    fn margin_cap_of(&self, positions: &[P]) -> f64 {
        let x = |i: u32| Vector::from_array(positions[i as usize]);
        let mut h: Vec<f64> = self
            .triangles
            .iter()
            .zip(&self.tri_active)
            .filter(|(_, on)| **on)
            .map(|(t, _)| {
                let [a, b, c] = t.map(x);
                let twice_area = (b - a).cross(c - a).length();
                let longest = (b - a)
                    .length_squared()
                    .max((c - b).length_squared())
                    .max((a - c).length_squared())
                    .sqrt();
                if longest > 0.0 {
                    twice_area / longest
                } else {
                    0.0
                }
            })
            .filter(|h| h.is_finite())
            .collect();
        if h.is_empty() {
            return 0.0;
        }
        let mid = h.len() / 2;
        let (_, median, _) = h.select_nth_unstable_by(mid, f64::total_cmp);
        MARGIN_CAP_ALTITUDE * *median
    }

    /// Edges that became bent since the last list build join the edge–edge list without a
    /// new broad phase: each is queried, at the positions of that build, against the edge
    /// tree (boxes fattened by `r = gap + 2·margin` there) and then inserted into it, so the
    /// pairs among the newcomers are found too. The list stays complete for the same reason
    /// as at a build: a pair within the gap while every node is within `margin` of its
    /// position at the build was closer than `r` at the build. (Before: the whole edge list
    /// was rebuilt, which on the nasa-b1 clefting test, whose every edge is bent, cost as
    /// much as the list builds themselves.)
    fn extend_edge_list(&mut self) {
        let r = self.gap + 2.0 * self.margin;
        for &a in &self.new_edges {
            self.edge_sticky[a as usize] = true;
        }
        if !self.edge_tree.built || 4 * self.new_edges.len() > self.eligible_edges.len() {
            // Few edges in the tree (or none): build it afresh over all eligible edges, and
            // the edge–edge inner list at the positions of the last inner refresh (the drift
            // is measured from there).
            let xr = std::mem::take(&mut self.x_ref);
            self.build_edge_list(&xr, r);
            self.x_ref = xr;
            let xi = std::mem::take(&mut self.x_inner);
            self.refresh_inner_ee(&xi);
            self.x_inner = xi;
            return;
        }
        self.ee_new.clear();
        let fat = Vector::splat(r);
        let excl = Exclusion::new(&self.nbr_start, &self.nbr, self.opts.exclusion_rings);
        let xr = &self.x_ref;
        let x = |i: u32| Vector::from_array(xr[i as usize]);
        let edges = &self.edges;
        let bvh = &mut self.edge_tree.bvh;
        for &a in &self.new_edges {
            let e = edges[a as usize];
            let (p0, p1) = (x(e[0]), x(e[1]));
            self.hits.clear();
            self.hits
                .extend(bvh.intersect_aabb(&Aabb::new(p0.min(p1), p0.max(p1))));
            for &leaf in &self.hits {
                let b = self.eligible_edges[leaf as usize];
                let f = edges[b as usize];
                if excl.ee(e, f) {
                    continue;
                }
                let (q0, q1) = (x(f[0]), x(f[1]));
                // The pair's own radius (as at a build).
                let rp = r - self.gap + self.edge_gap[a as usize].min(self.edge_gap[b as usize]);
                if segment_segment_lower_bound(p0, p1, q0, q1) >= rp {
                    continue;
                }
                let ss = segment_segment(p0, p1, q0, q1);
                if (ss.p - ss.q).length_squared() < rp * rp {
                    self.ee_new.push(EeCand {
                        a: a.min(b),
                        b: a.max(b),
                    });
                }
            }
            let bx = exact_box(&[xr[e[0] as usize], xr[e[1] as usize]]);
            bvh.insert(
                Aabb::new(bx.mins - fat, bx.maxs + fat),
                self.eligible_edges.len() as u32,
            );
            self.eligible_edges.push(a);
            self.edge_eligible[a as usize] = true;
            self.edge_sticky[a as usize] = true;
        }
        self.merge_new_pairs();
    }

    /// Merges the sorted new edge–edge pairs `ee_new` into the sorted list `ee`, and the inner
    /// list with them: the old entries keep their distances (their indices shift by the new
    /// pairs sorted before them), the new pairs closer than `g + 2·inner margin` (`g` the pair's gap) at the
    /// positions of the last inner refresh join with their distance there. Integer work over
    /// the list, no distance recomputed: the same inner list as a refresh at those positions.
    fn merge_new_pairs(&mut self) {
        self.ee_new.sort_unstable();
        self.ee_new.dedup();
        let n_old = self.ee.len();
        // Old index → new index, and the new index of each new pair.
        self.old_to_new.clear();
        self.new_pos.clear();
        self.ee_merged.clear();
        let (mut i, mut j) = (0, 0);
        while i < n_old || j < self.ee_new.len() {
            let take_old = j == self.ee_new.len() || (i < n_old && self.ee[i] < self.ee_new[j]);
            let k = self.ee_merged.len() as u32;
            if take_old {
                self.ee_merged.push(self.ee[i]);
                self.old_to_new.push(k);
                i += 1;
            } else {
                self.ee_merged.push(self.ee_new[j]);
                self.new_pos.push(k);
                j += 1;
            }
        }
        std::mem::swap(&mut self.ee, &mut self.ee_merged);
        // Inner entries by new global index: the old ones (ascending, the map is monotonic)
        // merged with the new ones within the inner radius at `x_inner`.
        let r_in = 2.0 * self.inner_margin();
        let xi = &self.x_inner;
        let x = |i: u32| Vector::from_array(xi[i as usize]);
        let edges = &self.edges;
        let edge_gap = &self.edge_gap;
        self.inner_new.clear();
        for (c, &k) in self.ee_new.iter().zip(&self.new_pos) {
            let (e, f) = (edges[c.a as usize], edges[c.b as usize]);
            let (p0, p1, q0, q1) = (x(e[0]), x(e[1]), x(f[0]), x(f[1]));
            let g = edge_gap[c.a as usize].min(edge_gap[c.b as usize]);
            if segment_segment_lower_bound(p0, p1, q0, q1) < g + r_in {
                let ss = segment_segment(p0, p1, q0, q1);
                let clearance = (ss.p - ss.q).length() - g;
                if clearance < r_in {
                    self.inner_new.push((k, clearance));
                }
            }
        }
        self.inner_all.clear();
        let nee_old = n_old.div_ceil(CHUNK);
        let mut jn = 0;
        for ci in 0..nee_old.min(self.ee_inner.len()) {
            for &(li, d) in &self.ee_inner[ci] {
                let k = self.old_to_new[ci * CHUNK + li as usize];
                while jn < self.inner_new.len() && self.inner_new[jn].0 < k {
                    self.inner_all.push(self.inner_new[jn]);
                    jn += 1;
                }
                self.inner_all.push((k, d));
            }
        }
        self.inner_all.extend_from_slice(&self.inner_new[jn..]);
        let nee = self.ee.len().div_ceil(CHUNK);
        if self.ee_inner.len() < nee {
            self.ee_inner.resize_with(nee, Vec::new);
        }
        for chunk in &mut self.ee_inner[..nee] {
            chunk.clear();
        }
        for &(k, d) in &self.inner_all {
            let k = k as usize;
            self.ee_inner[k / CHUNK].push(((k % CHUNK) as u32, d));
        }
        self.ee_summaries();
    }

    /// Unit normals of all triangles, then the rise `ρ` (m; ∞ on a free edge) and the bend
    /// weight of every edge (see [`crate::edge_weight`]).
    fn update_bends(&mut self, positions: &[P]) -> bool {
        let tris = &self.triangles;
        let x = |i: u32| Vector::from_array(positions[i as usize]);
        fill_parallel(&mut self.tri_normal, tris.len(), |t| {
            let [a, b, c] = tris[t].map(x);
            normal(a, b, c).0
        });
        let ne = self.edges.len();
        self.edge_rise2.resize(ne, 0.0);
        self.edge_bend.resize(ne, 0.0);
        let tn = &self.tri_normal;
        let normal_of = |t: u32| tn[t as usize];
        let edge_tris = &self.edge_tris;
        let edge_flip = &self.edge_flip;
        let edges = &self.edges;
        let edge_gap = &self.edge_gap;
        let check = self.list_valid && self.edge_eligible.len() == ne;
        let monotone = self.bend_monotone;
        let (elig, on) = (&self.edge_eligible, &self.masks.edge_on);
        // One pass per edge: squared rise, weight, and whether an edge not eligible at the
        // last list build is bent now.
        let body = |(ci, (r2s, ws)): (usize, (&mut [f64], &mut [f64]))| {
            let mut stale = false;
            for (k, (r2, w)) in r2s.iter_mut().zip(ws.iter_mut()).enumerate() {
                let e = ci * CHUNK + k;
                let before = *w;
                (*r2, *w) =
                    edge_rise_weight(e, edges, edge_tris, edge_flip, &normal_of, &x, edge_gap[e]);
                if monotone {
                    *w = w.max(before);
                }
                stale |= check && *w > 0.0 && on[e] && !elig[e];
            }
            stale
        };
        let stale = if self.n_nodes < SEQUENTIAL_BELOW {
            self.edge_rise2
                .chunks_mut(CHUNK)
                .zip(self.edge_bend.chunks_mut(CHUNK))
                .enumerate()
                .map(body)
                .fold(false, |a, b| a | b)
        } else {
            self.edge_rise2
                .par_chunks_mut(CHUNK)
                .zip(self.edge_bend.par_chunks_mut(CHUNK))
                .enumerate()
                .map(body)
                .reduce(|| false, |a, b| a | b)
        };
        self.bend_monotone = true;
        stale
    }

    /// Broad phase: refreshes the BVHs and rebuilds the candidate lists. Returns whether a
    /// BVH was rebuilt.
    fn build_list(&mut self, positions: &[P]) -> bool {
        self.list_builds += 1;
        self.x_ref.copy_from_slice(positions);
        self.list_valid = true;
        self.evals_at_build = self.evals;
        self.hits_count
            .store(0, std::sync::atomic::Ordering::Relaxed);
        if self.margin_cap.is_nan() {
            self.margin_cap = self.margin_cap_of(positions);
        }
        let r = self.gap + 2.0 * self.margin;
        let fat = Vector::splat(r);

        // Leaf boxes.
        let tris = &self.triangles;
        fill_parallel(&mut self.tri_tree.updates, tris.len(), |i| {
            let t = tris[i];
            let b = exact_box(&[
                positions[t[0] as usize],
                positions[t[1] as usize],
                positions[t[2] as usize],
            ]);
            (Aabb::new(b.mins - fat, b.maxs + fat), i as u32, 0.0)
        });
        let force = self.list_builds_since_bvh_rebuild + 1 >= self.opts.bvh_rebuild_every;
        let small = self.n_nodes < SEQUENTIAL_BELOW;
        let ratio = self.opts.bvh_rebuild_ratio;
        let mut rebuilt = false;
        if self.opts.vertex_triangle {
            rebuilt |= self.tri_tree.update(&mut self.ws, ratio, force, small);
        }
        if rebuilt {
            self.bvh_rebuilds += 1;
            self.list_builds_since_bvh_rebuild = 0;
        } else {
            self.list_builds_since_bvh_rebuild += 1;
        }

        // Vertex–triangle candidates, per chunk of contact vertices.
        std::mem::swap(&mut self.vt_chunks, &mut self.vt_old_chunks);
        let old_n = self.vt_nchunks;
        self.vt_nchunks = 0;
        if self.opts.vertex_triangle && self.tri_tree.built {
            let verts = &self.masks.vertices;
            let nchunks = verts.len().div_ceil(CHUNK);
            for bufs in [&mut self.vt_chunks, &mut self.vt_old_chunks] {
                if bufs.len() < nchunks {
                    bufs.resize_with(nchunks, Vec::new);
                }
            }
            let bvh = &self.tri_tree.bvh;
            let hits = &self.hits_count;
            let tri_active = &self.tri_active;
            let node_gap = &self.node_gap;
            let margin = self.margin;
            let excl = Exclusion::new(&self.nbr_start, &self.nbr, self.opts.exclusion_rings);
            let old = &self.vt_old_chunks[..old_n.min(nchunks)];
            for_each_split!(
                small,
                verts
                    .chunks(CHUNK)
                    .zip(self.vt_chunks[..nchunks].iter_mut())
                    .enumerate(),
                verts
                    .par_chunks(CHUNK)
                    .zip(self.vt_chunks[..nchunks].par_iter_mut())
                    .enumerate(),
                |(ci, (vs, out)): (usize, (&[u32], &mut Vec<VtCand>))| {
                    out.clear();
                    let mut n_hits = 0;
                    for &v in vs {
                        let p = Vector::from_array(positions[v as usize]);
                        let q = Aabb::new(p, p);
                        let start = out.len();
                        for t in bvh.intersect_aabb(&q) {
                            n_hits += 1;
                            let tri = tris[t as usize];
                            if !tri_active[t as usize] || excl.vt(v, &tri) {
                                continue;
                            }
                            // The pair's own radius: its gap (≤ the largest, `r`'s) + 2·margin.
                            let rp = vt_gap_bound(node_gap, v, &tri) + 2.0 * margin;
                            let [a, b, c] = tri.map(|i| Vector::from_array(positions[i as usize]));
                            if point_triangle_lower_bound(p, a, b, c) >= rp {
                                continue;
                            }
                            let pt = point_triangle(p, a, b, c);
                            if (p - pt.closest).length_squared() < rp * rp {
                                out.push(VtCand { v, t, side: 0 });
                            }
                        }
                        out[start..].sort_unstable();
                    }
                    hits.fetch_add(n_hits, std::sync::atomic::Ordering::Relaxed);
                    // Carry the remembered sides over (both lists sorted by (v, t)).
                    if let Some(old) = old.get(ci) {
                        let mut j = 0;
                        for c in out.iter_mut() {
                            while j < old.len() && (old[j].v, old[j].t) < (c.v, c.t) {
                                j += 1;
                            }
                            if j < old.len() && (old[j].v, old[j].t) == (c.v, c.t) {
                                c.side = old[j].side;
                            }
                        }
                    }
                }
            );
            self.vt_nchunks = nchunks;
        }

        self.build_edge_list(positions, r);
        self.build_candidates = self.candidate_count();
        self.build_work = self.triangles.len()
            + self.masks.vertices.len()
            + self.eligible_edges.len()
            + self.hits_count.load(std::sync::atomic::Ordering::Relaxed);
        rebuilt
    }

    /// Edge–edge broad phase at `positions` with search radius `r`: the eligible edges (on,
    /// and a rise past `RISE_ELIGIBLE·gap` or free), a BVH built afresh over them, and the
    /// pairs closer than `r − gap + g` (`g` the pair's gap). Run with every list build (`r = gap + 2·margin`), and by
    /// [`extend_edge_list`](Self::extend_edge_list) at the positions of the last build when
    /// many edges became bent since then.
    fn build_edge_list(&mut self, positions: &[P], r: f64) {
        let fat = Vector::splat(r);
        let small = self.n_nodes < SEQUENTIAL_BELOW;
        let ratio = self.opts.bvh_rebuild_ratio;
        let edges = &self.edges;
        // Eligible edges: on, and with a rise past RISE_ELIGIBLE·gap (half the rise at which
        // a bend weight starts) or free; the edge tree is built afresh over them.
        self.edge_eligible.clear();
        self.eligible_edges.clear();
        if self.opts.edge_edge {
            let rho2 = &self.edge_rise2;
            let on = &self.masks.edge_on;
            let edge_gap = &self.edge_gap;
            let r_min2 = |e: usize| (RISE_ELIGIBLE * edge_gap[e]).powi(2);
            self.edge_sticky.resize(edges.len(), false);
            let sticky = &self.edge_sticky;
            // An edge whose (monotone) bend weight is positive stays eligible even where its
            // rise has fallen since: its pairs must not vanish at a list build.
            let bend = &self.edge_bend;
            let weighted = |e: usize| bend.get(e).is_some_and(|&b| b > 0.0);
            self.edge_eligible.extend(
                (0..edges.len())
                    .map(|e| on[e] && (rho2[e] > r_min2(e) || sticky[e] || weighted(e))),
            );
            self.eligible_edges
                .extend((0..edges.len() as u32).filter(|&e| self.edge_eligible[e as usize]));
        } else {
            self.edge_eligible.resize(edges.len(), false);
        }
        let elig = &self.eligible_edges;
        fill_parallel(&mut self.edge_tree.updates, elig.len(), |i| {
            let e = edges[elig[i] as usize];
            let b = exact_box(&[positions[e[0] as usize], positions[e[1] as usize]]);
            (Aabb::new(b.mins - fat, b.maxs + fat), i as u32, 0.0)
        });
        self.edge_tree.built = false;
        if self.opts.edge_edge {
            // Always built afresh (over the eligible edges): not counted as a BVH rebuild.
            self.edge_tree.update(&mut self.ws, ratio, false, small);
        }
        // Edge–edge candidates.
        self.ee.clear();
        if self.opts.edge_edge && self.edge_tree.built {
            let elist = &self.eligible_edges;
            let nchunks = elist.len().div_ceil(CHUNK);
            if self.ee_chunks.len() < nchunks {
                self.ee_chunks.resize_with(nchunks, Vec::new);
            }
            let bvh = &self.edge_tree.bvh;
            let hits = &self.hits_count;
            let eligible = &self.eligible_edges;
            let edge_gap = &self.edge_gap;
            // The pair's own radius: `r` less what its gap is below the largest.
            let slack = self.gap;
            let excl = Exclusion::new(&self.nbr_start, &self.nbr, self.opts.exclusion_rings);
            for_each_split!(
                small,
                elist
                    .chunks(CHUNK)
                    .zip(self.ee_chunks[..nchunks].iter_mut()),
                elist
                    .par_chunks(CHUNK)
                    .zip(self.ee_chunks[..nchunks].par_iter_mut()),
                |(es, out): (&[u32], &mut Vec<EeCand>)| {
                    out.clear();
                    let mut n_hits = 0;
                    for &ea in es {
                        let e = edges[ea as usize];
                        let (p0, p1) = (
                            Vector::from_array(positions[e[0] as usize]),
                            Vector::from_array(positions[e[1] as usize]),
                        );
                        let q = Aabb::new(p0.min(p1), p0.max(p1));
                        let start = out.len();
                        for leaf in bvh.intersect_aabb(&q) {
                            n_hits += 1;
                            let eb = eligible[leaf as usize];
                            if eb <= ea {
                                continue;
                            }
                            let f = edges[eb as usize];
                            if excl.ee(e, f) {
                                continue;
                            }
                            let (q0, q1) = (
                                Vector::from_array(positions[f[0] as usize]),
                                Vector::from_array(positions[f[1] as usize]),
                            );
                            let rp = r - slack + edge_gap[ea as usize].min(edge_gap[eb as usize]);
                            if segment_segment_lower_bound(p0, p1, q0, q1) >= rp {
                                continue;
                            }
                            let ss = segment_segment(p0, p1, q0, q1);
                            if (ss.p - ss.q).length_squared() < rp * rp {
                                out.push(EeCand { a: ea, b: eb });
                            }
                        }
                        out[start..].sort_unstable();
                    }
                    hits.fetch_add(n_hits, std::sync::atomic::Ordering::Relaxed);
                }
            );
            for c in &self.ee_chunks[..nchunks] {
                self.ee.extend_from_slice(c);
            }
        }
    }

    /// Inner lists: the vertex–triangle and edge–edge candidates closer than
    /// `g + 2·inner margin` now (`g` each pair's gap), with their clearances `d − g`; the other vertex–triangle pairs forget
    /// their side (as a pair clearly apart does in the narrow phase).
    fn refresh_inner(&mut self, positions: &[P]) {
        self.x_inner.copy_from_slice(positions);
        self.inner_valid = true;
        let nvt = self.vt_nchunks;
        if self.vt_inner.len() < nvt {
            self.vt_inner.resize_with(nvt, Vec::new);
        }
        let r_in = 2.0 * self.inner_margin();
        let tris = &self.triangles;
        let node_gap = &self.node_gap;
        let x = |i: u32| Vector::from_array(positions[i as usize]);
        // Sequential for a short list (the work is per candidate, not per node).
        let small = self.candidate_count() - self.ee.len() < SEQUENTIAL_BELOW;
        for_each_split!(
            small,
            self.vt_chunks[..nvt]
                .iter_mut()
                .zip(self.vt_inner[..nvt].iter_mut()),
            self.vt_chunks[..nvt]
                .par_iter_mut()
                .zip(self.vt_inner[..nvt].par_iter_mut()),
            |(cands, inner): (&mut Vec<VtCand>, &mut Vec<InnerVt>)| {
                inner.clear();
                for (i, c) in cands.iter_mut().enumerate() {
                    let p = x(c.v);
                    let tri = tris[c.t as usize];
                    let g = vt_gap_bound(node_gap, c.v, &tri);
                    let [a, b, cc] = tri.map(x);
                    let clearance = if point_triangle_lower_bound(p, a, b, cc) < g + r_in {
                        (p - point_triangle(p, a, b, cc).closest).length() - g
                    } else {
                        f64::INFINITY
                    };
                    if clearance < r_in {
                        inner.push(InnerVt {
                            i: i as u32,
                            v: c.v,
                            t: c.t,
                            tri,
                            c0: clearance,
                        });
                    } else {
                        c.side = 0;
                    }
                }
            }
        );
        self.vt_min.clear();
        self.vt_sided.clear();
        for (inner, cands) in self.vt_inner[..nvt].iter().zip(&self.vt_chunks[..nvt]) {
            self.vt_min
                .push(inner.iter().map(|e| e.c0).fold(f64::INFINITY, f64::min));
            self.vt_sided
                .push(inner.iter().any(|e| cands[e.i as usize].side != 0));
        }
        self.refresh_inner_ee(positions);
    }

    /// Smallest clearance `c₀` of every edge–edge inner chunk.
    fn ee_summaries(&mut self) {
        let nee = self.ee.len().div_ceil(CHUNK);
        self.ee_min.clear();
        self.ee_min.extend(
            self.ee_inner[..nee]
                .iter()
                .map(|inner| inner.iter().map(|e| e.1).fold(f64::INFINITY, f64::min)),
        );
    }

    /// The edge–edge part of [`refresh_inner`](Self::refresh_inner), at `positions`.
    fn refresh_inner_ee(&mut self, positions: &[P]) {
        let r_in = 2.0 * self.inner_margin();
        let x = |i: u32| Vector::from_array(positions[i as usize]);
        let small = self.ee.len() < SEQUENTIAL_BELOW;
        let edge_gap = &self.edge_gap;
        let nee = self.ee.len().div_ceil(CHUNK);
        if self.ee_inner.len() < nee {
            self.ee_inner.resize_with(nee, Vec::new);
        }
        let edges = &self.edges;
        for_each_split!(
            small,
            self.ee.chunks(CHUNK).zip(self.ee_inner[..nee].iter_mut()),
            self.ee
                .par_chunks(CHUNK)
                .zip(self.ee_inner[..nee].par_iter_mut()),
            |(cands, inner): (&[EeCand], &mut Vec<(u32, f64)>)| {
                inner.clear();
                for (i, c) in cands.iter().enumerate() {
                    let (e, f) = (edges[c.a as usize], edges[c.b as usize]);
                    let (p0, p1, q0, q1) = (x(e[0]), x(e[1]), x(f[0]), x(f[1]));
                    let g = edge_gap[c.a as usize].min(edge_gap[c.b as usize]);
                    let clearance = if segment_segment_lower_bound(p0, p1, q0, q1) < g + r_in {
                        let ss = segment_segment(p0, p1, q0, q1);
                        (ss.p - ss.q).length() - g
                    } else {
                        f64::INFINITY
                    };
                    if clearance < r_in {
                        inner.push((i as u32, clearance));
                    }
                }
            }
        );
        self.ee_summaries();
    }

    fn narrow(&mut self, positions: &[P], forces_out: &mut [P], stats: &mut ContactStats) {
        let nvt = self.vt_nchunks;
        let nee = self.ee.len().div_ceil(CHUNK);
        if self.act_chunks.len() < nvt {
            self.act_chunks.resize_with(nvt, Vec::new);
        }
        if self.cls_chunks.len() < nvt {
            self.cls_chunks.resize_with(nvt, VtScratch::default);
        }
        let act_vt = &mut self.act_chunks[..nvt];
        let tris = &self.triangles;
        let edges = &self.edges;
        let tri_edges = &self.tri_edges;
        let node_k = &self.node_k;
        let node_law = &self.node_law;
        let edge_gap = &self.edge_gap;
        let ie = (self.opts.vertex_rule == VertexRule::InclusionExclusion)
            .then_some((self.ie_edge_w.as_slice(), self.ie_node_w.as_slice()));
        let x = |i: u32| Vector::from_array(positions[i as usize]);
        // Unit normals of this step (computed with the bends when edge–edge pairs are on).
        let normals = (self.bends_full && self.tri_normal.len() == tris.len())
            .then_some(self.tri_normal.as_slice());
        // A pair whose clearance (distance − its gap) was `reach` or more at the last inner
        // refresh cannot be within its gap now (`vt_inner` docs), nor one whose clearance
        // exceeds its own nodes' relative drift ([`Skip`]).
        let reach = 2.0 * self.inner_drift;
        let skip = Skip {
            reach,
            u: Some(&self.u_inner),
        };
        let skip = &skip;

        // Vertex–triangle, in chunks that start at a vertex's first candidate, so each
        // vertex's candidates are classified together (feature ownership, module docs).
        // Sequential for short inner lists (the work is per inner candidate).
        let inner_len = self.vt_inner[..nvt].iter().map(Vec::len).sum::<usize>()
            + self.ee_inner[..nee].iter().map(Vec::len).sum::<usize>();
        // The work: entries of the chunks not skipped whole (see `vt_min`).
        let live = self.vt_inner[..nvt]
            .iter()
            .zip(self.vt_min[..nvt].iter().zip(&self.vt_sided[..nvt]))
            .filter(|(_, (m, sided))| **m < reach || **sided)
            .map(|(inner, _)| inner.len())
            .sum::<usize>()
            + self.ee_inner[..nee]
                .iter()
                .zip(&self.ee_min[..nee])
                .filter(|(_, m)| **m < reach)
                .map(|(inner, _)| inner.len())
                .sum::<usize>();
        let small = live < SEQUENTIAL_BELOW;
        self.inner_len = inner_len;
        stats.inner_candidates = inner_len;
        for_each_split!(
            small,
            self.vt_chunks[..nvt]
                .iter_mut()
                .zip(self.vt_inner[..nvt].iter())
                .zip(act_vt.iter_mut().zip(self.cls_chunks[..nvt].iter_mut()))
                .zip(
                    self.vt_min[..nvt]
                        .iter()
                        .zip(self.vt_sided[..nvt].iter_mut())
                ),
            self.vt_chunks[..nvt]
                .par_iter_mut()
                .zip(self.vt_inner[..nvt].par_iter())
                .zip(
                    act_vt
                        .par_iter_mut()
                        .zip(self.cls_chunks[..nvt].par_iter_mut())
                )
                .zip(
                    self.vt_min[..nvt]
                        .par_iter()
                        .zip(self.vt_sided[..nvt].par_iter_mut())
                ),
            |(((cands, inner), (out, cls)), (min_d0, sided)): VtChunkItem<'_>| {
                out.clear();
                cls.near = 0;
                if *min_d0 >= reach && !*sided {
                    return;
                }
                let mut g0 = 0;
                while g0 < inner.len() {
                    let v = inner[g0].v;
                    let mut g1 = g0 + 1;
                    while g1 < inner.len() && inner[g1].v == v {
                        g1 += 1;
                    }
                    let group = &inner[g0..g1];
                    // Sides first: they need no positions. A vertex with a side (the common
                    // case in a fold) is evaluated, its pairs marked far by `reach` alone.
                    let sided = group.iter().any(|e| cands[e.i as usize].side != 0);
                    // (No side here unless `sided`: the test below sees side 0.)
                    let near = sided || group.iter().any(|e| skip.vt(0, e));
                    let skip = if sided { skip.global() } else { *skip };
                    if !near {
                        g0 = g1;
                        continue;
                    }
                    cls.near += 1;
                    if let Some((edge_w, node_w)) = ie {
                        vertex_group_ie(
                            cands,
                            &inner[g0..g1],
                            &mut cls.ids,
                            out,
                            &x,
                            (tri_edges, edges),
                            node_law,
                            normals,
                            skip,
                            (edge_w, node_w),
                        );
                        g0 = g1;
                        continue;
                    }
                    vertex_group(
                        cands,
                        &inner[g0..g1],
                        &mut cls.cls,
                        out,
                        &x,
                        node_law,
                        normals,
                        skip,
                    );
                    g0 = g1;
                }
                *sided = inner.iter().any(|e| cands[e.i as usize].side != 0);
            }
        );

        stats.near_vertices = self.cls_chunks[..nvt].iter().map(|c| c.near).sum();

        if self.ee_act_chunks.len() < nee {
            self.ee_act_chunks.resize_with(nee, Vec::new);
        }
        // Bend weights of the last bend pass (frozen until the next, see `compute`); an
        // edge–edge candidate exists only after one (edge–edge pairs on).
        let bend = &self.edge_bend;
        for_each_split!(
            small,
            self.ee
                .chunks(CHUNK)
                .zip(self.ee_inner[..nee].iter())
                .zip(self.ee_act_chunks[..nee].iter_mut())
                .zip(self.ee_min[..nee].iter()),
            self.ee
                .par_chunks(CHUNK)
                .zip(self.ee_inner[..nee].par_iter())
                .zip(self.ee_act_chunks[..nee].par_iter_mut())
                .zip(self.ee_min[..nee].par_iter()),
            |(((cands, inner), out), min_d0): EeChunkItem<'_>| {
                out.clear();
                if *min_d0 >= reach {
                    return;
                }
                for &(i, d0) in inner {
                    if d0 >= reach {
                        continue;
                    }
                    let c = &cands[i as usize];
                    let (e, f) = (edges[c.a as usize], edges[c.b as usize]);
                    if !skip.ee(&e, &f, d0) {
                        continue;
                    }
                    let (p0, p1, q0, q1) = (x(e[0]), x(e[1]), x(f[0]), x(f[1]));
                    // The pair's gap: the smaller of its edges' (module docs of
                    // `set_node_gaps`); at most `gap`, the largest.
                    let gap = edge_gap[c.a as usize].min(edge_gap[c.b as usize]);
                    if segment_segment_lower_bound(p0, p1, q0, q1) >= gap {
                        continue;
                    }
                    let ss = segment_segment(p0, p1, q0, q1);
                    // Closest point at an endpoint: a vertex–edge or vertex–vertex
                    // configuration, owned by that vertex's vertex–triangle pairs.
                    if ss.s <= 0.0 || ss.s >= 1.0 || ss.t <= 0.0 || ss.t >= 1.0 {
                        continue;
                    }
                    let sep = ss.p - ss.q;
                    let d = sep.length();
                    if d >= gap || d <= 0.0 {
                        continue;
                    }
                    let (be, bf) = (bend[c.a as usize], bend[c.b as usize]);
                    if be == 0.0 || bf == 0.0 {
                        continue;
                    }
                    let (w0, dw) = edge_pair_weight(p0, p1, q0, q1, ss.s, ss.t, gap);
                    if w0 <= 0.0 {
                        continue;
                    }
                    let wt = w0 * be * bf;
                    let u = sep / d;
                    let k = node_k[e[0] as usize]
                        .min(node_k[e[1] as usize])
                        .min(node_k[f[0] as usize])
                        .min(node_k[f[1] as usize]);
                    let pen = gap - d;
                    let phi = 0.5 * k * pen * pen;
                    let fk = u * (wt * k * pen);
                    let bw = [1.0 - ss.s, ss.s, -(1.0 - ss.t), -ss.t];
                    out.push(Active {
                        nodes: [e[0], e[1], f[0], f[1]],
                        f: std::array::from_fn(|i| {
                            (fk * bw[i] - dw[i] * (phi * be * bf)).to_array()
                        }),
                        energy: wt * phi,
                        pen,
                    });
                }
            }
        );

        // 4. Sequential accumulation in list order (vertex–triangle, then edge–edge):
        //    deterministic.
        stats.vertex_triangle_pairs = self.act_chunks[..nvt].iter().map(Vec::len).sum();
        stats.edge_edge_pairs = self.ee_act_chunks[..nee].iter().map(Vec::len).sum();
        for a in self.act_chunks[..nvt]
            .iter()
            .chain(&self.ee_act_chunks[..nee])
            .flatten()
        {
            for i in 0..4 {
                let fo = &mut forces_out[a.nodes[i] as usize];
                fo[0] += a.f[i][0];
                fo[1] += a.f[i][1];
                fo[2] += a.f[i][2];
            }
            stats.energy += a.energy;
            stats.max_penetration = stats.max_penetration.max(a.pen);
        }
    }

    /// Adds to `rows` (one entry per node) a bound of each node's Gershgorin row sum of the
    /// penalty stiffness of the pairs that carried force at the last
    /// [`compute`](Self::compute): for fictitious masses that include contact (dynamic
    /// relaxation sizes each node's mass from its row sum; a node pressed by many pairs, e.g.
    /// under a gathered layer, would otherwise oscillate at the stability limit).
    ///
    /// A pair of stiffness `k` and weights `w` (`f_j = w_j k (g − d) u`) has the stiffness
    /// `k w wᵀ ⊗ u uᵀ`; node `i`'s largest row sum is `k |w_i| Σ_j |w_j| ‖u‖∞‖u‖₁`, which is
    /// `|f_i| Σ_j |f_j| / (2E) · ‖u‖∞‖u‖₁` with `E = ½ k (g − d)²` the pair's energy. The
    /// edge–edge weight-gradient terms are counted by their share of the forces in the same way.
    pub fn add_stiffness_rows(&self, rows: &mut [f64]) {
        let norm = |f: &P| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        let mut add = |nodes: &[u32], f: &[P], energy: f64| {
            if energy.is_nan() || energy <= 0.0 {
                return;
            }
            let total: f64 = f.iter().map(norm).sum();
            for (&a, fi) in nodes.iter().zip(f) {
                let n = norm(fi);
                if n > 0.0 {
                    let inf = fi.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    let one: f64 = fi.iter().map(|x| x.abs()).sum();
                    rows[a as usize] += total * inf * one / (n * 2.0 * energy);
                }
            }
        };
        let nvt = self.vt_nchunks.min(self.act_chunks.len());
        let nee = self.ee.len().div_ceil(CHUNK).min(self.ee_act_chunks.len());
        for a in self.act_chunks[..nvt]
            .iter()
            .chain(&self.ee_act_chunks[..nee])
            .flatten()
        {
            add(&a.nodes, &a.f, a.energy);
        }
    }

    /// Number of candidate pairs in the current Verlet list (both kinds).
    fn candidate_count(&self) -> usize {
        self.vt_chunks[..self.vt_nchunks]
            .iter()
            .map(Vec::len)
            .sum::<usize>()
            + self.ee.len()
    }

    /// The current candidate pairs (for tests and diagnostics): vertex–triangle as
    /// `(vertex, triangle)` and edge–edge as pairs of node pairs, both sorted.
    pub fn candidates(&self) -> CandidatePairs {
        let vt = self.vt_chunks[..self.vt_nchunks]
            .iter()
            .flatten()
            .map(|c| (c.v, c.t))
            .collect();
        let ee = self
            .ee
            .iter()
            .map(|c| (self.edges[c.a as usize], self.edges[c.b as usize]))
            .collect();
        (vt, ee)
    }
}

/// Squared rise `ρ² = L²c/8` (m², ∞ on a free edge) and bend weight of edge `e`, from the
/// unit normals of its faces (`normal_of(t)`) and the node positions (`x`); the bend pass's
/// formula. No root unless the weight is in its ramp.
#[allow(clippy::too_many_arguments)]
#[inline]
fn edge_rise_weight(
    e: usize,
    edges: &[[u32; 2]],
    edge_tris: &[[u32; 2]],
    edge_flip: &[bool],
    normal_of: &impl Fn(u32) -> Vector,
    x: &impl Fn(u32) -> Vector,
    gap: f64,
) -> (f64, f64) {
    let [t1, t2] = edge_tris[e];
    if t2 == u32::MAX {
        return (f64::INFINITY, 1.0);
    }
    let (r_min2, r_full2) = ((RISE_MIN * gap).powi(2), (RISE_FULL * gap).powi(2));
    let c = bend(normal_of(t1), normal_of(t2), edge_flip[e]).max(0.0);
    let [a, b] = edges[e];
    let r2 = 0.125 * (x(b) - x(a)).length_squared() * c;
    let w = if r2 <= r_min2 {
        0.0
    } else if r2 >= r_full2 {
        1.0
    } else {
        bend_weight_of(r2.sqrt(), gap)
    };
    (r2, w)
}

/// Node adjacency in CSR form from the unique edges: neighbours of node `i` sorted in
/// `nbr[start[i]..start[i + 1]]`.
fn neighbours(n_nodes: usize, edges: &[[u32; 2]]) -> (Vec<u32>, Vec<u32>) {
    let mut count = vec![0u32; n_nodes + 1];
    for e in edges {
        count[e[0] as usize + 1] += 1;
        count[e[1] as usize + 1] += 1;
    }
    for i in 0..n_nodes {
        count[i + 1] += count[i];
    }
    let mut fill = count.clone();
    let mut nbr = vec![0u32; 2 * edges.len()];
    for e in edges {
        for (a, b) in [(e[0], e[1]), (e[1], e[0])] {
            nbr[fill[a as usize] as usize] = b;
            fill[a as usize] += 1;
        }
    }
    for i in 0..n_nodes {
        nbr[count[i] as usize..count[i + 1] as usize].sort_unstable();
    }
    (count, nbr)
}

/// Which pairs are left out for topology ([`ContactOptions::exclusion_rings`]): those
/// sharing a node, and with 2 or 3 rings those with nodes joined by an edge or by a common
/// neighbour.
#[derive(Clone, Copy)]
struct Exclusion<'a> {
    start: &'a [u32],
    nbr: &'a [u32],
    rings: u8,
}

impl<'a> Exclusion<'a> {
    fn new(start: &'a [u32], nbr: &'a [u32], rings: u8) -> Self {
        Exclusion { start, nbr, rings }
    }

    fn of(&self, a: u32) -> &[u32] {
        &self.nbr[self.start[a as usize] as usize..self.start[a as usize + 1] as usize]
    }

    /// Nodes `a` and `b` are fewer than `rings` edges apart.
    #[inline]
    fn near(&self, a: u32, b: u32) -> bool {
        if a == b {
            return true;
        }
        if self.rings < 2 {
            return false;
        }
        let (na, nb) = (self.of(a), self.of(b));
        if na.binary_search(&b).is_ok() {
            return true;
        }
        if self.rings < 3 {
            return false;
        }
        // a common neighbour: merge of two sorted lists
        let (mut i, mut j) = (0, 0);
        while i < na.len() && j < nb.len() {
            match na[i].cmp(&nb[j]) {
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
                std::cmp::Ordering::Equal => return true,
            }
        }
        false
    }

    /// The vertex–triangle pair (`v`, `tri`) is left out.
    #[inline]
    fn vt(&self, v: u32, tri: &[u32; 3]) -> bool {
        tri.iter().any(|&n| self.near(v, n))
    }

    /// The edge–edge pair (`e`, `f`) is left out.
    #[inline]
    fn ee(&self, e: [u32; 2], f: [u32; 2]) -> bool {
        e.iter().any(|&a| f.iter().any(|&b| self.near(a, b)))
    }
}

/// Gap and stiffness of the vertex–triangle pair (`v`, `tri`) whose closest point has the
/// barycentric weights `bary`: `g = min(g_v, Σ bᵢ gᵢ)` and `k = min(k_v, 1/Σ (bᵢ/kᵢ))`.
///
/// Why interpolated at the closest point and not one value per pair (the smallest of the four
/// nodes', as before): as a vertex slides from one triangle onto its neighbour, or its
/// closest point passes from a face to the edge or node it shares, the feature reporting the
/// contact changes, and per-triangle values jumped there (by `k·Δg` in force). On nasa-b1's
/// clefting test such jumps at the graded mesh round the bottom fitting kept a folded vertex
/// flipping between two forces of ±2 N while it moved micrometres, and the relaxation
/// stalled. Interpolated over the closest feature, both are continuous across every edge and
/// node (a shared feature has the same weights from either triangle).
///
/// The gap stays at most the vertex's own (`g_v`, a fraction of the altitudes round it), so
/// a flat film is out of contact with itself pair by pair; near small triangles it is the
/// small gap of their nodes. The weighted harmonic mean of the stiffness keeps every node's
/// share stable: a triangle node receives `bᵢ²·k ≤ bᵢ·kᵢ ≤ kᵢ`, the vertex `k ≤ k_v`.
///
/// The force is `k (g − d)` along the separating direction; the energy reported is
/// `½ k (g − d)²`. Where `g` and `k` vary along the surface that force is not the energy's
/// whole gradient (the tangential terms `½(g−d)²∇k + k(g−d)∇g` are left out: a frictionless
/// contact pushes along the normal); with one gap and one stiffness it is exact.
#[inline(always)]
fn vt_law(law: &[[f64; 3]], v: u32, tri: &[u32; 3], bary: &[f64; 3]) -> (f64, f64) {
    let [gv, kv, _] = law[v as usize];
    let (mut g, mut h) = (0.0, 0.0);
    for i in 0..3 {
        let [gi, _, ci] = law[tri[i] as usize];
        g += bary[i] * gi;
        h += bary[i] * ci;
    }
    let kt = if h > 0.0 { 1.0 / h } else { f64::INFINITY };
    (gv.min(g), kv.min(kt))
}

/// The gap alone of [`vt_law`] (no division): all the classification of a candidate needs.
#[inline(always)]
fn vt_gap(law: &[[f64; 3]], v: u32, tri: &[u32; 3], bary: &[f64; 3]) -> f64 {
    let mut g = 0.0;
    for i in 0..3 {
        g += bary[i] * law[tri[i] as usize][0];
    }
    law[v as usize][0].min(g)
}

/// An upper bound of the gap of the vertex–triangle pair (`v`, `tri`) wherever its closest
/// point lies ([`vt_law`]): `min(g_v, max gᵢ)`. What the candidate lists and their skip
/// tests are sized with.
#[inline]
fn vt_gap_bound(node_gap: &[f64], v: u32, tri: &[u32; 3]) -> f64 {
    node_gap[v as usize].min(
        node_gap[tri[0] as usize]
            .max(node_gap[tri[1] as usize])
            .max(node_gap[tri[2] as usize]),
    )
}

/// Resizes `buf` to `n` and fills entry `i` with `f(i)` in parallel (no allocation once the
/// buffer has grown).
fn fill_parallel<T: Send + Copy, F: Fn(usize) -> T + Sync>(buf: &mut Vec<T>, n: usize, f: F) {
    if buf.len() != n {
        if n == 0 {
            buf.clear();
            return;
        }
        buf.resize(n, f(0));
    }
    if n < SEQUENTIAL_BELOW {
        buf.iter_mut().enumerate().for_each(|(i, x)| *x = f(i));
    } else {
        buf.par_iter_mut().enumerate().for_each(|(i, x)| *x = f(i));
    }
}

/// The closest feature of a triangle to a vertex (module docs, "feature ownership").
#[derive(Clone, Copy, Debug, PartialEq)]
enum Feature {
    /// Not within the gap (bounding-sphere reject): no force, no say in ownership.
    Far,
    /// Face interior.
    Face,
    /// Interior of the edge joining these two nodes (smaller id first): the nodes, not the
    /// edge's id, so that comparing features and testing whether a triangle contains one read
    /// no table (PERFORMANCE "Self-contact", session 28).
    Edge([u32; 2]),
    /// This node.
    Vertex(u32),
}

/// Classification of one vertex–triangle candidate of a vertex group.
#[derive(Clone, Copy, Debug)]
struct Cls {
    /// The candidate triangle's corners.
    tri: [u32; 3],
    feature: Feature,
    /// Barycentric weights of the closest point.
    bary: [f64; 3],
    sep: Vector,
    /// Squared distance to the closest point.
    dist2: f64,
}

/// Which inner candidates the narrow phase may skip, from their clearance `c₀ = d₀ − g` at the
/// last inner refresh (`d₀` the exact distance there, `g` the pair's gap bound) and how far
/// their nodes have moved since.
///
/// With `u_i` node `i`'s displacement since the refresh: the point of a triangle with the
/// barycentric weights `λ` of one closest point moves by `Σ λ_c u_c` and stays in the
/// triangle, so (applied from either end) the vertex–triangle distance changes by at most
/// `|u_v − Σ λ_c u_c| ≤ max_c |u_v − u_c|`, and an edge–edge distance by at most
/// `max_{i∈e, j∈f} |u_i − u_j|` (the same argument on both segments). A pair is
/// provably beyond its gap while `c₀` is at least that *relative* drift. The relative drift is
/// at most `2δ`, `δ` the skin check's drift bound (the largest displacement of any node, or
/// about a common translation where that is smaller: [`DriftBoxes`]; `reach`), which is the cheap test
/// tried first and the one whole chunks are skipped by; the pair's own drift is computed only
/// for a pair that fails it. A vertex's candidates are evaluated together (feature
/// ownership) unless all are provably beyond their gaps; within an evaluated vertex that
/// remembers a side (it carried force at its last evaluation, the common case in a fold)
/// only `reach` marks pairs far, so a fold pays for no drifts. It matters where a region
/// moves far without deforming: there `δ` is large and the relative drift small. (On the
/// 12×2 clefting test of nasa-b1 no pair ever carries force, the inner lists are mostly the
/// sliver rings round the fittings, and the hull moves by metres in the seed: in an
/// instrumented run, 99% of the per-pair tests that `δ` alone did not settle found the pair
/// beyond its gap by this one; PERFORMANCE "Self-contact".) Skipping a pair changes the cost,
/// not the forces.
#[derive(Clone, Copy)]
struct Skip<'a> {
    /// `2δ`, δ the skin check's bound of the nodes' displacements since the last inner refresh
    /// about a common translation ([`DriftBoxes`]; m).
    reach: f64,
    /// Each node's displacement since that refresh (`SelfContact::u_inner`); `None`: test by
    /// `reach` alone.
    u: Option<&'a [P]>,
}

impl<'a> Skip<'a> {
    /// The same bound by `reach` alone (no relative drifts computed).
    fn global(&self) -> Skip<'a> {
        Skip {
            reach: self.reach,
            u: None,
        }
    }

    /// Displacement of node `i` since the last inner refresh.
    #[inline]
    fn u(u: &[P], i: u32) -> Vector {
        Vector::from_array(u[i as usize])
    }

    /// Whether clearance `c0` may have been used up by a relative drift whose square the
    /// closure gives from the displacements (computed only when the global bound does not
    /// settle it).
    #[inline]
    fn may_close(&self, c0: f64, drift2: impl FnOnce(&[P]) -> f64) -> bool {
        c0 < self.reach
            && match self.u {
                Some(u) => c0 < 0.0 || c0 * c0 < drift2(u),
                None => true,
            }
    }

    /// Whether a vertex–triangle candidate must be evaluated: it may be within its gap now,
    /// or it remembers a side (it was within the gap at its last evaluation).
    #[inline]
    fn vt(&self, side: i8, e: &InnerVt) -> bool {
        side != 0
            || self.may_close(e.c0, |u| {
                let uv = Self::u(u, e.v);
                e.tri
                    .iter()
                    .map(|&k| (uv - Self::u(u, k)).length_squared())
                    .fold(0.0, f64::max)
            })
    }

    /// Whether an edge–edge candidate (edges `e`, `f`) may be within its gap now.
    #[inline]
    fn ee(&self, e: &[u32; 2], f: &[u32; 2], c0: f64) -> bool {
        self.may_close(c0, |u| {
            let (ue, uf) = (e.map(|i| Self::u(u, i)), f.map(|i| Self::u(u, i)));
            let mut m = 0.0f64;
            for a in ue {
                for b in uf {
                    m = m.max((a - b).length_squared());
                }
            }
            m
        })
    }
}

/// The feature of `tri` holding the closest point, from the barycentric pattern.
#[inline]
fn feature_of(pt: &PointTriangle, tri: &[u32; 3]) -> Feature {
    if pt.in_face {
        return Feature::Face;
    }
    let b = pt.bary;
    let zeros = b.iter().filter(|&&w| w == 0.0).count();
    if zeros >= 2 {
        let i = (0..3).find(|&i| b[i] != 0.0).unwrap_or(0);
        return Feature::Vertex(tri[i]);
    }
    // Local edge k joins corners k and k+1; the corner opposite it has weight 0.
    let k = if b[2] == 0.0 {
        0
    } else if b[0] == 0.0 {
        1
    } else {
        2
    };
    let (a, b) = (tri[k], tri[(k + 1) % 3]);
    Feature::Edge([a.min(b), a.max(b)])
}

/// Narrow phase of one vertex's candidates (all with the same `v`, sorted by triangle):
/// classifies each, then emits one pair per owned feature (module docs).
#[allow(clippy::too_many_arguments)]
fn vertex_group(
    cands: &mut [VtCand],
    group: &[InnerVt],
    cls: &mut Vec<Cls>,
    out: &mut Vec<Active>,
    x: &impl Fn(u32) -> Vector,
    law: &[[f64; 3]],
    normals: Option<&[Vector]>,
    skip: Skip<'_>,
) {
    let v = group[0].v;
    let p = x(v);
    cls.clear();
    for e in group {
        let c = &mut cands[e.i as usize];
        let tri = e.tri;
        if !skip.vt(c.side, e) {
            // Provably beyond the gap, no side to forget: what the exact test would say.
            cls.push(Cls {
                tri,
                feature: Feature::Far,
                bary: [0.0; 3],
                sep: Vector::ZERO,
                dist2: f64::INFINITY,
            });
            continue;
        }
        // Squared: the root is taken only for a pair that carries a force off the face.
        let (pt, sep, dist2) = closest_on(p, &tri, x);
        // Not within the gap (its gap and stiffness at the closest point: [`vt_law`]): no
        // force, and the side is forgotten, to be taken afresh when the pair comes closer (it
        // cannot cross the face without coming within the gap first). Such a triangle has no
        // say in ownership either: every feature it contains is at least as far, so none of
        // them carries a force.
        let g = vt_gap(law, v, &tri, &pt.bary);
        let feature = if dist2 >= g * g {
            c.side = 0;
            Feature::Far
        } else {
            feature_of(&pt, &tri)
        };
        cls.push(Cls {
            tri,
            feature,
            bary: pt.bary,
            sep,
            dist2,
        });
    }
    for (i, e) in group.iter().enumerate() {
        let Cls {
            tri,
            feature,
            bary,
            sep,
            dist2,
        } = cls[i];
        let c = &mut cands[e.i as usize];
        let (d, u) = match feature {
            Feature::Far => continue,
            Feature::Face => sided_face_distance(c, face_normal(normals, e.t, &tri, x), sep),
            Feature::Edge(_) | Feature::Vertex(_) => {
                // Outside the face region (within the gap): the side is not used; it was
                // forgotten when the pair was last farther than the gap.
                if dist2 <= 0.0 || !owns(i, feature, cls) {
                    continue;
                }
                let dist = dist2.sqrt();
                (dist, sep / dist)
            }
        };
        let (gap, k) = vt_law(law, v, &tri, &bary);
        if d >= gap || u == Vector::ZERO {
            continue;
        }
        let pen = gap - d;
        let f = u * (k * pen);
        let w = [1.0, -bary[0], -bary[1], -bary[2]];
        out.push(Active {
            nodes: [v, tri[0], tri[1], tri[2]],
            f: w.map(|wi| (f * wi).to_array()),
            energy: 0.5 * k * pen * pen,
            pen,
        });
    }
}

/// Closest point of triangle `tri` to `p`: the point, `p − q` and its squared length.
#[inline]
fn closest_on(
    p: Vector,
    tri: &[u32; 3],
    x: &impl Fn(u32) -> Vector,
) -> (PointTriangle, Vector, f64) {
    let [a, b, c] = tri.map(x);
    let pt = point_triangle(p, a, b, c);
    let sep = p - pt.closest;
    let dist2 = sep.length_squared();
    (pt, sep, dist2)
}

/// Unit normal of triangle `t` (this step's, when the bend pass computed them).
#[inline]
fn face_normal(
    normals: Option<&[Vector]>,
    t: u32,
    tri: &[u32; 3],
    x: &impl Fn(u32) -> Vector,
) -> Vector {
    match normals {
        Some(n) => n[t as usize],
        None => {
            let [a, b, c] = tri.map(x);
            normal(a, b, c).0
        }
    }
}

/// A face pair's distance along the normal `nrm` on the side the pair remembers (taken now
/// when unknown), and the direction it pushes the vertex: negative once the vertex has been
/// driven through the face, so it is still pushed back to its own side (module docs).
#[inline]
fn sided_face_distance(c: &mut VtCand, nrm: Vector, sep: Vector) -> (f64, Vector) {
    let h = nrm.dot(sep);
    if c.side == 0 && h != 0.0 {
        c.side = if h > 0.0 { 1 } else { -1 };
    }
    let s = if c.side == 0 { 1.0 } else { c.side as f64 };
    (s * h, nrm * s)
}

/// Per-chunk scratch of the vertex–triangle narrow phase.
#[derive(Default)]
struct VtScratch {
    /// Classified candidates of one vertex ([`VertexRule::Ownership`]).
    cls: Vec<Cls>,
    /// Edge ids and tagged node ids ([`NODE_TAG`]) of one vertex's near triangles
    /// ([`VertexRule::InclusionExclusion`]).
    ids: Vec<u32>,
    /// Vertices of the chunk evaluated at the last narrow phase (`ContactStats::near_vertices`).
    near: usize,
}

/// The triangles' edge ids and the edges: the topology an inclusion–exclusion vertex group
/// reads (the corners come with the inner list).
type MeshRefs<'a> = (&'a [[u32; 3]], &'a [[u32; 2]]);

/// Marks a node id among the edge ids of [`VtScratch::ids`].
const NODE_TAG: u32 = 1 << 31;

/// Inclusion–exclusion weights of edges and nodes ([`VertexRule::InclusionExclusion`]):
/// with `n_e` the active triangles through edge `e` and `n_T(n)` those through node `n`, an
/// edge gets `−(n_e − 1)` and a node `1 − n_T(n) + Σ_{e∋n}(n_e − 1)` (edges with `n_e ≥ 1`).
/// On a manifold film: interior edge −1, free edge 0, interior node +1, node on a free edge 0.
/// These make `Σ_T φ_T + Σ_e w_e φ_e + Σ_n w_n φ_n` count a point near a flat or convex patch
/// exactly once: every feature whose closest point is the same point `q` has the same `φ`, and
/// the weights of the faces, edges and nodes through `q` sum to one (the Euler characteristic
/// of the star of `q`, a disc). A node on a free edge gets 0 and a free edge 0, so a point
/// beside the free edge is counted once by the face.
fn ie_weights(
    n_nodes: usize,
    edges: &[[u32; 2]],
    edge_tris: &[[u32; 2]],
    tri_active: &[bool],
) -> (Vec<f64>, Vec<f64>) {
    let mut edge_w = vec![0.0; edges.len()];
    // 1 − n_T + Σ(n_e − 1) = 1 − n_T + Σ n_e − (edges through n with n_e ≥ 1); with Σ_{e∋n} n_e
    // = 2·n_T (each triangle through n has two edges through n): 1 + n_T − edges.
    let mut tri_count = vec![0.0f64; n_nodes];
    let mut edge_count = vec![0.0f64; n_nodes];
    for (e, (nodes, tris)) in edges.iter().zip(edge_tris).enumerate() {
        let n_e = tris
            .iter()
            .filter(|&&t| t != u32::MAX && tri_active[t as usize])
            .count();
        if n_e == 0 {
            continue;
        }
        edge_w[e] = -(n_e as f64 - 1.0);
        for &a in nodes {
            tri_count[a as usize] += 0.5 * n_e as f64;
            edge_count[a as usize] += 1.0;
        }
    }
    let node_w = tri_count
        .iter()
        .zip(&edge_count)
        .map(|(&t, &e)| if e > 0.0 { 1.0 + t - e } else { 0.0 })
        .collect();
    (edge_w, node_w)
}

/// One inclusion–exclusion term: a point `p` of vertex `v` near the feature whose closest
/// point `q = Σ wᵢ xᵢ` (nodes `nodes`, weights `bary`) is at `sep = p − q`, with weight `w`.
/// Pushes `w·k(g − d)` along `u` on `v` and its reaction on the feature's nodes.
#[allow(clippy::too_many_arguments)]
#[inline]
fn ie_term(
    out: &mut Vec<Active>,
    v: u32,
    nodes: [u32; 3],
    bary: [f64; 3],
    d: f64,
    u: Vector,
    w: f64,
    law: &[[f64; 3]],
) {
    let (gap, k) = vt_law(law, v, &nodes, &bary);
    if d >= gap || u == Vector::ZERO {
        return;
    }
    let pen = gap - d;
    let f = u * (w * k * pen);
    let c = [1.0, -bary[0], -bary[1], -bary[2]];
    out.push(Active {
        nodes: [v, nodes[0], nodes[1], nodes[2]],
        f: c.map(|ci| (f * ci).to_array()),
        energy: w * 0.5 * k * pen * pen,
        pen: if w > 0.0 { pen } else { 0.0 },
    });
}

/// Narrow phase of one vertex's candidates with [`VertexRule::InclusionExclusion`]: a term
/// for every triangle within the gap, then for every edge and node of those triangles (module
/// docs). The face term of a vertex over a face's interior is signed along the face normal
/// with the remembered side, as in [`vertex_group`]; every other term is unsigned.
#[allow(clippy::too_many_arguments)]
fn vertex_group_ie(
    cands: &mut [VtCand],
    group: &[InnerVt],
    ids: &mut Vec<u32>,
    out: &mut Vec<Active>,
    x: &impl Fn(u32) -> Vector,
    (tri_edges, edges): MeshRefs<'_>,
    law: &[[f64; 3]],
    normals: Option<&[Vector]>,
    skip: Skip<'_>,
    (edge_w, node_w): (&[f64], &[f64]),
) {
    let v = group[0].v;
    let p = x(v);
    ids.clear();
    for e in group {
        let c = &mut cands[e.i as usize];
        if !skip.vt(c.side, e) {
            // provably beyond the gap, and so are its edges and nodes
            continue;
        }
        let tri = e.tri;
        let (pt, sep, dist2) = closest_on(p, &tri, x);
        // its edges and nodes may be within their own (interpolated) gaps even where it is not
        ids.extend(tri_edges[e.t as usize]);
        ids.extend(tri.map(|n| n | NODE_TAG));
        let g = vt_gap(law, v, &tri, &pt.bary);
        if dist2 >= g * g {
            c.side = 0;
            continue;
        }
        let (d, u) = if pt.in_face {
            sided_face_distance(c, face_normal(normals, e.t, &tri, x), sep)
        } else {
            if dist2 <= 0.0 {
                continue;
            }
            let dist = dist2.sqrt();
            (dist, sep / dist)
        };
        ie_term(out, v, tri, pt.bary, d, u, 1.0, law);
    }
    ids.sort_unstable();
    ids.dedup();
    for &id in ids.iter() {
        if id & NODE_TAG != 0 {
            let n = id & !NODE_TAG;
            let w = node_w[n as usize];
            if w == 0.0 {
                continue;
            }
            let sep = p - x(n);
            let d2 = sep.length_squared();
            if d2 <= 0.0 {
                continue;
            }
            let d = d2.sqrt();
            ie_term(out, v, [n, n, n], [1.0, 0.0, 0.0], d, sep / d, w, law);
        } else {
            let w = edge_w[id as usize];
            if w == 0.0 {
                continue;
            }
            let [na, nb] = edges[id as usize];
            let (a, b) = (x(na), x(nb));
            let ab = b - a;
            let l2 = ab.length_squared();
            let t = if l2 > 0.0 {
                ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let sep = p - (a + ab * t);
            let d2 = sep.length_squared();
            if d2 <= 0.0 {
                continue;
            }
            let d = d2.sqrt();
            ie_term(out, v, [na, nb, nb], [1.0 - t, t, 0.0], d, sep / d, w, law);
        }
    }
}

/// Whether candidate `i` of a vertex group, whose closest feature is an edge or a node, owns
/// that feature: it is the first candidate of the group reporting it, and every other
/// triangle of the group containing the feature reports the same feature (the vertex lies in
/// the feature's own Voronoi wedge; where a triangle through the feature has a closer point,
/// in its face or on another edge, that closer feature is the owner instead). The feature
/// nearest to the vertex over the whole group always passes this test, so a vertex within the
/// gap of the surface always has a pair.
fn owns(i: usize, feature: Feature, cls: &[Cls]) -> bool {
    for (j, c) in cls.iter().enumerate() {
        if c.feature == feature {
            if j < i {
                return false;
            }
            continue;
        }
        if c.feature == Feature::Far {
            continue;
        }
        let tri = &c.tri;
        let contains = match feature {
            Feature::Edge([a, b]) => tri.contains(&a) && tri.contains(&b),
            Feature::Vertex(n) => tri.contains(&n),
            _ => false,
        };
        if contains {
            return false;
        }
    }
    true
}
