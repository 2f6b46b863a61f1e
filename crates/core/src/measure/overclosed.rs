//! The enclosed volume with an overlapping ("overclosed") region counted once (PHYSICS.md §9).
//!
//! The divergence-theorem volume of a closed, outward-oriented triangulated surface is
//! `V_div = Σ_tri x_a·(x_b×x_c)/6 = ∫ w dV`, with `w(x)` the winding number of the surface about
//! the point `x`. When the film passes through itself (the clefting test with contact off), a
//! region where two parts of the hull overlap has `w = 2` and is counted twice, and a region of
//! outside space wrapped by film turned inside out (a dent pushed through the opposite wall) has
//! `w ≤ −1` and is counted negatively. The volume counted once is that of the points inside at
//! least once,
//!
//! ```text
//! V_once = ∫ [w ≥ 1] dV = V_div − O + N,
//! O = ∫ (w − 1)·[w ≥ 2] dV   (overclosed: the volume counted more than once, its extra counts),
//! N = ∫ (−w)·[w ≤ −1] dV     (inverted: the volume counted negatively, its counts),
//! ```
//!
//! since `w − [w ≥ 1] = (w − 1)[w ≥ 2] + w[w ≤ −1]` for every integer `w`.
//!
//! **Method: exact in z, sampled in x–y.** Vertical lines are cast on a regular x–y grid of
//! spacing `h` whose origin is offset by the irrational fractions `(φ − 1, √2 − 1)·h` of a cell
//! (φ the golden ratio), so that lines pass through no vertex or edge of a mesh built on round
//! numbers. Along each line the winding number is piecewise constant in z and changes by ∓1 where
//! the line crosses a triangle whose outward normal points up/down; the crossings are found for
//! the triangles binned to the line's grid row, sorted in z, and walked from `w = 0` below the
//! hull, giving each line's `∫ (w−1)[w≥2] dz` and `∫ (−w)[w≤−1] dz` exactly (to round-off in
//! the crossing heights). `O` and `N` are `h²` times their sums over the lines.
//!
//! Whether a line crosses a triangle is decided exactly: the sign of each edge function
//! `det(a − p, b − p)` (the vertices translated to the line, `p` the line's x–y point) is
//! computed with error-free products and an expansion sum (Shewchuk's method), and an exactly
//! zero edge function is resolved by the symbolic perturbation `p → p + (ε, ε²)`. Two triangles
//! sharing an edge then see exactly opposite signs, so the test is watertight: on a closed
//! surface every line's winding number returns to 0 above the hull
//! ([`CountedOnce::open_columns`] counts the lines where it does not — an open surface), and on a
//! surface that does not pass through itself `w ∈ {0, 1}` everywhere, so `O = N = 0` exactly and
//! `V_once` equals the divergence volume to the bit (no grid error where nothing overlaps).
//!
//! **Accuracy.** `O` and `N` are midpoint sums over the grid cells of functions that are exact
//! along z, so their error comes from the cells the x–y outline of an overlap region cuts: at
//! most about `h × (outline length) × (region height)`, i.e. `h` times the area of the region's
//! vertical sides — relative error `O(h/L)` for a region of lateral size `L` (with the offset
//! grid the cut cells' errors partly cancel, and the typical error is smaller). The diagnostic
//! [`CountedOnce::sampled_m3`] `= h² Σ ∫ w dz` is the same sum for the whole hull; its difference
//! from `V_div` shows the grid error at the scale of the whole hull. Measured on the end state of
//! a nasa-b1 thesis clefting test with contact off (512 intersecting film-triangle pairs, a cleft
//! of 12 lobes): `O` = 32.0294, 32.0287 and 32.0291 m³ at `h`, `h/2` and `h/4` (spread 2·10⁻⁵ of
//! `O`, 10⁻⁷ of the volume), `N = 0`, so `V_once` = 6805.63 m³ against `V_div` = 6837.66 m³.
//!
//! **Default spacing** [`DEFAULT_COLUMNS_ACROSS`]: `h = D/1000` with `D` the larger x–y extent of
//! the hull, about `R/500` for a balloon of radius `R` — the same rule for every design and every
//! mesh, so a design's counted-once volume does not depend on its mesh resolution through `h`;
//! 1 000 000 lines cover the bounding square, about 785 000 of which cross a round hull. For the NASA 27 m balloons (`R ≈ 13.5 m`,
//! `h ≈ 27 mm`) a lobe (0.42 m wide at the equator) is 15 lines across.
//!
//! **Cost** (release build, 2 threads on this 2-core machine, shared with other jobs): the
//! nasa-b1 thesis hull (54 400 film triangles, `h` = 27.2 mm, 10⁶ lines) takes 0.12 s (best of 5;
//! `cargo test --release -p cleft-core --test overclosed_volume -- --ignored --nocapture`). The
//! clefting test runs it once, on its final state.
//!
//! The sums are parallel over grid rows (rayon) and added in row order, each row's lines in
//! column order: the same bits for any thread count.

