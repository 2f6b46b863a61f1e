//! The initial lobed 3-D shape (PHYSICS.md §2.2): at every station `s` the film between two
//! neighbouring tendons is a circular arc over their chord.
//!
//! The arc lies in the plane that contains the chord and is normal to the lobe's centre line
//! `M(s) = (R(s)·cos(θ/2), z(s))` in the meridian plane through the lobe crown, so it bulges along
//! the surface normal everywhere (near the poles, where the tendons run almost horizontally,
//! that normal is almost vertical). Across the lobe the film is parametrised by the fraction
//! `f ∈ [0, 1]` of the arc length, `ψ = (f − ½)·α` the angle from the crown:
//!
//! ```text
//! P = (R cos(θ/2) + h N_r)·e_r(φ_c) + (ρ sin ψ)·e_φ(φ_c) + (z + h N_z)·e_z,
//! h = ρ(cos ψ − cos(α/2)),   N ∝ (dz/ds, −cos(θ/2)·dr/ds),   φ_c = (l + ½)θ
//! ```
//!
//! At `f = 0` and `f = 1` this is the tendon point `R·e_r(lθ)` and `R·e_r((l+1)θ)`.

use crate::design::Design;
use crate::pattern::bulge_radius;
use std::f64::consts::PI;

/// The lobed surface of a design.
#[derive(Debug, Clone, Copy)]
pub struct LobeSurface<'a> {
    /// The design.
    pub design: &'a Design,
}

impl<'a> LobeSurface<'a> {
    /// The lobed surface of `design`.
    pub fn new(design: &'a Design) -> Self {
        Self { design }
    }

    /// Lobe angle `θ = 2π/n`.
    pub fn theta(&self) -> f64 {
        2.0 * PI / self.design.lobes as f64
    }

    /// Tendon point of seam `l` at station `s`: `R(s)·e_r(lθ) + z(s)·e_z`.
    pub fn tendon_point(&self, s: f64, seam: usize) -> [f64; 3] {
        let (r, z, _, _) = self.design.curve.station(s);
        let phi = seam as f64 * self.theta();
        [r * phi.cos(), r * phi.sin(), z]
    }

    /// Point at station `s`, arc fraction `f` of lobe `lobe` (between seams `lobe` and `lobe + 1`).
    pub fn point(&self, s: f64, f: f64, lobe: usize) -> [f64; 3] {
        let (r, z, dr, dz) = self.design.curve.station(s);
        let half = 0.5 * self.theta();
        let alpha = self.design.bulge_angle(s);
        let chord = 2.0 * r * half.sin();
        let rho = bulge_radius(chord, alpha);
        let psi = (f - 0.5) * alpha;
        let h = rho * (psi.cos() - (0.5 * alpha).cos());
        let along = rho * psi.sin();
        let (nr, nz) = {
            let (a, b) = (dz, -half.cos() * dr);
            let l = (a * a + b * b).sqrt();
            (a / l, b / l)
        };
        let radial = r * half.cos() + h * nr;
        let phi_c = (lobe as f64 + 0.5) * self.theta();
        let (sp, cp) = phi_c.sin_cos();
        [
            radial * cp - along * sp,
            radial * sp + along * cp,
            z + h * nz,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design() -> Design {
        let text = include_str!("../../../data/designs/nasa-b1.toml");
        Design::from_toml_str(text, "nasa-b1.toml").unwrap()
    }

    #[test]
    fn arc_ends_are_the_tendons_and_the_crown_has_the_bulge_rise() {
        let d = design();
        let ls = LobeSurface::new(&d);
        let s = 0.5 * d.curve.length();
        for (f, seam) in [(0.0, 3), (1.0, 4)] {
            let p = ls.point(s, f, 3);
            let t = ls.tendon_point(s, seam);
            for k in 0..3 {
                assert!((p[k] - t[k]).abs() < 1e-12);
            }
        }
        // crown at the equator: distance from the axis = R cos(θ/2) + ρ(1 − cos(α/2)) = D_max/2
        let p = ls.point(s, 0.5, 0);
        let rc = (p[0] * p[0] + p[1] * p[1]).sqrt();
        assert!((rc - 0.5 * d.crown_diameter()).abs() < 1e-12);
    }

    #[test]
    fn arc_points_lie_on_a_circle_of_the_bulge_radius() {
        let d = design();
        let ls = LobeSurface::new(&d);
        for &s in &[1.0, 5.0, 17.0, 30.0] {
            let p: Vec<[f64; 3]> = [0.0, 0.3, 0.5, 0.8]
                .iter()
                .map(|&f| ls.point(s, f, 7))
                .collect();
            // circumradius of three points equals ρ
            let rho = crate::pattern::bulge_radius(d.chord(s), d.bulge_angle(s));
            let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
            let norm = |a: [f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            let (a, b, c) = (
                norm(sub(p[1], p[0])),
                norm(sub(p[2], p[1])),
                norm(sub(p[2], p[0])),
            );
            let sp = 0.5 * (a + b + c);
            let area = (sp * (sp - a) * (sp - b) * (sp - c)).sqrt();
            assert!((a * b * c / (4.0 * area) / rho - 1.0).abs() < 1e-6, "s={s}");
        }
    }
}
