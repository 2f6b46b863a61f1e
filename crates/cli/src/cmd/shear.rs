//! `cleft shear`: the membrane shear benchmark (PROCEDURES.md §1) — isotropic (Wong–Pellegrino)
//! or SF420 (tests a–d of `data/sf420_shear_tests.csv`), explicit or quasi-static.
//!
//! The output folder gets `shear.mcap`, the VTU series `shear_*.vtu` + `shear.pvd`, and
//! `force_history.csv` (time, displacement, shear force, strain and kinetic energy).

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use cleft_core::CoreError;
use cleft_core::materials::sf420::Superposition;
use cleft_core::observer::{Observer, Observers};
use cleft_core::procedure::shear::{
    ShearConfig, ShearMethod, read_sf420_tests, run_shear, wong_pellegrino,
};
use cleft_core::record_observer::{RecordObserver, RecordOptions};
use cleft_core::summary::ShearCase;

use crate::error;
use crate::progress::Progress;
use crate::stdout::outln;

/// Film material of the shear test.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Material {
    /// Wong–Pellegrino isotropic film.
    Isotropic,
    /// StratoFilm 420, pseudoelastic.
    Sf420,
}

/// Solution method.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// Explicit dynamics (mass-scaled, see docs).
    Explicit,
    /// Quasi-static relaxation.
    QuasiStatic,
}

/// How the pseudoelastic increments of an SF420 test combine (PHYSICS.md §4.5).
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum SuperpositionArg {
    /// Each increment wrinkled on its own strain increment, with `g2`, `a_σ` from its own
    /// stress, the stresses summed: the reference work's "each increment in a separate
    /// analysis" (the definition behind the REFERENCE.md forces of test b).
    Separate,
    /// One `g2`, `a_σ` per element from the current total stress and the wrinkling correction
    /// on the superposed stress (PHYSICS.md §4.5 as written; converges to the Schapery integral
    /// as the increments get finer).
    Coupled,
}

/// Arguments of `cleft shear`.
#[derive(Args, Debug)]
pub struct ShearArgs {
    /// Film material.
    #[arg(long, value_enum, default_value = "isotropic")]
    pub material: Material,
    /// SF420 test (a, b, c or d of the tests file).
    #[arg(long, default_value = "b")]
    pub test: String,
    /// Pseudoelastic increments per loading ramp (SF420).
    #[arg(long, default_value_t = 2, allow_hyphen_values = true)]
    pub increments: usize,
    /// How the pseudoelastic increments combine (SF420; no effect for one increment or the
    /// isotropic film): `separate` (default) = each increment its own pseudoelastic analysis,
    /// stresses summed, as the reference work; `coupled` = one stress nonlinearity from the
    /// total stress, wrinkling on the superposed stress (PHYSICS.md §4.5).
    #[arg(long, value_enum, default_value = "separate")]
    pub superposition: SuperpositionArg,
    /// Solution method.
    #[arg(long, value_enum, default_value = "quasi-static")]
    pub method: MethodArg,
    /// Approximate number of triangles.
    #[arg(long, default_value_t = 2000, allow_hyphen_values = true)]
    pub triangles: usize,
    /// Output folder (MCAP, VTU, force history). Nothing is written without it.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// SF420 tests file.
    #[arg(long)]
    pub tests_file: Option<PathBuf>,
    /// Print a JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
}

fn default_tests_file() -> PathBuf {
    let cwd = PathBuf::from("data/sf420_shear_tests.csv");
    if cwd.exists() {
        cwd
    } else {
        PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../data/sf420_shear_tests.csv"
        ))
    }
}

