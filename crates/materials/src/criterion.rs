//! The three wrinkling criteria and the state they report (PHYSICS.md §4.2).

use crate::law::FilmState;

/// Which test decides taut / wrinkled / slack from the trial (taut) stress `σ1 ≥ σ2` and the
/// principal strains `ε1 ≥ ε2`.
///
/// | criterion | taut | wrinkled | slack |
/// | --- | --- | --- | --- |
/// | stress | σ2 > 0 | σ2 ≤ 0 and σ1 > 0 | σ1 ≤ 0 |
/// | strain | ε1 > 0 and ε2 > ε2ᵤ | ε1 > 0 and ε2 ≤ ε2ᵤ | ε1 ≤ 0 |
/// | mixed (default) | σ2 > 0 | σ2 ≤ 0 and ε1 > 0 | σ2 ≤ 0 and ε1 ≤ 0 |
///
/// `ε2ᵤ` is the *natural* transverse strain of a uniaxial stress along the major principal
/// strain: `−ν·ε1` for an isotropic film (the table of PHYSICS.md); for an orthotropic film the
/// Kang–Im `εy_u` at the major principal strain direction, which reduces to `−ν·ε1`.
///
/// Mixed is the default: the stress test alone calls a film slack that is stretched in one
/// direction and squeezed hard in the other (σ1 ≤ 0 < ε1) although it carries tension along the
/// wrinkles; the strain test alone needs a Poisson ratio; mixed uses the trial stress for
/// taut/not-taut and the strain for wrinkled/slack, which is the usual choice (Kang & Im 1997).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum WrinklingCriterion {
    /// Principal-stress criterion.
    Stress,
    /// Principal-strain criterion.
    Strain,
    /// Stress for taut, strain for wrinkled vs slack.
    #[default]
    Mixed,
}

/// The quantities a criterion looks at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrialState {
    /// Major principal trial stress σ1.
    pub sigma1: f64,
    /// Minor principal trial stress σ2.
    pub sigma2: f64,
    /// Major principal strain ε1.
    pub eps1: f64,
    /// Minor principal strain ε2.
    pub eps2: f64,
    /// Natural transverse strain `ε2ᵤ` of a uniaxial stress along ε1 (only the strain criterion
    /// reads it).
    pub eps2_natural: f64,
}

impl WrinklingCriterion {
    /// The state the criterion reports.
    #[inline]
    pub fn classify(self, t: &TrialState) -> FilmState {
        match self {
            WrinklingCriterion::Stress => {
                if t.sigma2 > 0.0 {
                    FilmState::Taut
                } else if t.sigma1 > 0.0 {
                    FilmState::Wrinkled
                } else {
                    FilmState::Slack
                }
            }
            WrinklingCriterion::Strain => {
                if t.eps1 <= 0.0 {
                    FilmState::Slack
                } else if t.eps2 > t.eps2_natural {
                    FilmState::Taut
                } else {
                    FilmState::Wrinkled
                }
            }
            WrinklingCriterion::Mixed => {
                if t.sigma2 > 0.0 {
                    FilmState::Taut
                } else if t.eps1 > 0.0 {
                    FilmState::Wrinkled
                } else {
                    FilmState::Slack
                }
            }
        }
    }

    /// Parse `"stress"`, `"strain"` or `"mixed"` (any case).
    pub fn parse(name: &str) -> Option<Self> {
        match name.to_ascii_lowercase().as_str() {
            "stress" => Some(Self::Stress),
            "strain" => Some(Self::Strain),
            "mixed" => Some(Self::Mixed),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use FilmState::*;
    use WrinklingCriterion::*;

    fn t(sigma1: f64, sigma2: f64, eps1: f64, eps2: f64) -> TrialState {
        TrialState {
            sigma1,
            sigma2,
            eps1,
            eps2,
            eps2_natural: -0.3 * eps1,
        }
    }

    #[test]
    fn table_of_physics_4_2() {
        // Biaxial tension: taut for all three.
        for c in [Stress, Strain, Mixed] {
            assert_eq!(c.classify(&t(2.0, 1.0, 2.0, 1.0)), Taut);
        }
        // Stretched one way, squeezed hard the other: σ1 ≤ 0 < ε1.
        let squeezed = t(-0.1, -3.0, 0.1, -3.0);
        assert_eq!(Stress.classify(&squeezed), Slack);
        assert_eq!(Strain.classify(&squeezed), Wrinkled);
        assert_eq!(Mixed.classify(&squeezed), Wrinkled);
        // Uniaxial-ish: σ2 ≤ 0 < σ1, ε2 < −ν ε1.
        for c in [Stress, Strain, Mixed] {
            assert_eq!(c.classify(&t(1.0, -0.1, 1.0, -0.5)), Wrinkled);
        }
        // Compressed both ways.
        for c in [Stress, Strain, Mixed] {
            assert_eq!(c.classify(&t(-1.0, -2.0, -1.0, -2.0)), Slack);
        }
        assert_eq!(WrinklingCriterion::parse("MIXED"), Some(Mixed));
        assert_eq!(WrinklingCriterion::default(), Mixed);
    }
}
