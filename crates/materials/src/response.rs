//! Taut / wrinkled / slack response of the elastic film laws: the criterion of §4.2 on the trial
//! stress, then the taut stress, the relaxed (wrinkled) stress, or zero.
//!
//! A membrane never returns compression: when a criterion says taut but the trial minor stress is
//! not positive (possible only for the strain criterion, at round-off for isotropic films or in
//! earnest for strongly orthotropic ones), the wrinkled stress is returned instead.

use crate::criterion::{TrialState, WrinklingCriterion};
use crate::isotropic::IsotropicElastic;
use crate::kang_im::{kang_im_stress, natural_transverse_strain};
use crate::law::{FilmState, MembraneResponse, Voigt};
use crate::miller_hedgepeth::miller_hedgepeth_stress_in;
use crate::orthotropic::Orthotropic;
use crate::principal::{
    principal_strain, principal_strain_frame, principal_stress, principal_stress_frame,
    strain_angle, stress_angle,
};
use std::f64::consts::PI;

const SLACK: MembraneResponse = MembraneResponse {
    stress: [0.0; 3],
    state: FilmState::Slack,
    wrinkle_angle: 0.0,
};

/// Isotropic film: taut `D_t·E`, Miller–Hedgepeth when wrinkled, zero when slack.
///
/// The solver calls this once per triangle per iteration, so it does the principal analysis of
/// the trial stress and of the strain once each with one `sqrt` (no angle), and one `atan2` for
/// the reported angle of the state it returns (the wrinkled stress comes from `cos 2φ`,
/// `sin 2φ` of the strain's principal frame, [`miller_hedgepeth_stress_in`]).
#[inline]
pub fn isotropic_response(
    law: &IsotropicElastic,
    criterion: WrinklingCriterion,
    strain: &Voigt,
) -> MembraneResponse {
    isotropic::<true>(law, criterion, strain)
}

/// [`isotropic_response`] without the angle (`wrinkle_angle = 0`, no `atan2`): the
/// [`crate::MembraneLaw::respond_stress`] of the isotropic laws.
#[inline]
pub fn isotropic_stress(
    law: &IsotropicElastic,
    criterion: WrinklingCriterion,
    strain: &Voigt,
) -> MembraneResponse {
    isotropic::<false>(law, criterion, strain)
}

#[inline(always)]
fn isotropic<const ANGLE: bool>(
    law: &IsotropicElastic,
    criterion: WrinklingCriterion,
    strain: &Voigt,
) -> MembraneResponse {
    let trial = law.stress(strain);
    let ps = principal_stress_frame(&trial);
    let pe = principal_strain_frame(strain);
    let t = TrialState {
        sigma1: ps.major,
        sigma2: ps.minor,
        eps1: pe.major,
        eps2: pe.minor,
        eps2_natural: -law.poisson * pe.major,
    };
    match criterion.classify(&t) {
        FilmState::Slack => SLACK,
        FilmState::Taut if ps.minor > 0.0 => MembraneResponse {
            stress: trial,
            state: FilmState::Taut,
            wrinkle_angle: if ANGLE { stress_angle(&trial) } else { 0.0 },
        },
        _ if pe.major > 0.0 => MembraneResponse {
            stress: miller_hedgepeth_stress_in(law.young, &pe),
            state: FilmState::Wrinkled,
            wrinkle_angle: if ANGLE { strain_angle(strain) } else { 0.0 },
        },
        _ => SLACK,
    }
}

/// Orthotropic film: taut `Ĉ·E`, Kang–Im when wrinkled, zero when slack (or when no direction
/// carries tension).
#[inline]
pub fn orthotropic_response(
    c: &Orthotropic,
    criterion: WrinklingCriterion,
    strain: &Voigt,
) -> MembraneResponse {
    let trial = c.stress(strain);
    let ps = principal_stress(&trial);
    let pe = principal_strain(strain);
    let eps2_natural = match criterion {
        WrinklingCriterion::Strain => natural_transverse_strain(c, pe.angle, pe.major),
        _ => 0.0,
    };
    let t = TrialState {
        sigma1: ps.major,
        sigma2: ps.minor,
        eps1: pe.major,
        eps2: pe.minor,
        eps2_natural,
    };
    match criterion.classify(&t) {
        FilmState::Slack => SLACK,
        FilmState::Taut if ps.minor > 0.0 => MembraneResponse {
            stress: trial,
            state: FilmState::Taut,
            wrinkle_angle: ps.angle.rem_euclid(PI),
        },
        _ => match kang_im_stress(c, strain) {
            Some(w) => MembraneResponse {
                stress: w.stress,
                state: FilmState::Wrinkled,
                wrinkle_angle: w.angle,
            },
            None => SLACK,
        },
    }
}