use rayon::prelude::*;
use serde::Serialize;

use crate::balloon::Balloon;
use crate::geometry::Fitting;
use crate::geometry::mesh::Vec3;
use crate::measure::shape::enclosed_volume;
use crate::state::State;

/// Lines across the larger x–y extent `D` of the hull in the default grid: `h = D/1000`
/// (≈ `R/500`); see the module documentation for the reason and the accuracy.
pub const DEFAULT_COLUMNS_ACROSS: f64 = 1000.0;

/// Offset of the grid origin in units of `h`: the fractional parts of the golden ratio and of √2
/// (irrational, so grid lines avoid the round-number vertices and edges of a constructed mesh).
const OFFSET: [f64; 2] = [0.618_033_988_749_894_9, 0.414_213_562_373_095_1];

/// The enclosed volume counted once, and what the divergence theorem counts otherwise (m³).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct CountedOnce {
    /// Divergence-theorem volume `V_div = ∫ w dV`.
    pub divergence_m3: f64,
    /// Volume counted once, `V_once = ∫ [w ≥ 1] dV = V_div − O + N`.
    pub once_m3: f64,
    /// Overclosed volume `O = ∫ (w − 1)[w ≥ 2] dV`: the extra counts of overlapping regions.
    pub overclosed_m3: f64,
    /// Inverted volume `N = ∫ (−w)[w ≤ −1] dV`: space enclosed by inside-out film, which the
    /// divergence theorem counts negatively.
    pub inverted_m3: f64,
    /// `h² Σ ∫ w dz` over the grid: the grid's estimate of `V_div` (diagnostic of the grid
    /// error; not used in `V_once`).
    pub sampled_m3: f64,
    /// Grid spacing `h`, m.
    pub spacing_m: f64,
    /// Grid lines cast.
    pub columns: usize,
    /// Grid lines along which the winding number did not return to 0 above the surface (0 for a
    /// closed surface; an open one gives meaningless `O` and `N`).
    pub open_columns: usize,
}

/// Default grid spacing for a surface: `D/1000`, `D` the larger x–y extent of its vertices.
pub fn default_spacing(triangles: &[[Vec3; 3]]) -> f64 {
    let (lo, hi) = xy_bounds(triangles);
    (hi[0] - lo[0]).max(hi[1] - lo[1]) / DEFAULT_COLUMNS_ACROSS
}

/// The counted-once volume of the whole hull of a balloon state: film triangles and the two
/// fitting discs (fans from the current fitting centres), the same surface as
/// [`enclosed_volume`], whose value `divergence_m3` is (bit for bit). Default spacing.
///
/// `None` for a half-lobe sector, whose surface is not closed (replicate it to the full hull).
pub fn counted_once_volume(b: &Balloon, state: &State) -> Option<CountedOnce> {
    if b.mesh.copies != 1 || !b.mesh.closed_rims {
        return None;
    }
    let tris = hull_triangles(b, state);
    let mut c = counted_once_of_triangles(&tris, default_spacing(&tris));
    let v_div = enclosed_volume(b, state);
    c.divergence_m3 = v_div;
    c.once_m3 = v_div - c.overclosed_m3 + c.inverted_m3;
    Some(c)
}

