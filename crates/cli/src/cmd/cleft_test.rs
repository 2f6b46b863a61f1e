//! `cleft cleft-test FILE`: the constraint-shift clefting test of PROCEDURES.md §3 — will this
//! design stay clefted (CF6 > 0.8) or deploy?
//!
//! With `--out DIR`: `cleft-test.mcap` (the whole test on the full hull: seeding, release and the
//! follow-up, playable in Foxglove), `cleft-test_*.vtu` + `cleft-test.pvd`, `symmetric.vtu` and
//! `cleft.vtu` style end states in the same series, `summary.json`, and PNG figures (θ–z maps of
//! meridional and hoop stress and of Δr, tendon forces, energy history).

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use cleft_core::CoreError;
use cleft_core::cleft_test::figures::write_figures;
use cleft_core::cleft_test::{
    CleftMethod, CleftTestConfig, MCAP_SUMMARY_KEYS, TopFitting, cleft_from_symmetric,
    symmetric_start,
};
use cleft_core::geometry::Design;
use cleft_core::observer::{Observer, Observers};
use cleft_core::procedure::inflate::Symmetry;
use cleft_core::record::{Field, Topology, VtuSeries};
use cleft_core::record_observer::{RecordObserver, RecordOptions};

use crate::cmd::design_load::{DesignLoadArgs, finite};
use crate::cmd::relaxation::RelaxationArg;
use crate::error;
use crate::progress::Progress;
use crate::stdout::outln;

/// Solution method of the test's steps.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// Quasi-static relaxation (default).
    QuasiStatic,
    /// Explicit dynamics with bulk viscosity, 30 s of analysis time per step (slow: at 12x2
    /// about half a second of a step per wall minute, so an hour for the seed).
    Explicit,
}

/// A switch.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum OnOff {
    /// On.
    On,
    /// Off.
    Off,
}

/// Where the symmetric start is solved.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum StartArg {
    /// Half-lobe sector, replicated (default).
    Sector,
    /// Full hull.
    Hull,
}

/// How the top fitting is held during the test.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum TopFittingArg {
    /// Translations fixed (default): the hull tilts about the line from F to the top fitting.
    Held,
    /// Free to move vertically (horizontal translations fixed), as in the symmetric inflation.
    FreeVertical,
}

/// `--contact-rule`.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum ContactRuleArg {
    /// One pair per owned feature.
    Ownership,
    /// Euler-characteristic weights over faces, edges and nodes.
    InclusionExclusion,
}

impl ContactRuleArg {
    /// The contact crate's rule.
    pub fn rule(self) -> cleft_core::contact::VertexRule {
        match self {
            ContactRuleArg::Ownership => cleft_core::contact::VertexRule::Ownership,
            ContactRuleArg::InclusionExclusion => {
                cleft_core::contact::VertexRule::InclusionExclusion
            }
        }
    }
}

