//! `cleft materials ...`: evaluate a material law at one state (for checking and for tables).

use crate::error;
use crate::stdout::outln;
use clap::Subcommand;
use cleft_core::materials::{Sf420Report, sf420_pseudoelastic};

#[derive(Subcommand, Debug)]
pub enum MaterialsCommand {
    /// StratoFilm 420 pseudoelastic state at a constant stress (PHYSICS.md §4.5): σ_eff, σ0, a_T,
    /// a_σ, g2, ψ, ΔD, D11, E11p, E22p and the stiffness matrix, in MPa and seconds.
    Sf420 {
        /// Film temperature, K (> 0).
        #[arg(long, allow_hyphen_values = true)]
        temperature: f64,
        /// Constant stress S11,S22,T12 in MPa (machine direction first), e.g. 4.5,5.0,0.
        #[arg(long, allow_hyphen_values = true)]
        stress: String,
        /// Time under that stress, s (≥ 0).
        #[arg(long, allow_hyphen_values = true)]
        time: f64,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
    },
}

pub fn run(c: MaterialsCommand) -> anyhow::Result<()> {
    match c {
        MaterialsCommand::Sf420 {
            temperature,
            stress,
            time,
            json,
        } => {
            if !(temperature.is_finite() && temperature > 0.0) {
                return Err(error::input(format!(
                    "--temperature: {temperature} is not a temperature in K (must be > 0)"
                )));
            }
            if !(time.is_finite() && time >= 0.0) {
                return Err(error::input(format!(
                    "--time: {time} is not a time in s (must be ≥ 0)"
                )));
            }
            let s = parse_stress(&stress)?;
            let r = sf420_pseudoelastic(temperature, s, time);
            if json {
                outln!("{}", serde_json::to_string_pretty(&report_json(&r))?);
            } else {
                print_table(temperature, &s, time, &r);
            }
            Ok(())
        }
    }
}

/// `S11,S22,T12` → three finite numbers, or an input error naming the flag.
fn parse_stress(text: &str) -> anyhow::Result<[f64; 3]> {
    let bad = |why: &str| {
        error::input(format!(
            "--stress: {why} in '{text}'; expected three comma-separated numbers S11,S22,T12 in MPa, e.g. --stress 4.5,5.0,0"
        ))
    };
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(bad(&format!("found {} values", parts.len())));
    }
    let mut s = [0.0; 3];
    for (k, (p, name)) in parts.iter().zip(["S11", "S22", "T12"]).enumerate() {
        s[k] = p
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(&format!("{name} = '{p}' is not a finite number")))?;
    }
    Ok(s)
}

/// The JSON object of `--json` (keys named in issue 2).
fn report_json(r: &Sf420Report) -> serde_json::Value {
    serde_json::json!({
        "sigma_eff_MPa": r.sigma_eff,
        "sigma0_MPa": r.sigma0,
        "a_T": r.a_t,
        "a_sigma": r.a_sigma,
        "g2": r.g2,
        "psi_s": r.psi,
        "delta_D_per_MPa": r.delta_d,
        "D11_per_MPa": r.d11,
        "E11p_MPa": r.e11p_mpa,
        "E22p_MPa": r.e22p_mpa,
        "S22": r.s22,
        "stiffness_MPa": r.stiffness_mpa,
    })
}

fn print_table(temperature: f64, s: &[f64; 3], time: f64, r: &Sf420Report) {
    outln!("StratoFilm 420, pseudoelastic, constant stress (PHYSICS.md §4.5)");
    outln!(
        "  T = {temperature} K, σ = ({}, {}, {}) MPa, t = {time} s",
        s[0],
        s[1],
        s[2]
    );
    let rows: [(&str, f64, &str); 11] = [
        ("σ_eff", r.sigma_eff, "MPa"),
        ("σ0(T)", r.sigma0, "MPa"),
        ("a_T", r.a_t, ""),
        ("a_σ", r.a_sigma, ""),
        ("g2", r.g2, ""),
        ("ψ = t/(a_T·a_σ)", r.psi, "s"),
        ("ΔD(ψ)", r.delta_d, "1/MPa"),
        ("D11 = D0 + g2·ΔD", r.d11, "1/MPa"),
        ("E11p = 1/D11", r.e11p_mpa, "MPa"),
        ("E22p = 1/(S22·D11)", r.e22p_mpa, "MPa"),
        ("S22(T)", r.s22, ""),
    ];
    for (name, v, unit) in rows {
        if v != 0.0 && v.abs() < 0.1 {
            outln!("  {name:<20} {v:>14.6e} {unit}");
        } else {
            outln!("  {name:<20} {v:>14.6} {unit}");
        }
    }
    outln!("  stiffness [D]⁻¹, MPa:");
    for row in &r.stiffness_mpa {
        outln!("    {:>12.4} {:>12.4} {:>12.4}", row[0], row[1], row[2]);
    }
}
