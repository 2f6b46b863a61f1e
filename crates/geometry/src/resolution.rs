//! Mesh resolutions (PHYSICS.md §2.3).
//!
//! `m` uniform divisions along the gore between the fittings and `q` film triangles across HALF a
//! lobe per division (`q/2` node intervals from the seam to the lobe centre line; a division of
//! one lobe therefore has `2q` triangles). Both must be even: `m` for the mirror symmetry about the
//! equator (the middle band would otherwise map onto itself with flipped diagonals), `q` because a
//! strip of quads always has two triangles per quad.
//!
//! Named levels: `coarse` = 34×2, `medium` = 68×2, `thesis` = 68×2, `fine` = 68×4. The reference
//! FE model ("68 × 4 triangles across the lobe", 54 400 film triangles for 200 lobes, PHYSICS.md
//! §2.3) counts triangles across the WHOLE lobe; in our half-lobe count it is 68×2, so `thesis`
//! and `medium` are the same mesh. `fine` (68×4 per half lobe) has twice as many triangles.

use crate::error::MeshError;
use std::str::FromStr;

/// Divisions along the gore and triangles across half a lobe.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Resolution {
    /// Divisions `m` along the gore between the fittings (even, ≥ 2).
    pub divisions: usize,
    /// Film triangles `q` across half a lobe per division (even, ≥ 2).
    pub half_lobe_triangles: usize,
}

impl Resolution {
    /// 34 × 2.
    pub const COARSE: Self = Self {
        divisions: 34,
        half_lobe_triangles: 2,
    };
    /// 68 × 2.
    pub const MEDIUM: Self = Self {
        divisions: 68,
        half_lobe_triangles: 2,
    };
    /// 68 × 2 per half lobe = the reference FE model's "68 × 4 across the lobe".
    pub const THESIS: Self = Self {
        divisions: 68,
        half_lobe_triangles: 2,
    };
    /// 68 × 4.
    pub const FINE: Self = Self {
        divisions: 68,
        half_lobe_triangles: 4,
    };

    /// Checked constructor.
    pub fn new(divisions: usize, half_lobe_triangles: usize) -> Result<Self, MeshError> {
        let given = format!("{divisions}x{half_lobe_triangles}");
        if divisions < 2 || !divisions.is_multiple_of(2) {
            return Err(MeshError::Resolution {
                given,
                problem: "the number of divisions along the gore must be even and at least 2"
                    .into(),
            });
        }
        if half_lobe_triangles < 2 || !half_lobe_triangles.is_multiple_of(2) {
            return Err(MeshError::Resolution {
                given,
                problem: "the number of triangles across half a lobe must be even and at least 2"
                    .into(),
            });
        }
        Ok(Self {
            divisions,
            half_lobe_triangles,
        })
    }

    /// Node intervals from the seam to the lobe centre line, `k = q/2`.
    pub fn half_lobe_intervals(&self) -> usize {
        self.half_lobe_triangles / 2
    }

    /// Film triangles of a full hull of `lobes` lobes: `2·m·q·n`.
    pub fn film_triangles(&self, lobes: usize) -> usize {
        2 * self.divisions * self.half_lobe_triangles * lobes
    }
}

impl FromStr for Resolution {
    type Err = MeshError;
    fn from_str(s: &str) -> Result<Self, MeshError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "coarse" => Ok(Self::COARSE),
            "medium" => Ok(Self::MEDIUM),
            "thesis" => Ok(Self::THESIS),
            "fine" => Ok(Self::FINE),
            other => {
                let bad = || MeshError::Resolution {
                    given: s.to_string(),
                    problem: "not a named resolution nor MxQ".into(),
                };
                let (a, b) = other.split_once(['x', '×', '*']).ok_or_else(bad)?;
                let m = a.trim().parse().map_err(|_| bad())?;
                let q = b.trim().parse().map_err(|_| bad())?;
                Self::new(m, q).map_err(|e| match e {
                    MeshError::Resolution { problem, .. } => MeshError::Resolution {
                        given: s.to_string(),
                        problem,
                    },
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_thesis_resolution_has_54400_film_triangles_for_200_lobes() {
        let r: Resolution = "thesis".parse().unwrap();
        assert_eq!(r.film_triangles(200), 54_400);
        assert_eq!("68x2".parse::<Resolution>().unwrap(), r);
    }

    #[test]
    fn bad_resolutions_are_rejected() {
        for s in ["67x2", "68x3", "68x0", "abc", "0x2", "68"] {
            assert!(s.parse::<Resolution>().is_err(), "{s}");
        }
    }
}
