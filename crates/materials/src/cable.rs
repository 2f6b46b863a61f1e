//! The tendon: a bar that carries no compression (PHYSICS.md §5).

/// A tendon: axial stiffness `EA`, no compression.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cable {
    /// Axial stiffness EA, N.
    pub ea: f64,
}

impl Cable {
    /// Axial force `N = EA·ε` for `ε > 0`, else 0 (engineering strain from the unstressed length).
    #[inline]
    pub fn axial_force(&self, strain: f64) -> f64 {
        if strain > 0.0 { self.ea * strain } else { 0.0 }
    }

    /// Strain energy per unit reference length, `½·EA·ε²` in tension, else 0.
    #[inline]
    pub fn energy_per_length(&self, strain: f64) -> f64 {
        if strain > 0.0 {
            0.5 * self.ea * strain * strain
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_compression_and_linear_in_tension() {
        let c = Cable { ea: 2.0e5 };
        assert_eq!(c.axial_force(-1e-3), 0.0);
        assert_eq!(c.axial_force(0.0), 0.0);
        assert!((c.axial_force(1e-3) - 200.0).abs() < 1e-12);
        // N = dW/dε.
        let (e, h) = (2e-3, 1e-6);
        let fd = (c.energy_per_length(e + h) - c.energy_per_length(e - h)) / (2.0 * h);
        assert!((fd - c.axial_force(e)).abs() < 1e-6 * c.axial_force(e));
    }
}
