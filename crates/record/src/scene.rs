//! The Foxglove 3-D scene of the hull: one `SceneEntity` with a coloured triangle list.

use foxglove::messages::{
    Color, KeyValuePair, LinePrimitive, Point3, SceneEntity, SceneUpdate, Timestamp,
    TriangleListPrimitive, line_primitive,
};

use crate::color::{Rgb, finite_range, map_range, weighted_quantile_range, wrinkle_color};
use crate::error::{RecordError, Result};
use crate::mesh::{Frame, Topology, edge_cross, major_principal};

/// Which field colours the hull in the `/hull` scene.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum HullColoring {
    /// Major principal stress σ1 of each triangle (from [`Frame::stress`]), viridis over the
    /// [`ColorRange`]; flat per triangle. Default: the quantity a wrinkling membrane is about.
    #[default]
    MajorPrincipalStress,
    /// Wrinkle state of each triangle (from [`Frame::state`]): taut blue, wrinkled orange,
    /// slack red; flat per triangle.
    WrinkleState,
    /// [`Frame::element_scalar`], viridis, flat per triangle.
    ElementScalar,
    /// [`Frame::node_scalar`], viridis, interpolated between nodes (indexed mesh).
    NodeScalar,
    /// One light grey; the cheapest scene (indexed mesh, one colour).
    Solid,
}

impl HullColoring {
    fn name(self) -> &'static str {
        match self {
            HullColoring::MajorPrincipalStress => "major_principal_stress",
            HullColoring::WrinkleState => "wrinkle_state",
            HullColoring::ElementScalar => "element_scalar",
            HullColoring::NodeScalar => "node_scalar",
            HullColoring::Solid => "solid",
        }
    }
}

/// The value range the continuous colour map spans.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ColorRange {
    /// In each frame, from the value below which the fraction `lower` of the film's area lies
    /// to the one below which `upper` of it lies (weights: each triangle's area in that frame,
    /// or for a nodal field a third of the area of each triangle round the node;
    /// [`weighted_quantile_range`]); values beyond are drawn in the end colours. Default, with
    /// 1% and 99%: min–max is set by the sliver triangles at the fittings, whose stresses are
    /// ten times the hull's (over 5% of the triangles on nasa-b1 at 12×2, a small share of its
    /// area), and would paint the whole hull one colour.
    PerFrameArea { lower: f64, upper: f64 },
    /// Min and max of the field in each frame.
    PerFrame,
    /// A fixed range in the field's units (Pa for stress), the same for every frame.
    Fixed { min: f64, max: f64 },
}

/// Per-frame ranges are not comparable between frames; the range used is written into the
/// entity metadata (`color_min`, `color_max`) so it is always stated.
impl Default for ColorRange {
    fn default() -> Self {
        ColorRange::PerFrameArea {
            lower: 0.01,
            upper: 0.99,
        }
    }
}

fn rgb(c: Rgb) -> Color {
    Color {
        r: c[0],
        g: c[1],
        b: c[2],
        a: 1.0,
    }
}

