//! Rigid bodies (end fittings, PHYSICS.md §6): a body with a reference point, mass and inertia,
//! and a list of tied nodes that move rigidly with it. The solver integrates the body together
//! with the free nodes: the forces on the tied nodes go into the body's force and torque, and
//! after the body moves the tied nodes are placed at `c + R·r0` with velocity `v + ω × (x − c)`.
//!
//! The masses of the tied nodes are lumped into the body (translational mass `Σm_i`, inertia
//! `Σ m_i(|r|²·1 − r rᵀ)` about the reference point), so a body with zero own mass is valid as
//! long as it ties nodes with mass.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::amplitude::Amplitude;

/// A rigid body definition (static; part of the [`crate::Model`]).
#[derive(Clone, Debug)]
pub struct RigidBody {
    /// A name for reports ("bottom fitting").
    pub name: String,
    /// Initial position of the reference point (centre of rotation), m.
    pub reference: [f64; 3],
    /// Own mass (beyond the tied nodes), kg.
    pub mass: f64,
    /// Own inertia about the reference point in the initial orientation, kg·m².
    pub inertia: [[f64; 3]; 3],
    /// Nodes tied to the body.
    pub tied_nodes: Vec<u32>,
}

impl RigidBody {
    /// A body with the given own mass and inertia tying `nodes`.
    pub fn new(
        name: &str,
        reference: [f64; 3],
        mass: f64,
        inertia: [[f64; 3]; 3],
        nodes: Vec<u32>,
    ) -> Self {
        RigidBody {
            name: name.to_string(),
            reference,
            mass,
            inertia,
            tied_nodes: nodes,
        }
    }
}

/// The moving state of a body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// Position of the reference point, m.
    pub position: [f64; 3],
    /// Rotation from the initial orientation (row-major 3×3).
    pub rotation: [[f64; 3]; 3],
    /// Velocity of the reference point (half-step velocity in the explicit loop), m/s.
    pub velocity: [f64; 3],
    /// Angular velocity in world axes, rad/s.
    pub angular_velocity: [f64; 3],
}

impl BodyState {
    /// At rest at `position` with no rotation.
    pub fn at_rest(position: [f64; 3]) -> Self {
        BodyState {
            position,
            rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            velocity: [0.0; 3],
            angular_velocity: [0.0; 3],
        }
    }
    /// Rotation as an nalgebra matrix.
    pub fn rotation_matrix(&self) -> Matrix3<f64> {
        let r = &self.rotation;
        Matrix3::new(
            r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
        )
    }
    fn set_rotation(&mut self, m: &Matrix3<f64>) {
        for i in 0..3 {
            for j in 0..3 {
                self.rotation[i][j] = m[(i, j)];
            }
        }
    }
}

/// An external force and torque (about the reference point) on a body, from loads such as the
/// gas pressure on a fitting disc.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyLoad {
    /// Force, N.
    pub force: [f64; 3],
    /// Torque about the body's reference point, N·m.
    pub torque: [f64; 3],
}

/// How one translational or rotational axis of a body moves.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum AxisMotion {
    /// Free (driven by the forces).
    #[default]
    Free,
    /// Held at its value when the step starts (velocity zero).
    Fixed,
    /// Follows `base + magnitude·A(t)` where `base` is the value when the constraint was set
    /// (translation in m, rotation angle about the world axis in rad — rotations are applied
    /// incrementally, so a prescribed rotation is exact only about one axis at a time).
    Prescribed {
        /// The value when the constraint was set.
        base: f64,
        /// Total displacement or angle.
        magnitude: f64,
        /// The amplitude.
        amplitude: Amplitude,
    },
}

/// Per-axis motion of a body (world axes x, y, z).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct BodyConstraint {
    /// Translation of the reference point.
    pub translation: [AxisMotion; 3],
    /// Rotation about world axes through the reference point.
    pub rotation: [AxisMotion; 3],
}

impl BodyConstraint {
    /// All six axes fixed.
    pub fn fixed() -> Self {
        BodyConstraint {
            translation: [AxisMotion::Fixed, AxisMotion::Fixed, AxisMotion::Fixed],
            rotation: [AxisMotion::Fixed, AxisMotion::Fixed, AxisMotion::Fixed],
        }
    }
    /// All six axes free.
    pub fn free() -> Self {
        Self::default()
    }
}

/// Mass properties of a body with its tied nodes, at the current configuration.
#[derive(Clone, Copy, Debug)]
pub struct BodyMass {
    /// Translational mass, kg.
    pub mass: f64,
    /// World inertia about the reference point, kg·m².
    pub inertia: Matrix3<f64>,
}

/// Sum the body's own mass and inertia with those of its tied nodes (`node_mass` may be the
/// physical or the fictitious masses).
/// `own_scale` multiplies the body's own mass and inertia (mass scaling; 0 in the relaxation,
/// whose fictitious masses come from the tied nodes' stiffness only).
pub fn body_mass(
    body: &RigidBody,
    state: &BodyState,
    x: &[[f64; 3]],
    node_mass: &[f64],
    own_scale: f64,
) -> BodyMass {
    let r = state.rotation_matrix();
    let i0 = Matrix3::from_fn(|i, j| body.inertia[i][j]);
    let mut inertia = r * i0 * r.transpose() * own_scale;
    let mut mass = body.mass * own_scale;
    let c = Vector3::from(state.position);
    for &a in &body.tied_nodes {
        let m = node_mass[a as usize];
        let d = Vector3::from(x[a as usize]) - c;
        mass += m;
        inertia += m * (Matrix3::identity() * d.dot(&d) - d * d.transpose());
    }
    // A body whose tied nodes are collinear with the reference point has a singular inertia;
    // regularise with a tiny isotropic term so the solve is defined (the axis is then governed by
    // its constraint or stays at rest).
    let scale = inertia.trace().abs().max(mass * 1e-12).max(1e-300);
    inertia += Matrix3::identity() * (1e-9 * scale);
    BodyMass {
        mass: mass.max(1e-300),
        inertia,
    }
}