/// The film triangles and the fitting-disc fans of a full hull as outward-oriented triangles, in
/// the order and vertex order of the divergence-theorem volume.
pub fn hull_triangles(b: &Balloon, state: &State) -> Vec<[Vec3; 3]> {
    let m = &b.mesh;
    let x = &state.x;
    let mut tris: Vec<[Vec3; 3]> = m
        .triangles
        .iter()
        .map(|t| [x[t[0] as usize], x[t[1] as usize], x[t[2] as usize]])
        .collect();
    for (f, body) in [(Fitting::Bottom, b.bottom), (Fitting::Top, b.top)] {
        let c = state.bodies[body].position;
        for [p, q] in m.fitting_fan(f) {
            tris.push([c, x[p as usize], x[q as usize]]);
        }
    }
    tris
}

/// The counted-once volume of a closed surface given as outward-oriented triangles (counter-
/// clockwise seen from outside), on a grid of spacing `h`. `divergence_m3` is
/// `Σ a·(b×c)/6` in the triangles' order.
///
/// # Panics
/// If `h` is not positive and finite.
pub fn counted_once_of_triangles(triangles: &[[Vec3; 3]], h: f64) -> CountedOnce {
    assert!(
        h.is_finite() && h > 0.0,
        "grid spacing h = {h} must be positive"
    );
    let v_div: f64 = triangles.iter().map(|t| tet(t[0], t[1], t[2])).sum();
    if triangles.is_empty() {
        return CountedOnce {
            spacing_m: h,
            ..CountedOnce::default()
        };
    }
    let grid = Grid::new(triangles, h);
    // Triangles per grid row, in triangle order (deterministic).
    let mut rows: Vec<Vec<u32>> = vec![Vec::new(); grid.ny];
    for (k, t) in triangles.iter().enumerate() {
        let (y0, y1) = min_max(t[0][1], t[1][1], t[2][1]);
        if let Some((j0, j1)) = grid.range(y0, y1, 1) {
            for row in &mut rows[j0..=j1] {
                row.push(k as u32);
            }
        }
    }
    let per_row: Vec<LineSums> = rows
        .par_iter()
        .enumerate()
        .map_init(Vec::new, |hits, (j, row)| {
            grid.row_sums(triangles, row, j, hits)
        })
        .collect();
    let mut total = LineSums::default();
    for r in &per_row {
        total.add(r);
    }
    let a = h * h;
    let (o, n) = (a * total.over, a * total.inverted);
    CountedOnce {
        divergence_m3: v_div,
        once_m3: v_div - o + n,
        overclosed_m3: o,
        inverted_m3: n,
        sampled_m3: a * total.winding,
        spacing_m: h,
        columns: grid.nx * grid.ny,
        open_columns: total.open,
    }
}

/// Sums of one line (or many) of the grid, before the factor `h²`.
#[derive(Clone, Copy, Default)]
struct LineSums {
    /// `∫ (w − 1)[w ≥ 2] dz`.
    over: f64,
    /// `∫ (−w)[w ≤ −1] dz`.
    inverted: f64,
    /// `∫ w dz`.
    winding: f64,
    /// Lines whose winding did not return to 0.
    open: usize,
}

impl LineSums {
    fn add(&mut self, o: &LineSums) {
        self.over += o.over;
        self.inverted += o.inverted;
        self.winding += o.winding;
        self.open += o.open;
    }
}

/// The x–y grid of vertical lines: line `(i, j)` at `lo + ((i, j) + OFFSET)·h`.
struct Grid {
    lo: [f64; 2],
    h: f64,
    nx: usize,
    ny: usize,
}

impl Grid {
    fn new(triangles: &[[Vec3; 3]], h: f64) -> Self {
        let (lo, hi) = xy_bounds(triangles);
        let count = |d: usize| {
            let n = ((hi[d] - lo[d]) / h - OFFSET[d]).floor();
            if n >= 0.0 { n as usize + 1 } else { 0 }
        };
        Grid {
            lo,
            h,
            nx: count(0),
            ny: count(1),
        }
    }

    /// Coordinate of line `i` along axis `d` (one formula, so every triangle sees the same line).
    fn line(&self, d: usize, i: usize) -> f64 {
        self.lo[d] + (i as f64 + OFFSET[d]) * self.h
    }

