//! The interface every film law implements, and the types it speaks in.

/// A Voigt vector in the element's material axes: strain `(E11, E22, γ12 = 2E12)` or stress
/// `(S11, S22, S12)`.
pub type Voigt = [f64; 3];

/// The most pseudoelastic strain increments one element remembers (PHYSICS.md §4.5: the reference
/// work uses 1–3 per loading ramp; a ramp–hold–unload history needs at most 2·3 + 1).
pub const MAX_INCREMENTS: usize = 8;

/// Wrinkling state of a film element (PHYSICS.md §4.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[repr(u8)]
pub enum FilmState {
    /// Biaxial tension: both principal stresses positive.
    #[default]
    Taut = 0,
    /// Uniaxial tension along the wrinkles, no stress across them.
    Wrinkled = 1,
    /// No stress at all.
    Slack = 2,
}

/// What a film law returns for one strain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MembraneResponse {
    /// 2nd Piola–Kirchhoff stress `(S11, S22, S12)` in the material axes, Pa.
    pub stress: Voigt,
    /// Taut, wrinkled or slack.
    pub state: FilmState,
    /// Angle (rad, in [0, π)) from material axis 1 to the tension direction of a wrinkled
    /// element; for a taut one, the direction of the major principal stress; 0 when slack.
    pub wrinkle_angle: f64,
}

/// Per-element strain history for pseudoelastic superposition (PHYSICS.md §4.5): the start time
/// and the total strain at the start of each increment. `count == 0` means "no history": an
/// elastic law ignores it, and a pseudoelastic law treats the whole strain as one increment
/// applied at `t = 0`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrainHistory {
    /// Number of increments started so far (the last one is the current, open increment).
    pub count: u8,
    /// `t_{i−1}` of each started increment, s.
    pub start_time: [f64; MAX_INCREMENTS],
    /// Total strain at `t_{i−1}` for each started increment.
    pub start_strain: [Voigt; MAX_INCREMENTS],
}

/// The arguments of one evaluation.
#[derive(Clone, Copy, Debug)]
pub struct LawInput<'a> {
    /// Current total Green–Lagrange strain in material axes.
    pub strain: Voigt,
    /// Current analysis time, s (used by time-dependent laws only).
    pub time: f64,
    /// The element's increment history.
    pub history: &'a StrainHistory,
}

/// A membrane constitutive law: pure, thread-safe, allocation-free.
pub trait MembraneLaw: Send + Sync {
    /// Stress, state and wrinkle angle for one strain.
    fn respond(&self, input: &LawInput<'_>) -> MembraneResponse;

    /// Stress and state only, for a solver's step loop: `wrinkle_angle` may be left at 0. The
    /// angle of every law here is the major principal direction of the returned stress (the
    /// wrinkled stresses are uniaxial along the tension direction), so a caller that needs it for
    /// output recovers it with [`crate::principal::stress_angle`] (to round-off; exactly for taut
    /// and slack). A law whose angle is free (a by-product of its stress) keeps this default.
    #[inline]
    fn respond_stress(&self, input: &LawInput<'_>) -> MembraneResponse {
        self.respond(input)
    }
}
