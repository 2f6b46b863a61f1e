//! The Foxglove 3-D scene of the hull: one `SceneEntity` with a coloured triangle list.

use foxglove::messages::{
    Color, KeyValuePair, LinePrimitive, Point3, SceneEntity, SceneUpdate, Timestamp,
    TriangleListPrimitive, line_primitive,
};

use crate::color::{Rgb, finite_range, map_range, wrinkle_color};
use crate::error::{RecordError, Result};
use crate::mesh::{Frame, Topology, major_principal};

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
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum ColorRange {
    /// Min and max of the field in each frame. Colours are then not comparable between
    /// frames; the range used is written into the entity metadata (`color_min`, `color_max`)
    /// so it is always stated. Default because no fixed range suits every run.
    #[default]
    PerFrame,
    /// A fixed range in the field's units (Pa for stress), the same for every frame.
    Fixed { min: f64, max: f64 },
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
                let (lo, hi) = resolve(range, vals);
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
                let (lo, hi) = resolve(range, frame.node_scalar);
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

fn resolve(range: ColorRange, vals: &[f64]) -> (f64, f64) {
    match range {
        ColorRange::Fixed { min, max } => (min, max),
        ColorRange::PerFrame => finite_range(vals.iter().copied()).unwrap_or((0.0, 1.0)),
    }
}
