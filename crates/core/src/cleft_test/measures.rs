//! Measures of a clefting test (PHYSICS.md §9): the cleft factor CF6, cylindrical displacement
//! fields relative to the symmetric state, and the number of lobes ingested by a cleft.
//!
//! All functions take plain node positions so they apply to any run (and to files read back).

use std::f64::consts::PI;

/// The critical cleft factor: a design is clefted when `CF6 > 0.8` (PHYSICS.md §9).
pub const CF6_CLEFTED: f64 = 0.8;

/// Cleft factor `CF6 = (V_cleft / V_sym − 1)·100`: the percent volume gain of the clefted
/// equilibrium over the symmetric one at the same load.
pub fn cf6(v_sym: f64, v_cleft: f64) -> f64 {
    (v_cleft / v_sym - 1.0) * 100.0
}

/// A cylindrical frame about the axis through the two fitting centres: origin at the bottom
/// fitting, `e_z` towards the top fitting, `e_x` the global x axis made normal to `e_z` (global y
/// when x is nearly parallel to the axis), `e_y = e_z × e_x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylindricalFrame {
    /// The bottom fitting centre.
    pub origin: [f64; 3],
    /// Unit vectors of the frame.
    pub ex: [f64; 3],
    /// Unit vector, `e_z × e_x`.
    pub ey: [f64; 3],
    /// Unit vector along the axis, bottom to top.
    pub ez: [f64; 3],
}

use crate::vec3::{cross, dot, sub};

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

impl CylindricalFrame {
    /// The frame of the axis from `bottom` to `top` (the two fitting centres). Returns `None` when
    /// the two points coincide.
    pub fn through(bottom: [f64; 3], top: [f64; 3]) -> Option<Self> {
        let axis = sub(top, bottom);
        if dot(axis, axis) <= 0.0 || !dot(axis, axis).is_finite() {
            return None;
        }
        let ez = unit(axis);
        let seed = if ez[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let ex = unit(sub(seed, scale(ez, dot(seed, ez))));
        let ey = cross(ez, ex);
        Some(Self {
            origin: bottom,
            ex,
            ey,
            ez,
        })
    }

    /// `(r, θ, z)` of a point: radius from the axis, azimuth in (−π, π], height along the axis.
    pub fn coordinates(&self, x: [f64; 3]) -> (f64, f64, f64) {
        let d = sub(x, self.origin);
        let (px, py, pz) = (dot(d, self.ex), dot(d, self.ey), dot(d, self.ez));
        (px.hypot(py), py.atan2(px), pz)
    }
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

/// Per-node cylindrical displacements of a state relative to the symmetric state, each in its own
/// frame (the axis through its own fitting centres): `Δz`, `Δr` (m) and `Δθ` (rad, wrapped to
/// (−π, π]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CylindricalFields {
    /// Change of height along the axis, m.
    pub dz: Vec<f64>,
    /// Change of distance from the axis, m.
    pub dr: Vec<f64>,
    /// Change of azimuth, rad.
    pub dtheta: Vec<f64>,
}

/// Cylindrical displacement fields of `current` (in `current_frame`) relative to `symmetric`
/// (in `symmetric_frame`); both slices index the same nodes.
pub fn cylindrical_displacements(
    symmetric: &[[f64; 3]],
    symmetric_frame: &CylindricalFrame,
    current: &[[f64; 3]],
    current_frame: &CylindricalFrame,
) -> CylindricalFields {
    let n = symmetric.len().min(current.len());
    let mut out = CylindricalFields {
        dz: Vec::with_capacity(n),
        dr: Vec::with_capacity(n),
        dtheta: Vec::with_capacity(n),
    };
    for i in 0..n {
        let (r0, t0, z0) = symmetric_frame.coordinates(symmetric[i]);
        let (r1, t1, z1) = current_frame.coordinates(current[i]);
        out.dz.push(z1 - z0);
        out.dr.push(r1 - r0);
        out.dtheta.push(wrap_angle(t1 - t0));
    }
    out
}

/// An angle wrapped to (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI { w + 2.0 * PI } else { w }
}