    /// Lines along axis `d` (0 = x, 1 = y) at coordinates within `[a, b]` (a line outside a
    /// triangle's bounding box cannot cross it, even perturbed): the estimate from the division
    /// is widened by one line each side, then trimmed by comparing the lines' own coordinates.
    fn range(&self, a: f64, b: f64, d: usize) -> Option<(usize, usize)> {
        let n = if d == 0 { self.nx } else { self.ny };
        if n == 0 {
            return None;
        }
        let first = ((a - self.lo[d]) / self.h - OFFSET[d]).ceil() - 1.0;
        let last = ((b - self.lo[d]) / self.h - OFFSET[d]).floor() + 1.0;
        if first.is_nan() || last.is_nan() || first > last || last < 0.0 || first > (n - 1) as f64 {
            return None;
        }
        let mut first = first.max(0.0) as usize;
        let mut last = last.min((n - 1) as f64) as usize;
        while first <= last && self.line(d, first) < a {
            first += 1;
        }
        while last >= first && self.line(d, last) > b {
            if last == 0 {
                return None;
            }
            last -= 1;
        }
        (first <= last).then_some((first, last))
    }

    /// Sums over the lines of row `j` from its triangles; `hits` is scratch.
    fn row_sums(
        &self,
        triangles: &[[Vec3; 3]],
        row: &[u32],
        j: usize,
        hits: &mut Vec<(u32, f64, i8)>,
    ) -> LineSums {
        hits.clear();
        let y = self.line(1, j);
        for &k in row {
            let t = &triangles[k as usize];
            let (x0, x1) = min_max(t[0][0], t[1][0], t[2][0]);
            let Some((i0, i1)) = self.range(x0, x1, 0) else {
                continue;
            };
            for i in i0..=i1 {
                if let Some((z, dw)) = crossing(t, [self.line(0, i), y]) {
                    hits.push((i as u32, z, dw));
                }
            }
        }
        hits.sort_unstable_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut sums = LineSums::default();
        let mut start = 0;
        while start < hits.len() {
            let col = hits[start].0;
            let mut end = start;
            let mut line = LineSums::default();
            let mut w: i32 = 0;
            let mut z_prev = hits[start].1;
            while end < hits.len() && hits[end].0 == col {
                let (_, z, dw) = hits[end];
                let dz = z - z_prev;
                if w >= 2 {
                    line.over += (w - 1) as f64 * dz;
                } else if w <= -1 {
                    line.inverted += (-w) as f64 * dz;
                }
                line.winding += w as f64 * dz;
                w += dw as i32;
                z_prev = z;
                end += 1;
            }
            if w != 0 {
                line.open = 1;
            }
            sums.add(&line);
            start = end;
        }
        sums
    }
}

/// Where the vertical line through `p` crosses triangle `t`: the crossing height and the change
/// of the winding number going up (−1 where the outward normal points up, +1 where down), or
/// `None`. Exact and watertight (module documentation).
fn crossing(t: &[Vec3; 3], p: [f64; 2]) -> Option<(f64, i8)> {
    let v = [
        [t[0][0] - p[0], t[0][1] - p[1]],
        [t[1][0] - p[0], t[1][1] - p[1]],
        [t[2][0] - p[0], t[2][1] - p[1]],
    ];
    let s0 = edge_sign(v[1], v[2]);
    if s0 == 0 {
        return None;
    }
    let s1 = edge_sign(v[2], v[0]);
    if s1 != s0 {
        return None;
    }
    let s2 = edge_sign(v[0], v[1]);
    if s2 != s0 {
        return None;
    }
    // Barycentric weights: vertex a's is det(b − p, c − p) / (twice the projected area).
    let w = [det(v[1], v[2]), det(v[2], v[0]), det(v[0], v[1])];
    let sum = w[0] + w[1] + w[2];
    let (zlo, zhi) = min_max(t[0][2], t[1][2], t[2][2]);
    let z = if sum != 0.0 && sum.is_finite() {
        ((w[0] * t[0][2] + w[1] * t[1][2] + w[2] * t[2][2]) / sum).clamp(zlo, zhi)
    } else {
        (t[0][2] + t[1][2] + t[2][2]) / 3.0
    };
    // Counter-clockwise seen from above (all edge signs +) = outward normal up = leaving going up.
    Some((z, -s0))
}

