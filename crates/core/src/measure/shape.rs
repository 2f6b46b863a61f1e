//! Volume, height and largest radius.

use crate::balloon::Balloon;
use crate::state::State;
use serde::Serialize;

/// Enclosed volume of the whole hull (m³) by the divergence theorem over the film triangles and
/// the fitting discs (fans from the current fitting centres), `V = Σ x_a·(x_b×x_c)/6`; a sector's
/// value is multiplied by its copy count (its mirror planes contain the axis and add nothing).
pub fn enclosed_volume(b: &Balloon, state: &State) -> f64 {
    let c0 = state.bodies[b.bottom].position;
    let c1 = state.bodies[b.top].position;
    b.mesh.enclosed_volume(&state.x, c0, c1) * b.mesh.copies as f64
}

/// Shape parameters of a state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Shape {
    /// Enclosed volume of the hull, m³.
    pub volume_m3: f64,
    /// Height between the fitting centres, m.
    pub height_m: f64,
    /// Vertical extent of the film (highest minus lowest node), m.
    pub extent_m: f64,
    /// Largest distance of a node from the axis through the two fitting centres, m.
    pub max_radius_m: f64,
}

/// Volume, height and largest radius of a state.
pub fn shape(b: &Balloon, state: &State) -> Shape {
    let c0 = state.bodies[b.bottom].position;
    let c1 = state.bodies[b.top].position;
    let axis = [c1[0] - c0[0], c1[1] - c0[1], c1[2] - c0[2]];
    let len = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let e = [axis[0] / len, axis[1] / len, axis[2] / len];
    let (mut zmin, mut zmax, mut rmax) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64);
    for p in &state.x {
        zmin = zmin.min(p[2]);
        zmax = zmax.max(p[2]);
        let d = [p[0] - c0[0], p[1] - c0[1], p[2] - c0[2]];
        let along = d[0] * e[0] + d[1] * e[1] + d[2] * e[2];
        let r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - along * along;
        rmax = rmax.max(r2.max(0.0).sqrt());
    }
    Shape {
        volume_m3: enclosed_volume(b, state),
        height_m: len,
        extent_m: zmax - zmin,
        max_radius_m: rmax,
    }
}

/// Largest distance (m) between a node of lobe `l` rotated back by `−2πl/n` about the z axis and
/// the corresponding node of lobe 0: zero for an exactly cyclically symmetric hull. `None` for a
/// mesh that is not a full hull.
pub fn cyclic_asymmetry(b: &Balloon, x: &[[f64; 3]]) -> Option<f64> {
    let m = &b.mesh;
    if m.copies != 1 || !m.closed_rims {
        return None;
    }
    let theta = 2.0 * std::f64::consts::PI / m.lobes as f64;
    let per = 2 * m.half_lobe_intervals;
    let mut worst: f64 = 0.0;
    for (n, p) in x.iter().enumerate() {
        let l = m.node_lobe[n] as usize;
        let base = n - l * per;
        let (s, c) = (-(l as f64) * theta).sin_cos();
        let q = [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]];
        let r = x[base];
        worst = worst
            .max(((q[0] - r[0]).powi(2) + (q[1] - r[1]).powi(2) + (q[2] - r[2]).powi(2)).sqrt());
    }
    Some(worst)
}