/// Number of lobes ingested by a cleft, from the jump of `Δθ` across it (PHYSICS.md §9):
/// `jump · n / 2π` (rad form of `·n/360°`).
///
/// `ring` lists the nodes of one latitude ring (the equator is the usual choice), `theta_sym` their
/// symmetric azimuths and `dtheta` their azimuth changes. The cleft is located at the node of the
/// ring with the most negative `Δr` (`dr`); the ring is cut diametrically opposite to it, where
/// `Δθ` is continuous, and unrolled in order of symmetric azimuth. Across the cleft the material
/// that the fold ingests leaves a jump in `Δθ` equal to the angle it occupied; away from the cleft
/// `Δθ` varies slowly. The jump is the range `max Δθ − min Δθ` of the unrolled (unwrapped) ring.
/// With no cleft (all `Δθ` equal), it is 0.
pub fn lobes_ingested(
    ring: &[u32],
    theta_sym: &[f64],
    dtheta: &[f64],
    dr: &[f64],
    n_lobes: usize,
) -> f64 {
    if ring.len() < 3 {
        return 0.0;
    }
    let deepest = ring
        .iter()
        .copied()
        .min_by(|&a, &b| dr[a as usize].total_cmp(&dr[b as usize]))
        .expect("ring is not empty");
    let cut = wrap_angle(theta_sym[deepest as usize] + PI);
    // Order the ring by azimuth measured from the cut, in [0, 2π).
    let mut order: Vec<(f64, f64)> = ring
        .iter()
        .map(|&i| {
            (
                (theta_sym[i as usize] - cut).rem_euclid(2.0 * PI),
                dtheta[i as usize],
            )
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Unwrap Δθ along the ring, so a jump larger than π between neighbours is not mistaken.
    let mut prev = order[0].1;
    let mut acc = prev;
    let (mut lo, mut hi) = (acc, acc);
    for &(_, d) in &order[1..] {
        acc += wrap_angle(d - prev);
        prev = d;
        lo = lo.min(acc);
        hi = hi.max(acc);
    }
    (hi - lo) * n_lobes as f64 / (2.0 * PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cf6_is_percent_volume_gain() {
        // REFERENCE.md 27 m balloons: nasa-b1 6876 → 6939 m³ gives CF6 = 0.916 (published 0.92).
        assert!((cf6(6876.0, 6939.0) - 0.91623).abs() < 1e-4);
        assert_eq!(cf6(5.0, 5.0), 0.0);
    }

    #[test]
    fn frame_of_a_tilted_axis_gives_cylindrical_coordinates() {
        let f = CylindricalFrame::through([1.0, 2.0, 3.0], [1.0, 2.0, 13.0]).unwrap();
        let (r, t, z) = f.coordinates([1.0, 4.0, 8.0]);
        assert!((r - 2.0).abs() < 1e-15 && (t - PI / 2.0).abs() < 1e-15 && (z - 5.0).abs() < 1e-15);
        // A tilted axis: a point on it has r = 0 and z = its distance from the origin.
        let g = CylindricalFrame::through([0.0; 3], [3.0, 0.0, 4.0]).unwrap();
        let (r, _, z) = g.coordinates([0.6, 0.0, 0.8]);
        assert!(r.abs() < 1e-15 && (z - 1.0).abs() < 1e-15);
        assert!(CylindricalFrame::through([1.0; 3], [1.0; 3]).is_none());
    }

    #[test]
    fn rigid_motion_of_the_whole_hull_leaves_no_cylindrical_displacement() {
        // A hull moved and tilted rigidly, fittings included, has Δr = Δz = 0 and a uniform Δθ = 0
        // (the frame follows the axis).
        let sym: Vec<[f64; 3]> = (0..40)
            .map(|i| {
                let t = i as f64 * 0.37;
                [2.0 * t.cos(), 2.0 * t.sin(), 0.1 * i as f64]
            })
            .collect();
        let (c, s) = (0.3f64.cos(), 0.3f64.sin()); // tilt about y by 0.3 rad, then shift
        let mv = |p: [f64; 3]| {
            [
                c * p[0] + s * p[2] + 5.0,
                p[1] - 1.0,
                -s * p[0] + c * p[2] + 2.0,
            ]
        };
        let cur: Vec<[f64; 3]> = sym.iter().map(|&p| mv(p)).collect();
        let f0 = CylindricalFrame::through([0.0; 3], [0.0, 0.0, 4.0]).unwrap();
        let f1 = CylindricalFrame::through(mv([0.0; 3]), mv([0.0, 0.0, 4.0])).unwrap();
        let d = cylindrical_displacements(&sym, &f0, &cur, &f1);
        for i in 0..sym.len() {
            assert!(d.dr[i].abs() < 1e-12 && d.dz[i].abs() < 1e-12, "node {i}");
        }
        let spread = d.dtheta.iter().cloned().fold(f64::MIN, f64::max)
            - d.dtheta.iter().cloned().fold(f64::MAX, f64::min);
        assert!(spread < 1e-12);
    }

    #[test]
    fn lobes_ingested_counts_the_angle_a_fold_swallows() {
        // A ring of 20 lobes × 10 nodes; the material of 3 lobes (θ_sym in [0, 3·18°)) is pulled
        // into a fold at θ = 27°; the rest of the ring closes the gap uniformly.
        let n = 20;
        let per = 10;
        let m = n * per;
        let lobe = 2.0 * PI / n as f64;
        let theta_sym: Vec<f64> = (0..m)
            .map(|i| wrap_angle(i as f64 * 2.0 * PI / m as f64))
            .collect();
        let ingest = 3.0 * lobe;
        let fold_at = 1.5 * lobe;
        let mut dtheta = vec![0.0; m];
        let mut dr = vec![0.0; m];
        for i in 0..m {
            let t = (theta_sym[i]).rem_euclid(2.0 * PI);
            let t_new = if t < ingest {
                fold_at
            } else {
                // Map [ingest, 2π) onto [fold_at, fold_at + 2π).
                fold_at + (t - ingest) * (2.0 * PI) / (2.0 * PI - ingest)
            };
            dtheta[i] = wrap_angle(t_new - t);
            dr[i] = if t < ingest {
                -1.0 + (t - fold_at).abs()
            } else {
                0.0
            };
        }
        let ring: Vec<u32> = (0..m as u32).collect();
        let lobes = lobes_ingested(&ring, &theta_sym, &dtheta, &dr, n);
        assert!((lobes - 3.0).abs() < 0.2, "lobes ingested {lobes}");
        // The symmetric state ingests nothing.
        let zero = vec![0.0; m];
        assert!(lobes_ingested(&ring, &theta_sym, &zero, &zero, n).abs() < 1e-12);
    }
}
