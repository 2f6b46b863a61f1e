//! The design-file and test-load arguments shared by `cleft inflate` and `cleft cleft-test`.

use std::path::PathBuf;

use clap::Args;
use cleft_core::geometry::design::message_number;
use cleft_core::geometry::{Design, MeshError, Resolution};

use crate::error;

/// A design file, its mesh resolution and overrides of its test load.
///
/// The numeric flags take any value that starts with a hyphen, so that a value of the wrong sign
/// gets the flag's own check (which names the flag and what it needs) rather than clap's
/// "unexpected argument". `allow_hyphen_values`, not `allow_negative_numbers`: clap's number test
/// takes no sign in an exponent, so `--raise-to -1e-3` was "unexpected argument '-1'". A flag
/// taken as the value by mistake (`--gravity --json`) is then not a number, and clap says so,
/// naming the option. `--dp-bottom` itself must be positive ([`DesignLoadArgs::apply_load`]); a
/// state below zero differential pressure is the clefting test's follow-up, `--raise-to -1`.
#[derive(Args, Debug)]
pub struct DesignLoadArgs {
    /// Design file (TOML), e.g. data/designs/nasa-b1.toml.
    pub file: PathBuf,
    /// Mesh: coarse (34x2), medium (68x2), thesis (68x2 = 54 400 triangles for 200 lobes),
    /// fine (68x4), or MxQ (divisions along the gore x triangles across half a lobe).
    #[arg(long, default_value = "coarse")]
    pub resolution: String,
    /// Differential pressure at the bottom fitting, Pa (default: the design's test load).
    #[arg(long, allow_hyphen_values = true)]
    pub dp_bottom: Option<f64>,
    /// Specific buoyancy b, Pa/m (default: the design's).
    #[arg(long, allow_hyphen_values = true)]
    pub gradient: Option<f64>,
    /// Gravity, m/s² (default: the design's; 0 = off).
    #[arg(long, allow_hyphen_values = true)]
    pub gravity: Option<f64>,
    /// Alternative lobe pattern of the design file.
    #[arg(long)]
    pub pattern: Option<String>,
    /// Own mass of each end fitting, kg (default: the design's `[fittings] mass_kg`, else 0).
    #[arg(long, allow_hyphen_values = true)]
    pub fitting_mass: Option<f64>,
}

/// `v` if finite (and ≥ 0 when `nonneg`), else an input error naming the flag.
pub fn finite(name: &str, v: f64, nonneg: bool) -> anyhow::Result<f64> {
    if !v.is_finite() || (nonneg && v < 0.0) {
        return Err(error::input(format!(
            "{name} {}: give a finite number{}",
            message_number(v),
            if nonneg { " >= 0" } else { "" }
        )));
    }
    Ok(v)
}

impl DesignLoadArgs {
    /// The design (with the alternative pattern, if any) and the resolution; bad input names the
    /// file, field or flag.
    pub fn design(&self) -> anyhow::Result<(Design, Resolution)> {
        let mut d = Design::load(&self.file).map_err(|e| error::input(e.to_string()))?;
        if let Some(p) = &self.pattern {
            d = d
                .with_alternative(p)
                .map_err(|e| error::input(e.to_string()))?;
        }
        let res: Resolution = self
            .resolution
            .parse()
            .map_err(|e: MeshError| error::input(format!("--resolution: {e}")))?;
        if let Some(m) = self.fitting_mass {
            d.fittings.mass_kg = finite("--fitting-mass", m, true)?;
        }
        Ok((d, res))
    }

    /// Overrides `(Δp_D, b, g)` with the flags given.
    pub fn apply_load(
        &self,
        dp_bottom: &mut f64,
        gradient: &mut f64,
        gravity: &mut f64,
    ) -> anyhow::Result<()> {
        if let Some(v) = self.dp_bottom {
            *dp_bottom = finite("--dp-bottom", v, false)?;
        }
        if let Some(v) = self.gradient {
            *gradient = finite("--gradient", v, true)?;
        }
        if let Some(v) = self.gravity {
            *gravity = finite("--gravity", v, true)?;
        }
        // Both commands start with the symmetric inflation, whose uniform first step needs a
        // positive Δp_D (`procedure::inflate::check_dp_bottom`); said here with the flag's name,
        // as bad input (exit 2).
        if cleft_core::procedure::inflate::check_dp_bottom(*dp_bottom).is_err() {
            let source = if self.dp_bottom.is_some() {
                "--dp-bottom".to_string()
            } else {
                format!("{}: test_load.dp_bottom_pa", self.file.display())
            };
            return Err(error::input(format!(
                "{source} = {dp_bottom} Pa: give a positive Δp_D; the symmetric inflation ramps a \
                 uniform Δp_D on first, and a uniform suction collapses the hull through itself. \
                 For a state below zero start from an inflated one: cleft-test --raise-to {dp_bottom}"
            )));
        }
        Ok(())
    }
}
