//! `cleft inflate FILE`: the symmetric inflation of PROCEDURES.md §2 (uniform Δp_D, then the
//! gradient and gravity, then optional constant-load holds) on the half-lobe sector (default,
//! replicated to the full hull) or on the full hull.
//!
//! With `--out DIR`: `inflate.mcap` + `inflate_*.vtu`/`inflate.pvd` record the solved model
//! (the sector or the hull) through the relaxation; for a sector run `hull.mcap` and
//! `hull_0000.vtu` hold the replicated full hull at the end (with stresses and tendon forces).

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use cleft_core::CoreError;
use cleft_core::measure::strain_energy;
use cleft_core::observer::{Frame, Observer, Observers};
use cleft_core::procedure::inflate::{InflateConfig, Symmetry, inflate, prepare};
use cleft_core::record_observer::{RecordObserver, RecordOptions};

use crate::cmd::cleft_test::OnOff;
use crate::cmd::design_load::DesignLoadArgs;
use crate::cmd::relaxation::RelaxationArg;
use crate::progress::Progress;
use crate::stdout::outln;

/// Which part of the hull to solve.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum SymmetryArg {
    /// Half a lobe between two mirror planes, replicated (hundreds of times cheaper).
    Sector,
    /// Every lobe.
    Hull,
}

/// Arguments of `cleft inflate`.
#[derive(Args, Debug)]
pub struct InflateArgs {
    /// Design, resolution and load.
    #[command(flatten)]
    pub design: DesignLoadArgs,
    /// Sector (default) or full hull.
    #[arg(long, value_enum, default_value = "sector")]
    pub symmetry: SymmetryArg,
    /// Constant-load restarts after the gradient step (proves convergence).
    #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
    pub hold: usize,
    /// Relaxation algorithm of every step.
    #[arg(long, value_enum, default_value = "kinetic-damping")]
    pub relaxation: RelaxationArg,
    /// Self-contact of the film (off by default: the symmetric inflation folds nothing; on
    /// checks that and what it costs).
    #[arg(long, value_enum, default_value = "off")]
    pub contact: OnOff,
    /// Output folder (MCAP, VTU). Nothing is written without it.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print a JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(a: InflateArgs) -> anyhow::Result<()> {
    let (d, res) = a.design.design()?;
    let symmetry = match a.symmetry {
        SymmetryArg::Sector => Symmetry::HalfLobeSector,
        SymmetryArg::Hull => Symmetry::FullHull,
    };
    let mut cfg = InflateConfig::for_design(&d, res, symmetry);
    a.design
        .apply_load(&mut cfg.dp_bottom, &mut cfg.gradient, &mut cfg.gravity)?;
    cfg.hold_steps = a.hold;
    cfg.relax.algorithm = a.relaxation.algorithm();
    cfg.contact = a.contact == OnOff::On;
    super::create_out_dir(a.out.as_deref())?;

    let mut progress = Progress::new(a.json);
    let mut recorder = match &a.out {
        Some(dir) => {
            let (b, _, _) = prepare(&d, &cfg)?;
            Some(RecordObserver::create(
                dir,
                "inflate",
                &b.model,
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
        inflate(&d, &cfg, &mut Observers(list))
    };
    progress.finish();
    let inf = match result {
        Ok(v) => v,
        Err(e) => {
            let interrupted = matches!(e, CoreError::Interrupted { .. });
            if let Some(rec) = recorder {
                let _ = rec.finish(false, if interrupted { "interrupted" } else { "failed" });
            }
            return Err(e.into());
        }
    };
    let s = &inf.summary;
    // the whole hull at the end: replicated for a sector, evaluated once as a hull model
    let (hull, hull_sim) = inf.hull_state(&d, cfg.options)?;
    let hull_energy = strain_energy(&hull, &hull_sim);
    if let Some(mut rec) = recorder {
        rec.summary("volume_m3", &s.shape.volume_m3.to_string());
        rec.summary("strain_energy_J", &s.strain.total_j.to_string());
        rec.summary("converged", &s.converged.to_string());
        rec.finish(s.converged, if s.converged { "" } else { "not converged" })?;
        if symmetry == Symmetry::HalfLobeSector
            && let Some(dir) = &a.out
        {
            let mut hrec =
                RecordObserver::create(dir, "hull", &hull.model, RecordOptions::default())?;
            let e = hull_sim.energies;
            hrec.on_frame(&Frame {
                step_index: 0,
                step_name: "replicated hull",
                iteration: 0,
                time: hull_sim.state.time,
                progress: 1.0,
                model: &hull.model,
                state: &hull_sim.state,
                fields: &hull_sim.fields,
                energies: &e,
                residual: None,
                contact_force: None,
            });
            hrec.finish(true, "")?;
        }
    }
    if a.json {
        // the same summary as the Python `cleft.inflate(...).summary` (core `summary_json`)
        let j = inf.summary_json(&cfg, &hull_energy);
        outln!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        outln!(
            "{} inflated ({:?}, {}x{}, {} film triangles of the hull, {} solved), {:.2} s",
            s.design,
            symmetry,
            res.divisions,
            res.half_lobe_triangles,
            s.n_triangles,
            s.n_triangles_solved,
            s.wall_s
        );
        outln!("  volume              {:.2} m^3", s.shape.volume_m3);
        outln!(
            "  strain energy       {:.3} J (film {:.3}, tendons {:.3})",
            s.strain.total_j,
            s.strain.film_j,
            s.strain.tendon_j
        );
        outln!(
            "  height              {:.3} m (fitting to fitting)",
            s.shape.height_m
        );
        outln!("  largest radius      {:.3} m", s.shape.max_radius_m);
        outln!("  tendon force, eq.   {:.2} N", s.equator_tendon_force_n);
        outln!(
            "  intersections       {} (film triangle pairs of the hull; contact {})",
            s.intersections,
            if s.contact { "on" } else { "off" }
        );
        for st in &s.steps {
            outln!(
                "  step {:<22} {:>8} iterations, residual {:.2e}, V = {:.2} m^3",
                st.name,
                st.iterations,
                st.residual.unwrap_or(f64::NAN),
                st.volume_m3
            );
        }
    }
    if !s.converged {
        anyhow::bail!("the inflation did not converge (see the steps above)");
    }
    Ok(())
}