/// Sign of `det(a, b) = a.x·b.y − a.y·b.x` for the segment `a → b` (coordinates relative to the
/// line), exactly; an exact zero is resolved by moving the line to `(ε, ε²)`:
/// `det(a − δ, b − δ) = det(a, b) + (a.y − b.y)·ε + (b.x − a.x)·ε²`. 0 only for `a = b`.
fn edge_sign(a: [f64; 2], b: [f64; 2]) -> i8 {
    let s = det_sign(a, b);
    if s != 0 {
        return s;
    }
    if a[1] != b[1] {
        return if a[1] > b[1] { 1 } else { -1 };
    }
    if a[0] != b[0] {
        return if b[0] > a[0] { 1 } else { -1 };
    }
    0
}

/// `a.x·b.y − a.y·b.x` in floating point.
fn det(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// Exact sign of `a.x·b.y − a.y·b.x`: a floating-point filter, then the exact value as
/// `p1 + e1 − p2 − e2` (error-free products by fused multiply–add) summed as a nonoverlapping
/// expansion, whose sign is that of its largest component.
fn det_sign(a: [f64; 2], b: [f64; 2]) -> i8 {
    let p1 = a[0] * b[1];
    let p2 = a[1] * b[0];
    let d = p1 - p2;
    // |fl(p1 − p2) − (a.x b.y − a.y b.x)| ≤ 2u(|p1| + |p2|) with u = 2⁻⁵³, plus one rounding of d.
    let bound = 4.0 * f64::EPSILON * (p1.abs() + p2.abs());
    if d > bound {
        return 1;
    }
    if d < -bound {
        return -1;
    }
    let e1 = a[0].mul_add(b[1], -p1);
    let e2 = a[1].mul_add(b[0], -p2);
    let mut x = [0.0; 4];
    let mut n = 1;
    x[0] = p1;
    for v in [-p2, e1, -e2] {
        // Grow-Expansion (Shewchuk 1997): add v to the expansion x[..n].
        let mut q = v;
        for c in x.iter_mut().take(n) {
            let (s, r) = two_sum(q, *c);
            *c = r;
            q = s;
        }
        x[n] = q;
        n += 1;
    }
    match x[..n].iter().rev().find(|c| **c != 0.0) {
        Some(c) if *c > 0.0 => 1,
        Some(_) => -1,
        None => 0,
    }
}

/// `a + b = s + r` exactly (Knuth's two-sum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bv = s - a;
    let av = s - bv;
    (s, (a - av) + (b - bv))
}

fn tet(a: Vec3, b: Vec3, c: Vec3) -> f64 {
    crate::geometry::mesh::tet_volume(a, b, c)
}

fn min_max(a: f64, b: f64, c: f64) -> (f64, f64) {
    (a.min(b).min(c), a.max(b).max(c))
}

fn xy_bounds(triangles: &[[Vec3; 3]]) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in triangles.iter().flatten() {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_sign_of_a_determinant_that_floating_point_gets_wrong() {
        // a.x·b.y − a.y·b.x = (1 + 2⁻⁵²)(1 − 2⁻⁵²) − 1·1 = −2⁻¹⁰⁴ < 0; in floating point the
        // product rounds to 1 and the difference to 0.
        let e = f64::EPSILON;
        let a = [1.0 + e, 1.0];
        let b = [1.0, 1.0 - e];
        assert_eq!(det(a, b), 0.0);
        assert_eq!(det_sign(a, b), -1);
        assert_eq!(det_sign(b, a), 1);
        assert_eq!(det_sign([2.0, 3.0], [4.0, 6.0]), 0);
    }

    #[test]
    fn overclosed_edge_sign_is_antisymmetric_and_resolves_zeros_by_perturbation() {
        // the line through (0, 0) on the segment from (−1, 0) to (1, 0): the perturbed line at
        // (ε, ε²) lies above it, on the left of −x→+x
        assert_eq!(edge_sign([-1.0, 0.0], [1.0, 0.0]), 1);
        assert_eq!(edge_sign([1.0, 0.0], [-1.0, 0.0]), -1);
        // on a vertical segment going up the perturbed line (x = ε) lies on its right
        assert_eq!(edge_sign([0.0, -1.0], [0.0, 1.0]), -1);
        assert_eq!(edge_sign([0.0, 1.0], [0.0, -1.0]), 1);
        assert_eq!(edge_sign([0.5, 0.5], [0.5, 0.5]), 0);
    }
}