/// Runs the command.
pub fn run(a: ShearArgs) -> anyhow::Result<()> {
    if a.triangles < 4 || a.triangles > 5_000_000 {
        return Err(error::input(format!(
            "--triangles {}: give a number between 4 and 5000000",
            a.triangles
        )));
    }
    if a.increments == 0 || a.increments > 3 {
        return Err(error::input(format!(
            "--increments {}: give 1, 2 or 3",
            a.increments
        )));
    }
    let method = match a.method {
        MethodArg::Explicit => ShearMethod::Explicit,
        MethodArg::QuasiStatic => ShearMethod::QuasiStatic,
    };
    let cfg = match a.material {
        Material::Isotropic => ShearConfig::isotropic(a.triangles, method),
        Material::Sf420 => {
            let path = a.tests_file.clone().unwrap_or_else(default_tests_file);
            let tests = read_sf420_tests(&path).map_err(|e| error::input(e.to_string()))?;
            let t = tests.iter().find(|t| t.test == a.test).ok_or_else(|| {
                error::input(format!(
                    "--test {}: {} has tests {}",
                    a.test,
                    path.display(),
                    tests
                        .iter()
                        .map(|t| t.test.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })?;
            let superposition = match a.superposition {
                SuperpositionArg::Separate => Superposition::Separate,
                SuperpositionArg::Coupled => Superposition::Coupled,
            };
            ShearConfig::sf420_with(t, a.increments, a.triangles, method, superposition)
        }
    };
    super::create_out_dir(a.out.as_deref())?;
    let mut progress = Progress::new(a.json);
    let mut recorder = match &a.out {
        Some(dir) => {
            let (model, _, _) = cleft_core::procedure::shear::rectangle_model(&cfg)
                .map_err(|e| error::input(e.to_string()))?;
            Some(RecordObserver::create(
                dir,
                "shear",
                &model,
                RecordOptions::default(),
            )?)
        }
        None => None,
    };
    let result = {
        let mut list: Vec<&mut dyn Observer> = vec![&mut progress];
        if let Some(r) = recorder.as_mut() {
            list.push(r);
        }
        run_shear(&cfg, &mut Observers(list))
    };
    progress.finish();
    let (sim, r) = match result {
        Ok(v) => v,
        Err(e) => {
            let interrupted = matches!(e, CoreError::Interrupted { .. });
            if let Some(rec) = recorder {
                let _ = rec.finish(false, if interrupted { "interrupted" } else { "failed" });
            }
            if interrupted {
                eprintln!("interrupted: files finalised, result incomplete");
            }
            return Err(e.into());
        }
    };
    if let Some(mut rec) = recorder {
        rec.summary("sigma1_mid_MPa", &format!("{}", r.sigma1_mid / 1e6));
        rec.summary("shear_force_N", &format!("{}", r.shear_force));
        rec.finish(true, "")?;
    }
    if let Some(dir) = &a.out {
        r.write_force_history(&dir.join("force_history.csv"))?;
    }
    let exact = if a.material == Material::Isotropic {
        Some(wong_pellegrino::sigma1_exact_pk2() / 1e6)
    } else {
        None
    };
    let _ = sim;
    if a.json {
        // the same summary as the Python `cleft.shear(...).summary` (core `ShearResult::summary`)
        let case = match a.material {
            Material::Isotropic => ShearCase::Isotropic,
            Material::Sf420 => ShearCase::Sf420 {
                test: &a.test,
                increments: a.increments,
            },
        };
        let mut j = r.summary(case, method);
        if a.material == Material::Sf420 {
            j["superposition"] = serde_json::json!(match a.superposition {
                SuperpositionArg::Separate => "separate",
                SuperpositionArg::Coupled => "coupled",
            });
        }
        outln!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        outln!(
            "shear ({:?}, {:?}), {} triangles, {:.2} s",
            a.material,
            a.method,
            r.n_triangles,
            r.wall_s
        );
        outln!(
            "  sigma1 mid-line     {:.4} MPa (PK2){}",
            r.sigma1_mid / 1e6,
            exact.map(|e| format!(", exact {e:.3}")).unwrap_or_default()
        );
        outln!("  sigma2 min          {:.3e} MPa", r.sigma2_min / 1e6);
        outln!(
            "  wrinkle angle mid   {:.2}°  (mean over wrinkled {:.2}°)",
            r.wrinkle_angle_mid_deg,
            r.wrinkle_angle_mean_deg
        );
        outln!("  strain energy       {:.3} mJ", r.strain_energy * 1e3);
        outln!(
            "  shear force         {:.4} N (end of ramp {:.4} N)",
            r.shear_force,
            r.shear_force_end_of_ramp
        );
        outln!(
            "  taut/wrinkled/slack {}/{}/{}",
            r.n_taut,
            r.n_wrinkled,
            r.n_slack
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Wrapper {
        #[command(flatten)]
        args: ShearArgs,
    }

    /// `--superposition` defaults to the reference's separate analyses and accepts `coupled`;
    /// anything else is a usage error.
    #[test]
    fn superposition_flag_parses() {
        let d = Wrapper::try_parse_from(["shear", "--material", "sf420"]).unwrap();
        assert_eq!(d.args.superposition, SuperpositionArg::Separate);
        let c =
            Wrapper::try_parse_from(["shear", "--material", "sf420", "--superposition", "coupled"])
                .unwrap();
        assert_eq!(c.args.superposition, SuperpositionArg::Coupled);
        assert!(Wrapper::try_parse_from(["shear", "--superposition", "both"]).is_err());
    }
}