/// Arguments of `cleft cleft-test`.
#[derive(Args, Debug)]
pub struct CleftTestArgs {
    /// Design, resolution and load.
    #[command(flatten)]
    pub design: DesignLoadArgs,
    /// Solution method of the clefting steps.
    #[arg(long, value_enum, default_value = "quasi-static")]
    pub method: MethodArg,
    /// Relaxation algorithm of every quasi-static step (the symmetric start, and the clefting
    /// steps with the quasi-static method).
    #[arg(long, value_enum, default_value = "kinetic-damping")]
    pub relaxation: RelaxationArg,
    /// Where the symmetric start is solved.
    #[arg(long, value_enum, default_value = "sector")]
    pub start: StartArg,
    /// Self-contact of the film in the clefting steps (off: the hull may pass through itself).
    #[arg(long, value_enum, default_value = "on")]
    pub contact: OnOff,
    /// How the top fitting is held while the cleft is seeded and released.
    #[arg(long, value_enum, default_value = "held")]
    pub top_fitting: TopFittingArg,
    /// Follow-up: after the test, raise Δp_D to this value (Pa) and relax again.
    #[arg(long, allow_hyphen_values = true)]
    pub raise_to: Option<f64>,
    /// How a contact vertex's pairs with the film near it are combined: one pair per owned
    /// feature (default), or every face, edge and node within the gap with
    /// inclusion–exclusion weights (continuous at concave creases).
    #[arg(long, value_enum, default_value = "ownership")]
    pub contact_rule: ContactRuleArg,
    /// Iteration cap of every quasi-static step, per load increment (default 500 000);
    /// a step that reaches it is reported as not converged.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub max_iterations: Option<u64>,
    /// Iteration cap of the seeding step alone (default: the 500 000 of every quasi-static
    /// step).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub seed_max_iterations: Option<u64>,
    /// Go on with the release from the shape the seeding step reached when it misses its
    /// tolerance (the summary keeps `converged: false` and `seed_converged: false`;
    /// `release_converged` tells how the release went). Without it the test stops there.
    #[arg(long)]
    pub continue_unconverged_seed: bool,
    /// Kinetic damping in the release and follow-up steps: every N iterations, correct the
    /// state along the six rigid motions of the free film when they carry most of the motion
    /// (0: never; docs/PERFORMANCE.md "The release's twist").
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub rigid_mode_interval: u64,
    /// Output folder (MCAP, VTU, PNG figures, summary.json). Nothing is written without it.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The test configuration from the arguments (shared by the CLI and its tests).
pub fn config(a: &CleftTestArgs) -> anyhow::Result<(Design, CleftTestConfig)> {
    let (d, res) = a.design.design()?;
    let mut cfg = CleftTestConfig::for_design(&d, res);
    a.design
        .apply_load(&mut cfg.dp_bottom, &mut cfg.gradient, &mut cfg.gravity)?;
    if let Some(v) = a.raise_to {
        cfg.raise_dp_bottom = Some(finite("--raise-to", v, false)?);
    }
    cfg.method = match a.method {
        MethodArg::QuasiStatic => CleftMethod::QuasiStatic,
        MethodArg::Explicit => CleftMethod::Explicit,
    };
    cfg.relax.algorithm = a.relaxation.algorithm();
    for (flag, cap) in [
        ("--max-iterations", a.max_iterations),
        ("--seed-max-iterations", a.seed_max_iterations),
    ] {
        if cap == Some(0) {
            return Err(error::input(format!(
                "{flag}: 0 is not an iteration cap; give at least 1"
            )));
        }
    }
    if let Some(n) = a.max_iterations {
        cfg.relax.max_iterations = n;
    }
    cfg.seed_max_iterations = a.seed_max_iterations;
    cfg.continue_unconverged_seed = a.continue_unconverged_seed;
    cfg.rigid_mode_interval = a.rigid_mode_interval;
    cfg.contact_vertex_rule = a.contact_rule.rule();
    cfg.contact = a.contact == OnOff::On;
    cfg.top_fitting = match a.top_fitting {
        TopFittingArg::Held => TopFitting::Held,
        TopFittingArg::FreeVertical => TopFitting::FreeVertical,
    };
    cfg.symmetry = match a.start {
        StartArg::Sector => Symmetry::HalfLobeSector,
        StartArg::Hull => Symmetry::FullHull,
    };
    Ok((d, cfg))
}

/// Runs the command.
pub fn run(a: CleftTestArgs) -> anyhow::Result<()> {
    let (d, cfg) = config(&a)?;
    super::create_out_dir(a.out.as_deref())?;
    let mut progress = Progress::new(a.json);
    let start = match symmetric_start(&d, &cfg, &mut progress) {
        Ok(s) => s,
        Err(e) => {
            progress.finish();
            return Err(e.into());
        }
    };
    let mut recorder = match &a.out {
        Some(dir) => {
            // VTU frames are ~1 kB per triangle each: keep one in ten (the MCAP keeps them all).
            let opts = RecordOptions {
                vtu_every: 10,
                ..RecordOptions::default()
            };
            Some(RecordObserver::create(
                dir,
                "cleft-test",
                &start.balloon.model,
                opts,
            )?)
        }
        None => None,
    };
    let result = {
        let mut list: Vec<&mut dyn Observer> = vec![&mut progress];
        if let Some(r) = recorder.as_mut() {
            list.push(r);
        }
        cleft_from_symmetric(&d, &cfg, start, &mut Observers(list))
    };
    progress.finish();
    let mut test = match result {
        Ok(t) => t,
        Err(e) => {
            let interrupted = matches!(e, CoreError::Interrupted { .. });
            if let Some(rec) = recorder {
                let _ = rec.finish(false, if interrupted { "interrupted" } else { "failed" });
            }
            return Err(e.into());
        }
    };
    let sym_wall: f64 = test
        .summary
        .steps
        .iter()
        .filter(|s| s.name.starts_with("symmetric"))
        .map(|s| s.wall_s)
        .sum();
    test.summary.wall_s += sym_wall;
    let s = &test.summary;
    let json = serde_json::to_value(s)?;
    if let Some(mut rec) = recorder {
        for key in MCAP_SUMMARY_KEYS {
            rec.summary(key, &json[key].to_string());
        }
        rec.finish(s.converged, if s.converged { "" } else { "not converged" })?;
    }
    if let Some(dir) = &a.out {
        write_figures(&test, dir)?;
        write_end_states(&test, dir)?;
        let tmp = dir.join("summary.json.partial");
        std::fs::write(&tmp, serde_json::to_string_pretty(&json)?)?;
        std::fs::rename(&tmp, dir.join("summary.json"))?;
    }
    if a.json {
        outln!("{}", serde_json::to_string_pretty(&json)?);
    } else {
        outln!(
            "{}: clefting test on {} film triangles, {:.1} s",
            s.design,
            s.n_triangles,
            s.wall_s
        );
        outln!("  V_sym               {:.3} m^3", s.v_sym_m3);
        outln!("  V_cleft             {:.3} m^3", s.v_cleft_m3);
        outln!(
            "  CF6                 {:.4}  -> {}",
            s.cf6,
            if s.clefted {
                "CLEFTED (CF6 > 0.8)"
            } else {
                "deploys (CF6 <= 0.8)"
            }
        );
        outln!("  lobes ingested      {:.2}", s.lobes_ingested);
        outln!(
            "  at the end of the seed: lobes ingested {:.2}, intersecting pairs {}",
            s.seed_lobes_ingested,
            s.seed_intersections
        );
        outln!("  delta strain energy {:.3} J", s.delta_strain_energy_j);
        outln!(
            "  delta gas potential {:.3} J (mean pressure {:.3} Pa)",
            s.delta_gas_potential_j,
            s.mean_pressure_pa
        );
        outln!("  bottom fitting moved {:.4} m", s.bottom_fitting_shift_m);
        outln!(
            "  tendon force away from the cleft {:.2} N",
            s.tendon_force_away_n
        );
        outln!("  intersections       {}", s.intersections);
        // Where the clefting steps' time went (issue 5 compares the two stages).
        let clefting = s
            .steps
            .iter()
            .filter(|st| !st.name.starts_with("symmetric"));
        let (elem, cont, broad) = clefting.fold((0.0, 0.0, 0.0), |(e, c, b), st| {
            let (sc, sb) = st.contact.map_or((0.0, 0.0), |r| (r.time_s, r.broad_s));
            (e + st.element_force_s, c + sc, b + sb)
        });
        outln!(
            "  clefting steps: element forces {elem:.1} s, contact {cont:.1} s (broad phase {broad:.1} s)"
        );
        if !s.seed_converged && s.steps.iter().any(|st| st.name.starts_with("release")) {
            outln!(
                "  the seeding step did not converge; the release went on from its shape \
                 (--continue-unconverged-seed): release {}",
                if s.release_converged {
                    "converged and settled"
                } else {
                    "did not converge"
                }
            );
        }
        if let (Some(v), Some(p)) = (s.raised_v_m3, s.raised_dp_bottom_pa) {
            outln!(
                "  raised to {p} Pa: V = {v:.3} m^3, lobes ingested {:.2}",
                s.raised_lobes_ingested.unwrap_or(0.0)
            );
        }
        for st in &s.steps {
            outln!(
                "  step {:<32} {:>8} iterations, residual {:.2e}, V = {:.3} m^3, {:.1} s",
                st.name,
                st.iterations,
                st.residual.unwrap_or(f64::NAN),
                st.volume_m3,
                st.wall_s
            );
        }
    }
    if !s.converged {
        anyhow::bail!("the clefting test did not converge (see the steps above)");
    }
    Ok(())
}

/// `end-states.pvd` with two frames — the symmetric state (time 0) and the end of the test
/// (time 1) — carrying the true meridional and hoop stress and the film strain energy density
/// per triangle, so both end states open in ParaView whatever the recording's frame thinning
/// kept (the difference of the two densities shows where a cleft costs strain energy).
fn write_end_states(
    test: &cleft_core::cleft_test::CleftTest,
    dir: &std::path::Path,
) -> anyhow::Result<()> {
    let mesh = &test.balloon.mesh;
    let topo = Topology {
        n_nodes: mesh.n_nodes(),
        triangles: &mesh.triangles,
        bars: &mesh.bars,
    };
    let mut series = VtuSeries::create(dir, "end-states", topo)?;
    let f = &test.fields;
    for (k, (x, stress, density)) in [
        (&f.x_sym, &f.stress_sym, &f.energy_density_sym),
        (&f.x_cleft, &f.stress_cleft, &f.energy_density_cleft),
    ]
    .into_iter()
    .enumerate()
    {
        let merid: Vec<f64> = stress.iter().map(|s| s[0]).collect();
        let hoop: Vec<f64> = stress.iter().map(|s| s[1]).collect();
        let film = [
            Field::scalar("sigma_meridional_Pa", &merid),
            Field::scalar("sigma_hoop_Pa", &hoop),
            Field::scalar("strain_energy_density_J_m2", density),
        ];
        series.write_frame(k as f64, k as u64, x, &[], &film, &[])?;
    }
    series.finish()?;
    Ok(())
}

#[cfg(test)]
mod contact_rule_tests {
    use super::ContactRuleArg;
    use clap::ValueEnum;

    #[test]
    fn flag_values_are_the_contact_crate_names() {
        for a in ContactRuleArg::value_variants() {
            let flag = a.to_possible_value().unwrap();
            assert_eq!(flag.get_name(), a.rule().name());
        }
        assert_eq!(
            ContactRuleArg::value_variants().len(),
            cleft_core::contact::VertexRule::ALL.len()
        );
    }
}
