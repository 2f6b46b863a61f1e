//! Kinematic constraints on nodes: fixed, per-axis fixed, prescribed displacement following an
//! amplitude, and mirror planes; plus the per-axis motion of rigid bodies. Constraints live
//! outside the model and can be changed between steps (release, fix where it is now).

use crate::amplitude::Amplitude;
use crate::error::{CoreError, Result};
use crate::model::{Model, NO_BODY};
use crate::rigid::{AxisMotion, BodyConstraint};
use crate::state::State;

/// How a constrained degree of freedom moves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DofMotion {
    /// Held at `value` (m).
    Fixed {
        /// The coordinate held.
        value: f64,
    },
    /// `x = base + magnitude·A(t)` with `A = amplitudes[amplitude]`.
    Prescribed {
        /// The coordinate when the constraint was set.
        base: f64,
        /// The total displacement, m.
        magnitude: f64,
        /// Index into [`Constraints::amplitudes`].
        amplitude: u32,
    },
}

/// One constrained degree of freedom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DofConstraint {
    /// The node.
    pub node: u32,
    /// 0 = x, 1 = y, 2 = z.
    pub axis: u8,
    /// Its motion.
    pub motion: DofMotion,
}

/// Nodes held on the plane `n·x = offset` (a mirror/symmetry plane): the normal component of
/// their velocity and force is removed, they slide freely in the plane.
#[derive(Clone, Debug, PartialEq)]
pub struct PlaneConstraint {
    /// The nodes.
    pub nodes: Vec<u32>,
    /// Unit normal.
    pub normal: [f64; 3],
    /// `n·x` on the plane, m.
    pub offset: f64,
}

/// All constraints of a simulation.
#[derive(Clone, Debug, Default)]
pub struct Constraints {
    /// Constrained degrees of freedom (at most one per node and axis).
    pub dofs: Vec<DofConstraint>,
    /// Mirror planes.
    pub planes: Vec<PlaneConstraint>,
    /// Amplitudes referenced by prescribed motions.
    pub amplitudes: Vec<Amplitude>,
    /// Per-body axis motions (one per model body; missing entries are free).
    pub bodies: Vec<BodyConstraint>,
}

impl Constraints {
    /// No constraints, every body free.
    pub fn new(model: &Model) -> Self {
        Constraints {
            bodies: vec![BodyConstraint::free(); model.bodies.len()],
            ..Default::default()
        }
    }

    /// Register an amplitude; returns its index for [`DofMotion::Prescribed`].
    pub fn add_amplitude(&mut self, a: Amplitude) -> u32 {
        self.amplitudes.push(a);
        (self.amplitudes.len() - 1) as u32
    }

    fn remove(&mut self, node: u32, axis: u8) {
        self.dofs.retain(|d| !(d.node == node && d.axis == axis));
    }

    /// Fix the chosen axes of `nodes` where they are now (replacing earlier constraints on them).
    pub fn fix(&mut self, nodes: &[u32], axes: [bool; 3], state: &State) {
        for &a in nodes {
            for k in 0..3 {
                if axes[k] {
                    self.remove(a, k as u8);
                    self.dofs.push(DofConstraint {
                        node: a,
                        axis: k as u8,
                        motion: DofMotion::Fixed {
                            value: state.x[a as usize][k],
                        },
                    });
                }
            }
        }
    }

    /// Fix all three axes of `nodes` where they are now.
    pub fn fix_all(&mut self, nodes: &[u32], state: &State) {
        self.fix(nodes, [true; 3], state);
    }

    /// Prescribe `x_axis = x_now + magnitude·A(t)` on `nodes`.
    pub fn prescribe(
        &mut self,
        nodes: &[u32],
        axis: usize,
        magnitude: f64,
        amplitude: u32,
        state: &State,
    ) {
        for &a in nodes {
            self.remove(a, axis as u8);
            self.dofs.push(DofConstraint {
                node: a,
                axis: axis as u8,
                motion: DofMotion::Prescribed {
                    base: state.x[a as usize][axis],
                    magnitude,
                    amplitude,
                },
            });
        }
    }

    /// Turn every prescribed motion into a fixed one at the current position ("hold").
    pub fn hold_prescribed(&mut self, state: &State) {
        for d in &mut self.dofs {
            if let DofMotion::Prescribed { .. } = d.motion {
                d.motion = DofMotion::Fixed {
                    value: state.x[d.node as usize][d.axis as usize],
                };
            }
        }
    }

    /// Remove every node and plane constraint on `nodes`.
    pub fn release(&mut self, nodes: &[u32]) {
        let mut set = nodes.to_vec();
        set.sort_unstable();
        self.dofs.retain(|d| set.binary_search(&d.node).is_err());
        for p in &mut self.planes {
            p.nodes.retain(|a| set.binary_search(a).is_err());
        }
        self.planes.retain(|p| !p.nodes.is_empty());
    }