fn p3(p: [f64; 3]) -> Point3 {
    Point3 {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// Timestamp from nanoseconds (saturating at the u32 seconds limit).
pub(crate) fn timestamp(ns: u64) -> Timestamp {
    let sec = (ns / 1_000_000_000).min(u32::MAX as u64) as u32;
    Timestamp::new(sec, (ns % 1_000_000_000) as u32)
}

/// Builds `/hull` messages, reusing all vectors between frames.
pub(crate) struct SceneBuilder {
    update: SceneUpdate,
    scratch: Vec<f64>,
    /// Area weights of the colour range ([`ColorRange::PerFrameArea`]).
    weights: Vec<f64>,
    /// Sorted (value, weight) pairs of the colour range.
    pairs: Vec<(f64, f64)>,
}

impl SceneBuilder {
    pub(crate) fn new() -> Self {
        let entity = SceneEntity {
            frame_id: "world".into(),
            id: "hull".into(),
            triangles: vec![TriangleListPrimitive::default()],
            ..Default::default()
        };
        Self {
            update: SceneUpdate {
                deletions: vec![],
                entities: vec![entity],
            },
            scratch: Vec::new(),
            weights: Vec::new(),
            pairs: Vec::new(),
        }
    }

    /// Fills the scene for `frame`, returns it for encoding.
    pub(crate) fn build(
        &mut self,
        topo: &Topology<'_>,
        frame: &Frame<'_>,
        coloring: HullColoring,
        range: ColorRange,
        log_ns: u64,
    ) -> Result<&SceneUpdate> {
        let e = &mut self.update.entities[0];
        e.timestamp = Some(timestamp(log_ns));
        let tri = &mut e.triangles[0];
        tri.points.clear();
        tri.colors.clear();
        tri.indices.clear();
        tri.color = None;
        e.metadata.clear();
        e.metadata.push(KeyValuePair {
            key: "color_field".into(),
            value: coloring.name().into(),
        });

        let need = |ok: bool, field: &'static str| {
            if ok {
                Ok(())
            } else {
                Err(RecordError::MissingColorField {
                    coloring: coloring.name(),
                    field,
                })
            }
        };
        let nt = topo.triangles.len();
        let per_element: Option<&[f64]> = match coloring {
            HullColoring::MajorPrincipalStress => {
                need(frame.stress.len() == nt, "stress")?;
                self.scratch.clear();
                self.scratch
                    .extend(frame.stress.iter().map(|&s| major_principal(s)));
                Some(&self.scratch)
            }
            HullColoring::ElementScalar => {
                need(frame.element_scalar.len() == nt, "element_scalar")?;
                Some(frame.element_scalar)
            }
            _ => None,
        };

        let mut stated_range = None;
        match coloring {
            HullColoring::MajorPrincipalStress | HullColoring::ElementScalar => {
                let vals = per_element.unwrap();
                if matches!(range, ColorRange::PerFrameArea { .. }) {
                    triangle_areas(topo, frame, &mut self.weights, false);
                }
                let (lo, hi) = resolve(range, vals, &self.weights, &mut self.pairs);
                stated_range = Some((lo, hi));
                for (t, &v) in topo.triangles.iter().zip(vals) {
                    let c = rgb(map_range(v, lo, hi));
                    for &n in t {
                        tri.points.push(p3(frame.positions[n as usize]));
                        tri.colors.push(c);
                    }
                }
            }
            HullColoring::WrinkleState => {
                need(frame.state.len() == nt, "state")?;
                for (t, &s) in topo.triangles.iter().zip(frame.state) {
                    let c = rgb(wrinkle_color(s));
                    for &n in t {
                        tri.points.push(p3(frame.positions[n as usize]));
                        tri.colors.push(c);
                    }
                }
            }
            HullColoring::NodeScalar => {
                need(frame.node_scalar.len() == topo.n_nodes, "node_scalar")?;
                if matches!(range, ColorRange::PerFrameArea { .. }) {
                    triangle_areas(topo, frame, &mut self.weights, true);
                }
                let (lo, hi) = resolve(range, frame.node_scalar, &self.weights, &mut self.pairs);
                stated_range = Some((lo, hi));
                tri.points.extend(frame.positions.iter().map(|&p| p3(p)));
                tri.colors
                    .extend(frame.node_scalar.iter().map(|&v| rgb(map_range(v, lo, hi))));
                tri.indices.extend(topo.triangles.iter().flatten());
            }
            HullColoring::Solid => {
                tri.points.extend(frame.positions.iter().map(|&p| p3(p)));
                tri.color = Some(rgb([0.8, 0.8, 0.82]));
                tri.indices.extend(topo.triangles.iter().flatten());
            }
        }
        if let Some((lo, hi)) = stated_range {
            e.metadata.push(KeyValuePair {
                key: "color_min".into(),
                value: format!("{lo:e}"),
            });
            e.metadata.push(KeyValuePair {
                key: "color_max".into(),
                value: format!("{hi:e}"),
            });
        }

        // bars as a black line list, 2 points per bar
        if topo.bars.is_empty() {
            e.lines.clear();
        } else {
            if e.lines.is_empty() {
                e.lines.push(LinePrimitive {
                    r#type: line_primitive::Type::LineList as i32,
                    thickness: 2.0,
                    scale_invariant: true,
                    color: Some(rgb([0.05, 0.05, 0.05])),
                    ..Default::default()
                });
            }
            let l = &mut e.lines[0];
            l.points.clear();
            for b in topo.bars {
                l.points.push(p3(frame.positions[b[0] as usize]));
                l.points.push(p3(frame.positions[b[1] as usize]));
            }
        }
        Ok(&self.update)
    }
}

/// The colour range of `vals` (`weights`: their areas, read by [`ColorRange::PerFrameArea`]).
fn resolve(
    range: ColorRange,
    vals: &[f64],
    weights: &[f64],
    pairs: &mut Vec<(f64, f64)>,
) -> (f64, f64) {
    match range {
        ColorRange::Fixed { min, max } => (min, max),
        ColorRange::PerFrame => finite_range(vals.iter().copied()).unwrap_or((0.0, 1.0)),
        ColorRange::PerFrameArea { lower, upper } => {
            weighted_quantile_range(vals, weights, lower, upper, pairs).unwrap_or((0.0, 1.0))
        }
    }
}

/// Each triangle's area in `frame` into `out` (`per_node`: a third of it to each corner, the
/// nodes' lumped areas, instead).
fn triangle_areas(topo: &Topology<'_>, frame: &Frame<'_>, out: &mut Vec<f64>, per_node: bool) {
    out.clear();
    out.resize(if per_node { topo.n_nodes } else { 0 }, 0.0);
    let x = frame.positions;
    for t in topo.triangles {
        let [a, b, c] = t.map(|n| x[n as usize]);
        let n = edge_cross(a, b, c);
        let area = 0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if per_node {
            for &k in t {
                out[k as usize] += area / 3.0;
            }
        } else {
            out.push(area);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `color_min`, `color_max` of a built scene.
    fn stated(update: &SceneUpdate) -> (f64, f64) {
        let m = &update.entities[0].metadata;
        let get = |k: &str| {
            m.iter()
                .find(|p| p.key == k)
                .map(|p| p.value.parse::<f64>().unwrap())
                .unwrap()
        };
        (get("color_min"), get("color_max"))
    }

    #[test]
    fn the_default_colour_range_spans_the_film_area_not_the_slivers() {
        // 100 right triangles of area 0.5 m² with uniaxial stress 1..=100 Pa (σ1 = s11), and
        // 20 slivers of 5e-5 m² each (0.002% of the area, 17% of the triangles) at 1e6 Pa.
        let mut pos = Vec::new();
        let mut tris = Vec::new();
        let mut stress = Vec::new();
        for k in 0..120u32 {
            let (x, h) = (2.0 * k as f64, if k < 100 { 1.0 } else { 1e-4 });
            pos.extend([[x, 0.0, 0.0], [x + 1.0, 0.0, 0.0], [x, h, 0.0]]);
            tris.push([3 * k, 3 * k + 1, 3 * k + 2]);
            stress.push([if k < 100 { f64::from(k + 1) } else { 1e6 }, 0.0, 0.0]);
        }
        let topo = Topology {
            n_nodes: pos.len(),
            triangles: &tris,
            bars: &[],
        };
        let frame = Frame {
            stress: &stress,
            ..Frame::new(0.0, 0, &pos)
        };
        let mut b = SceneBuilder::new();
        let coloring = HullColoring::MajorPrincipalStress;
        // Of the area 50.001 m², 1% (0.50001) is reached at the second film triangle and 99%
        // (49.50099) at the hundredth; the slivers' 1e6 Pa is beyond.
        let u = b
            .build(&topo, &frame, coloring, ColorRange::default(), 0)
            .unwrap();
        assert_eq!(stated(u), (2.0, 100.0));
        // Min–max, on request, is set by the slivers.
        let u = b
            .build(&topo, &frame, coloring, ColorRange::PerFrame, 0)
            .unwrap();
        assert_eq!(stated(u), (1.0, 1e6));
        // A nodal field, weighted by the nodes' lumped areas (the same here: three nodes per
        // triangle, each with the triangle's value).
        let node: Vec<f64> = stress.iter().flat_map(|s| [s[0]; 3]).collect();
        let frame = Frame {
            node_scalar: &node,
            ..Frame::new(0.0, 0, &pos)
        };
        let u = b
            .build(
                &topo,
                &frame,
                HullColoring::NodeScalar,
                ColorRange::default(),
                0,
            )
            .unwrap();
        assert_eq!(stated(u), (2.0, 100.0));
    }
}
