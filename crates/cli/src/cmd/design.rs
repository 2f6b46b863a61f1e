//! `cleft design FILE [--pattern NAME] [--json]`: closed-form geometry and clefting criteria of a
//! design file (PHYSICS.md §2, §10), plus the volume of the unstrained lobed hull.

use crate::error;
use crate::stdout::outln;
use clap::Args;
use cleft_core::geometry::{Design, Resolution, build_hull};

/// Arguments of `cleft design`.
#[derive(Args, Debug)]
pub struct DesignArgs {
    /// Design file (TOML, e.g. data/designs/nasa-b1.toml).
    pub file: std::path::PathBuf,
    /// Use the file's named alternative lobe pattern instead of its default.
    #[arg(long)]
    pub pattern: Option<String>,
    /// Print a JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Unstrained lobed-hull volume: meshes 68×4 and 136×8 (both resolutions halved, error ∝ h²),
/// Richardson-extrapolated `V(136×8) + (V(136×8) − V(68×4))/3`. For nasa-b1 (CA 98.1°) this gives
/// 6877.4 m³ against REFERENCE.md's fine-mesh 6876.9 m³.
fn lobed_volume(d: &Design) -> f64 {
    let v = |m, q| build_hull(d, Resolution::new(m, q).expect("valid resolution")).initial_volume();
    let (a, b) = (v(68, 4), v(136, 8));
    b + (b - a) / 3.0
}

/// Runs the command.
pub fn run(a: DesignArgs) -> anyhow::Result<()> {
    let mut d = Design::load(&a.file).map_err(|e| error::input(e.to_string()))?;
    if let Some(p) = &a.pattern {
        d = d
            .with_alternative(p)
            .map_err(|e| error::input(e.to_string()))?;
    }
    let s = d.summary();
    let v_lobed = lobed_volume(&d);
    if a.json {
        let j = serde_json::json!({
            "name": s.name,
            "pattern": s.pattern,
            "pattern_name": s.pattern_name,
            "lobes": s.lobes,
            "S0_m": s.s0_m,
            "R_tendon_m": s.r_tendon_m,
            "D_max_m": s.d_max_m,
            "height_m": s.height_m,
            "volume_taylor_m3": s.volume_taylor_m3,
            "volume_lobed_m3": v_lobed,
            "bulge_angle_eq_deg": s.bulge_angle_eq_deg,
            "bulge_radius_eq_m": s.bulge_radius_eq_m,
            "gore_width_eq_m": s.gore_width_eq_m,
            "chord_eq_m": s.chord_eq_m,
            "calladine": s.calladine,
            "farley_cf": s.farley_cf,
            "farley_sigma_f": s.farley_sigma_f,
            "farley_cf5": s.farley_cf5,
            "s_fitting_m": s.s_fitting_m,
            "film_weight_N_m2": s.film_weight_n_m2,
        });
        outln!("{}", serde_json::to_string_pretty(&j)?);
        return Ok(());
    }
    use cleft_core::geometry::criteria::{CALLADINE_LIMIT, CF5_LIMIT, FARLEY_CF_LIMIT};
    outln!(
        "{} ({} lobes, pattern {} [{}])",
        s.name,
        s.lobes,
        s.pattern,
        s.pattern_name
    );
    let rows: [(&str, f64, &str); 12] = [
        ("S0 (tendon length)", s.s0_m, "m"),
        ("R (tendon, equator)", s.r_tendon_m, "m"),
        ("D_max (crowns)", s.d_max_m, "m"),
        ("height (Taylor)", s.height_m, "m"),
        ("volume (Taylor)", s.volume_taylor_m3, "m^3"),
        ("volume (lobed, unstrained)", v_lobed, "m^3"),
        ("bulge angle, equator", s.bulge_angle_eq_deg, "deg"),
        ("bulge radius, equator", s.bulge_radius_eq_m, "m"),
        ("gore width, equator", s.gore_width_eq_m, "m"),
        ("chord, equator", s.chord_eq_m, "m"),
        ("fitting rim at s", s.s_fitting_m, "m"),
        ("film weight rho g t", s.film_weight_n_m2, "N/m^2"),
    ];
    for (name, v, unit) in rows {
        outln!("  {name:<28} {v:>12.4} {unit}");
    }
    let verdict = |b: bool, yes: &str, no: &str| if b { yes.to_string() } else { no.to_string() };
    outln!(
        "  {:<28} {:>12.3}   ({} {CALLADINE_LIMIT})",
        "Calladine n a^2.5",
        s.calladine,
        verdict(s.calladine > CALLADINE_LIMIT, "may cleft: >", "stable: <=")
    );
    outln!(
        "  {:<28} {:>12.3}   ({} {FARLEY_CF_LIMIT})",
        "Farley CF",
        s.farley_cf,
        verdict(
            s.farley_cf >= FARLEY_CF_LIMIT,
            "deploys: >=",
            "may cleft: <"
        )
    );
    outln!("  {:<28} {:>12.5}", "Farley Sigma_F", s.farley_sigma_f);
    outln!(
        "  {:<28} {:>12.3}   ({} {CF5_LIMIT})",
        "CF5 = CF/Sigma_F",
        s.farley_cf5,
        verdict(s.farley_cf5 > CF5_LIMIT, "safe: >", "may cleft: <=")
    );
    Ok(())
}