    /// Hold `nodes` on the plane through `point` with normal `normal` (normalised here).
    pub fn mirror(&mut self, nodes: &[u32], normal: [f64; 3], point: [f64; 3]) {
        let l = (normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]).sqrt();
        let n = [normal[0] / l, normal[1] / l, normal[2] / l];
        let offset = n[0] * point[0] + n[1] * point[1] + n[2] * point[2];
        self.planes.push(PlaneConstraint {
            nodes: nodes.to_vec(),
            normal: n,
            offset,
        });
    }

    /// The constraint of body `i`.
    pub fn body_mut(&mut self, i: usize) -> &mut BodyConstraint {
        &mut self.bodies[i]
    }

    /// Fix every axis of body `i` where it is now.
    pub fn fix_body(&mut self, i: usize) {
        self.bodies[i] = BodyConstraint::fixed();
    }

    /// Free every axis of body `i`.
    pub fn release_body(&mut self, i: usize) {
        self.bodies[i] = BodyConstraint::free();
    }

    /// Check against the model: nodes exist, no node both tied to a body and constrained, no
    /// dof constrained twice, amplitude indices valid.
    pub fn validate(&self, model: &Model) -> Result<()> {
        let n = model.n_nodes();
        let mut seen = vec![0u8; n];
        for (i, d) in self.dofs.iter().enumerate() {
            let a = d.node as usize;
            if a >= n {
                return Err(CoreError::BadNode {
                    kind: "constraint".into(),
                    index: i,
                    node: d.node,
                    n_nodes: n,
                });
            }
            if d.axis > 2 {
                return Err(CoreError::BadParameter {
                    field: format!("constraint {i}: axis"),
                    value: d.axis as f64,
                    reason: "must be 0 (x), 1 (y) or 2 (z)",
                });
            }
            if model.node_body[a] != NO_BODY {
                return Err(CoreError::ConflictingConstraint {
                    node: d.node,
                    first: format!("tied to rigid body {}", model.node_body[a]),
                    second: format!("constrained on axis {}", d.axis),
                });
            }
            if seen[a] & (1 << d.axis) != 0 {
                return Err(CoreError::ConflictingConstraint {
                    node: d.node,
                    first: format!("constrained on axis {}", d.axis),
                    second: "constrained again on the same axis".into(),
                });
            }
            seen[a] |= 1 << d.axis;
            if let DofMotion::Prescribed { amplitude, .. } = d.motion
                && amplitude as usize >= self.amplitudes.len()
            {
                return Err(CoreError::BadReference {
                    kind: "constraint",
                    index: i,
                    what: "amplitude",
                    value: amplitude as usize,
                    count: self.amplitudes.len(),
                });
            }
        }
        for (pi, p) in self.planes.iter().enumerate() {
            for (k, &a) in p.nodes.iter().enumerate() {
                if a as usize >= n {
                    return Err(CoreError::BadNode {
                        kind: format!("plane constraint {pi}"),
                        index: k,
                        node: a,
                        n_nodes: n,
                    });
                }
                if model.node_body[a as usize] != NO_BODY {
                    return Err(CoreError::ConflictingConstraint {
                        node: a,
                        first: format!("tied to rigid body {}", model.node_body[a as usize]),
                        second: format!("on mirror plane {pi}"),
                    });
                }
            }
        }
        if self.bodies.len() != model.bodies.len() {
            return Err(CoreError::BadParameter {
                field: "constraints: bodies".into(),
                value: self.bodies.len() as f64,
                reason: "need one body constraint per model body (use Constraints::new(model))",
            });
        }
        Ok(())
    }

    /// The target coordinate of a constrained dof at time `t`.
    #[inline]
    pub fn target(&self, d: &DofConstraint, t: f64) -> f64 {
        match d.motion {
            DofMotion::Fixed { value } => value,
            DofMotion::Prescribed {
                base,
                magnitude,
                amplitude,
            } => base + magnitude * self.amplitudes[amplitude as usize].value(t),
        }
    }

    /// A per-node bit mask of constrained axes (bit k = axis k), and bit 3 for a node on a plane.
    pub fn dof_mask(&self, model: &Model) -> Vec<u8> {
        let mut m = vec![0u8; model.n_nodes()];
        for d in &self.dofs {
            m[d.node as usize] |= 1 << d.axis;
        }
        for p in &self.planes {
            for &a in &p.nodes {
                m[a as usize] |= 8;
            }
        }
        m
    }

    /// Whether any body axis is prescribed (so the body does work on the model).
    pub fn any_body_prescribed(&self) -> bool {
        self.bodies.iter().any(|b| {
            b.translation
                .iter()
                .chain(b.rotation.iter())
                .any(|a| matches!(a, AxisMotion::Prescribed { .. }))
        })
    }
}