/// Advance a body by one step: velocities from the total load (`force`, `torque` about the
/// reference point), then constraints, then position and rotation. Returns the reaction
/// (constraint) force and torque that the constraints applied, for energy accounting.
pub fn advance_body(
    state: &mut BodyState,
    mass: &BodyMass,
    force: [f64; 3],
    torque: [f64; 3],
    constraint: &BodyConstraint,
    dt_vel: f64,
    dt_pos: f64,
    t_next: f64,
    gyroscopic: bool,
) -> BodyLoad {
    let v_old = Vector3::from(state.velocity);
    let w_old = Vector3::from(state.angular_velocity);
    let f = Vector3::from(force);
    let mut tq = Vector3::from(torque);
    if gyroscopic {
        tq -= w_old.cross(&(mass.inertia * w_old));
    }
    let mut v = v_old + f * (dt_vel / mass.mass);
    let inv = mass.inertia.try_inverse().unwrap_or_else(Matrix3::zeros);
    let mut w = w_old + inv * tq * dt_vel;
    let v_free = v;
    let w_free = w;
    for k in 0..3 {
        match &constraint.translation[k] {
            AxisMotion::Free => {}
            AxisMotion::Fixed => v[k] = 0.0,
            AxisMotion::Prescribed {
                base,
                magnitude,
                amplitude,
            } => {
                let target = base + magnitude * amplitude.value(t_next);
                v[k] = if dt_pos > 0.0 {
                    (target - state.position[k]) / dt_pos
                } else {
                    0.0
                };
            }
        }
        match &constraint.rotation[k] {
            AxisMotion::Free => {}
            AxisMotion::Fixed => w[k] = 0.0,
            AxisMotion::Prescribed {
                magnitude,
                amplitude,
                ..
            } => {
                let t_now = t_next - dt_pos;
                let dth = magnitude * (amplitude.value(t_next) - amplitude.value(t_now));
                w[k] = if dt_pos > 0.0 { dth / dt_pos } else { 0.0 };
            }
        }
    }
    let reaction_f = if dt_vel > 0.0 {
        (v - v_free) * (mass.mass / dt_vel)
    } else {
        Vector3::zeros()
    };
    let reaction_t = if dt_vel > 0.0 {
        mass.inertia * (w - w_free) / dt_vel
    } else {
        Vector3::zeros()
    };
    state.velocity = v.into();
    state.angular_velocity = w.into();
    for k in 0..3 {
        state.position[k] += v[k] * dt_pos;
    }
    let rot = Rotation3::new(w * dt_pos);
    let r = rot.matrix() * state.rotation_matrix();
    state.set_rotation(&r);
    BodyLoad {
        force: reaction_f.into(),
        torque: reaction_t.into(),
    }
}

/// Place the tied nodes of a body at `c + R·(X0 − C0)` with the rigid velocity field.
pub fn place_tied_nodes(
    body: &RigidBody,
    state: &BodyState,
    x0: &[[f64; 3]],
    x: &mut [[f64; 3]],
    v: &mut [[f64; 3]],
) {
    let r = state.rotation_matrix();
    let c = Vector3::from(state.position);
    let c0 = Vector3::from(body.reference);
    let w = Vector3::from(state.angular_velocity);
    let vc = Vector3::from(state.velocity);
    for &a in &body.tied_nodes {
        let d = r * (Vector3::from(x0[a as usize]) - c0);
        x[a as usize] = (c + d).into();
        v[a as usize] = (vc + w.cross(&d)).into();
    }
}

/// Sum the forces on the tied nodes into a force and a torque about the reference point.
pub fn gather_tied_forces(
    body: &RigidBody,
    state: &BodyState,
    x: &[[f64; 3]],
    f: &[[f64; 3]],
) -> BodyLoad {
    let c = Vector3::from(state.position);
    let mut force = Vector3::zeros();
    let mut torque = Vector3::zeros();
    for &a in &body.tied_nodes {
        let fa = Vector3::from(f[a as usize]);
        force += fa;
        torque += (Vector3::from(x[a as usize]) - c).cross(&fa);
    }
    BodyLoad {
        force: force.into(),
        torque: torque.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_body_translates_and_spins_rigidly() {
        let body = RigidBody::new(
            "b",
            [0.0; 3],
            1.0,
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            vec![0, 1],
        );
        let x0 = vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]];
        let mut x = x0.clone();
        let mut v = vec![[0.0; 3]; 2];
        let mut s = BodyState::at_rest([0.0; 3]);
        s.angular_velocity = [0.0, 0.0, 1.0];
        let m = body_mass(&body, &s, &x, &[0.5, 0.5], 1.0);
        assert!((m.mass - 2.0).abs() < 1e-12);
        assert!((m.inertia[(2, 2)] - 2.0).abs() < 1e-6);
        let n = 1000;
        let dt = std::f64::consts::FRAC_PI_2 / n as f64;
        for i in 0..n {
            advance_body(
                &mut s,
                &m,
                [0.0; 3],
                [0.0; 3],
                &BodyConstraint::free(),
                dt,
                dt,
                (i + 1) as f64 * dt,
                false,
            );
        }
        place_tied_nodes(&body, &s, &x0, &mut x, &mut v);
        assert!(
            (x[0][0]).abs() < 1e-9 && (x[0][1] - 1.0).abs() < 1e-9,
            "{:?}",
            x[0]
        );
        assert!((v[0][0] + 1.0).abs() < 1e-9);
    }
}
