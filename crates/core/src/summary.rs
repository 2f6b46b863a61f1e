//! What a procedure reports: the JSON summary printed by the CLI's `--json` and returned as the
//! `summary` dict of the Python result — one function per procedure, used by both doors so the
//! two cannot drift apart — and the plain-text side files of the output folder.
//!
//! Units in the keys: stresses in MPa (`_MPa`), energies in mJ (`_mJ`), forces in N, angles in
//! degrees. Non-finite numbers become JSON `null` (serde_json's rule).

use std::io::Write;
use std::path::Path;

use serde_json::{Value, json};

use crate::error::{CoreError, Result};
use crate::measure::StrainEnergy;
use crate::procedure::inflate::{InflateConfig, Inflation, Symmetry};
use crate::procedure::shear::{ShearMethod, ShearResult, wong_pellegrino};

/// Which shear case was run (the names the user gave, for the summary).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShearCase<'a> {
    /// The Wong–Pellegrino isotropic sheet.
    Isotropic,
    /// SF420 test `test` with `increments` pseudoelastic increments per ramp.
    Sf420 {
        /// Test letter of `sf420_shear_tests.csv`.
        test: &'a str,
        /// Increments per loading ramp.
        increments: usize,
    },
}

impl ShearResult {
    /// The summary of `cleft shear --json`: `sigma1_mid_MPa` (solver measure, PK2),
    /// `stress_measure`, `sigma1_exact_MPa` (the exact tension-field PK2 value of REFERENCE.md for
    /// the isotropic case, `null` otherwise), `sigma2_min_MPa`, the wrinkle angles, the final
    /// `strain_energy_mJ` and `shear_force_N`, the element counts by state, the iterations per
    /// step, the explicit energy-balance error, `intersections` (crossing triangle pairs of the
    /// sheet at the end) and `wall_s`; for SF420 also
    /// `shear_force_end_of_ramp_N`, `test` and `increments`.
    pub fn summary(&self, case: ShearCase<'_>, method: ShearMethod) -> Value {
        let exact = match case {
            ShearCase::Isotropic => Some(wong_pellegrino::sigma1_exact_pk2() / 1e6),
            ShearCase::Sf420 { .. } => None,
        };
        let mut j = json!({
            "material": match case { ShearCase::Isotropic => "isotropic", ShearCase::Sf420 { .. } => "sf420" },
            "method": match method { ShearMethod::Explicit => "explicit", ShearMethod::QuasiStatic => "quasi-static" },
            "sigma1_mid_MPa": self.sigma1_mid / 1e6,
            "stress_measure": "PK2",
            "sigma1_exact_MPa": exact,
            "sigma2_min_MPa": self.sigma2_min / 1e6,
            "wrinkle_angle_mid_deg": self.wrinkle_angle_mid_deg,
            "wrinkle_angle_mean_deg": self.wrinkle_angle_mean_deg,
            "strain_energy_mJ": self.strain_energy * 1e3,
            "shear_force_N": self.shear_force,
            "n_triangles": self.n_triangles,
            "n_taut": self.n_taut,
            "n_wrinkled": self.n_wrinkled,
            "n_slack": self.n_slack,
            "iterations": self.iterations,
            "energy_balance_error": self.energy_balance_error,
            "intersections": self.intersections,
            "wall_s": self.wall_s,
        });
        if let ShearCase::Sf420 { test, increments } = case {
            j["shear_force_end_of_ramp_N"] = json!(self.shear_force_end_of_ramp);
            j["test"] = json!(test);
            j["increments"] = json!(increments);
        }
        j
    }

    /// Write the force history as CSV (`time_s,displacement_m,shear_force_N,strain_energy_J,
    /// kinetic_energy_J`, one row per frame; `force_history.csv` of the output folder).
    pub fn write_force_history(&self, path: &Path) -> Result<()> {
        let err = |e: std::io::Error| CoreError::Output(format!("{}: {e}", path.display()));
        let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(err)?);
        writeln!(
            f,
            "time_s,displacement_m,shear_force_N,strain_energy_J,kinetic_energy_J"
        )
        .map_err(err)?;
        for s in &self.history {
            writeln!(
                f,
                "{},{},{},{},{}",
                s.time, s.displacement, s.shear_force, s.strain_energy, s.kinetic_energy
            )
            .map_err(err)?;
        }
        f.flush().map_err(err)
    }
}

impl Inflation {
    /// The summary of `cleft inflate --json`: the case (`design`, `symmetry` "sector" | "hull",
    /// `resolution` "MxQ", the load `dp_bottom_Pa`, `gradient_Pa_m`, `gravity_m_s2`, the
    /// `relaxation` algorithm "kinetic-damping" | "fire" | "lbfgs"), the final shape (`volume_m3`,
    /// `height_m`, `extent_m`, `max_radius_m`), the strain energy (total, film, tendon, and
    /// `strain_energy_hull_check_J` of the full hull evaluated from the replicated positions —
    /// `hull_energy`, from [`Inflation::hull_state`]), `equator_tendon_force_N`,
    /// `cyclic_asymmetry_m`, the triangle counts, `contact` (on/off), `intersections` (film
    /// triangle pairs of the full hull at the end), `converged`, `iterations`, `wall_s` and the
    /// per-step table `steps`.
    pub fn summary_json(&self, cfg: &InflateConfig, hull_energy: &StrainEnergy) -> Value {
        let s = &self.summary;
        let res = cfg.resolution;
        json!({
            "design": s.design,
            "symmetry": match cfg.symmetry { Symmetry::HalfLobeSector => "sector", Symmetry::FullHull => "hull" },
            "resolution": format!("{}x{}", res.divisions, res.half_lobe_triangles),
            "dp_bottom_Pa": cfg.dp_bottom,
            "gradient_Pa_m": cfg.gradient,
            "gravity_m_s2": cfg.gravity,
            "relaxation": cfg.relax.algorithm.name(),
            "volume_m3": s.shape.volume_m3,
            "strain_energy_J": s.strain.total_j,
            "strain_energy_film_J": s.strain.film_j,
            "strain_energy_tendon_J": s.strain.tendon_j,
            "strain_energy_hull_check_J": hull_energy.total_j,
            "height_m": s.shape.height_m,
            "extent_m": s.shape.extent_m,
            "max_radius_m": s.shape.max_radius_m,
            "equator_tendon_force_N": s.equator_tendon_force_n,
            "cyclic_asymmetry_m": s.cyclic_asymmetry_m,
            "n_triangles": s.n_triangles,
            "n_triangles_solved": s.n_triangles_solved,
            "contact": s.contact,
            "intersections": s.intersections,
            "converged": s.converged,
            "iterations": s.iterations,
            "wall_s": s.wall_s,
            "steps": s.steps,
        })
    }
}
