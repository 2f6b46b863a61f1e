//! The constraint-shift clefting test (PROCEDURES.md §3).
//!
//! 0. **Symmetric state.** The symmetric inflation ([`crate::procedure::inflate`]) on the
//!    half-lobe sector, replicated to the full hull (or solved on the full hull), then relaxed once
//!    more as a full hull with the bottom fitting fixed and the top fitting free to move
//!    vertically, so that `V_sym` and the symmetric energies are those of the very model the test
//!    runs on.
//! 1. **Seed the cleft.** The top fitting is held in place (translations fixed, rotations free)
//!    for the rest of the test. The film is pinned at a point `F` of the lower hull at a radial distance
//!    of one third of the equatorial tendon radius from the axis, on the crown line of lobe 0: the
//!    node nearest to that point and its one-ring neighbours (the nodes sharing a triangle with
//!    it), so the reaction is spread over a small patch rather than one node. The bottom fitting is
//!    released (six free degrees of freedom), the pressure is switched off on the film triangles
//!    whose centroid lies below the height of `F` when the step starts and on the bottom disc
//!    (region Ω1, a fixed set of elements), `Δp(z)` stays on the rest (Ω2), and the hull relaxes
//!    to equilibrium: it tilts about `F` and a cleft forms.
//! 2. **Release.** The bottom fitting is fixed where it now is, `F` is released, `Δp(z)` acts on the
//!    whole hull again, and the hull relaxes. The relaxation is repeated from rest at constant load
//!    (sub-steps; the quasi-static analogue of the reference's sub-steps of decreasing damping)
//!    until the volume changes by less than [`CleftTestConfig::volume_tolerance`] between two
//!    sub-steps, at most [`CleftTestConfig::max_release_substeps`] times.
//!
//! Every step uses the same solver settings for every design (no per-design tuning):
//! [`RelaxSettings::default`] for the quasi-static method, [`ExplicitSettings::default`] with
//! [`CleftTestConfig::explicit_duration_s`] per step for the explicit one.
//!
//! Measures (PHYSICS.md §9): `V_sym`, `V_cleft`, `CF6 = (V_cleft/V_sym − 1)·100`, strain energies
//! and their change `Δε_M`, the gas potential change `Δε_P = −p̄·ΔV` with `p̄` the area-weighted
//! mean differential pressure over the clefted hull, `Δε = Δε_P + Δε_M`, the change of the total
//! potential (strain energy plus the potentials of the loads), lobes ingested from the jump of
//! `Δθ` on the equatorial ring, the bottom-fitting shift, the cylindrical fields `Δz, Δr, Δθ`
//! about the axis through the fitting centres, the force along every tendon, and the number of
//! intersecting film triangle pairs of the final mesh.

use std::time::Instant;

use serde::Serialize;

use crate::amplitude::Amplitude;
use crate::balloon::{Balloon, BalloonOptions};
use crate::cleft_test::measures::{
    CF6_CLEFTED, CylindricalFields, CylindricalFrame, cf6, cylindrical_displacements,
    lobes_ingested,
};
use crate::error::{CoreError, Result};
use crate::external::Gravity;
use crate::geometry::{Design, Resolution};
use crate::loads::HydrostaticPressure;
use crate::measure::{
    counted_once_volume, shape, strain_energy, strain_energy_density, stress_fields, tendon_forces,
    tendon_stations,
};
use crate::observer::Observer;
use crate::procedure::inflate::{InflateConfig, Symmetry, inflate};
use crate::procedure::step::{ExplicitSettings, RelaxSettings, Relaxation, Step};
use crate::rigid::{AxisMotion, BodyConstraint};
use crate::solver::{Simulation, StepReport};

/// Which solution method the test's steps use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum CleftMethod {
    /// Quasi-static relaxation (default: the question is one of equilibrium).
    QuasiStatic,
    /// Explicit dynamics with bulk viscosity over a fixed time per step.
    Explicit,
}

/// How the top fitting is held while the cleft is seeded and released (PROCEDURES.md §3 does
/// not say; PHYSICS.md §6: rotations free unless a procedure says otherwise).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TopFitting {
    /// Translations fixed where the symmetric state left it (default): with `F` pinned the hull
    /// can only tilt about the line from `F` to the top fitting, and the lift of the hull is
    /// shared between the top fitting and `F`.
    Held,
    /// As in the symmetric inflation: horizontal translations fixed, free to move vertically.
    /// The whole net vertical load of the hull (lift `b·V` minus weight, plus the pressure
    /// switched off on Ω1) then goes into the pinned patch at `F`.
    FreeVertical,
}

/// Settings of a clefting test. [`CleftTestConfig::for_design`] gives the defaults, which are the
/// same for every design.
#[derive(Clone, Debug)]
pub struct CleftTestConfig {
    /// Mesh resolution.
    pub resolution: Resolution,
    /// `Δp_D`, Pa.
    pub dp_bottom: f64,
    /// `b`, Pa/m.
    pub gradient: f64,
    /// Gravity, m/s².
    pub gravity: f64,
    /// Solution method of the test's steps (the symmetric inflation is always quasi-static).
    pub method: CleftMethod,
    /// Relaxation settings of every quasi-static step: the symmetric inflation and full-hull
    /// relaxation, and the clefting steps with [`CleftMethod::QuasiStatic`]. `relax.algorithm`
    /// is the CLI's `--relaxation`.
    pub relax: RelaxSettings,
    /// Explicit settings and the analysis time of each explicit step, s.
    pub explicit: ExplicitSettings,
    /// Analysis time of each explicit step, s. 30 s: several periods of the hull's slowest
    /// pendulum-like motion (a 27 m hull tilting about a pinned point, T ≈ 2π√(L/g) ≈ 10 s).
    pub explicit_duration_s: f64,
    /// Solve the symmetric state on the half-lobe sector (default) or the full hull.
    pub symmetry: Symmetry,
    /// Relative volume change between two release sub-steps below which the shape is taken as
    /// settled. 1e-5: two orders below the smallest CF6 that matters (0.8% = 8e-3).
    pub volume_tolerance: f64,
    /// At most this many release sub-steps.
    pub max_release_substeps: usize,
    /// Model options.
    pub options: BalloonOptions,
    /// After the test, raise `Δp_D` to this value and relax again (follow-up), if set.
    pub raise_dp_bottom: Option<f64>,
    /// Frictionless self-contact of the film in the clefting steps (default on; off is the
    /// "balloon passes through itself" experiment).
    pub contact: bool,
    /// How the top fitting is held during the test; default [`TopFitting::Held`].
    pub top_fitting: TopFitting,
    /// Contact gap of each node as a fraction of the smallest reference altitude of its film
    /// triangles (`Simulation::enable_contact_by_altitude`; a pair keeps the smallest gap of
    /// its nodes). 0.2: the contact model needs the gap below about half the altitude (else
    /// flat film touches itself across one element), with a margin for the in-plane
    /// distortion of wrinkled elements. Per node, not one gap for the hull: the slivers at the
    /// fittings (7 mm altitude at thesis resolution) would set 1.4 mm for 20 cm triangles,
    /// and nasa-b1 went through itself (558 intersecting pairs with contact on).
    pub contact_gap_fraction: f64,
    /// Iteration cap of the seeding step (step 1) alone; `None` (default): `relax.max_iterations`,
    /// as every other step. The seed only prepares a clefted shape for the release, so a user
    /// may give it a smaller budget than the steps whose equilibrium is the result.
    pub seed_max_iterations: Option<u64>,
    /// Go on with the release (and the follow-up) when the seeding step misses its tolerance,
    /// from the shape it reached (default `false`: the test stops there, PROCEDURES.md §0
    /// "reports non-convergence instead of a result"). The summary then says so:
    /// `converged = false`, `seed_converged = false`, and `release_converged` tells whether the
    /// release itself reached its tolerance and settled. Meant for a seed that stalls in a
    /// clefted shape (nasa-b1 with contact on at thesis resolution stalls at a relative residual
    /// near 2e-3, docs/VALIDATION.md): the outcome of the release is what the test asks.
    pub continue_unconverged_seed: bool,
    /// How a contact vertex's pairs are combined (`ContactOptions::vertex_rule`); default
    /// ownership, the rule every documented figure was computed with.
    pub contact_vertex_rule: crate::contact::VertexRule,
    /// `RelaxSettings::rigid_mode_interval` of the release sub-steps and the follow-up with
    /// kinetic damping (the correction along the free film's rigid motions,
    /// `solver/rigid_modes.rs`); the symmetric start and the seed keep `relax`'s. 0 (default):
    /// off. Why these steps: they settle at constant load from a nearby shape, and the thesis
    /// nasa-b1 release's slowest stretch was a rigid twist of the whole hull (with 1 000: 74 659
    /// iterations against 90 147, the same end state, docs/PERFORMANCE.md). The seed is a large
    /// motion that kinetic damping's momentum makes, and corrections there slowed it (the 12×2
    /// seed: 31 141–32 807 iterations against 22 360). Off by default and experimental: the
    /// nasa-b4 thesis release took 38 057 iterations with it against 23 279 without.
    pub rigid_mode_interval: u64,
}

impl CleftTestConfig {
    /// The design's test load at `resolution`, quasi-static, default settings.
    pub fn for_design(design: &Design, resolution: Resolution) -> Self {
        CleftTestConfig {
            resolution,
            dp_bottom: design.load.dp_bottom_pa,
            gradient: design.load.gradient_pa_per_m,
            gravity: design.load.gravity_m_s2,
            method: CleftMethod::QuasiStatic,
            relax: RelaxSettings::default(),
            explicit: ExplicitSettings::default(),
            explicit_duration_s: 30.0,
            symmetry: Symmetry::HalfLobeSector,
            volume_tolerance: 1e-5,
            max_release_substeps: 4,
            options: BalloonOptions::default(),
            raise_dp_bottom: None,
            contact: true,
            top_fitting: TopFitting::Held,
            contact_gap_fraction: 0.2,
            seed_max_iterations: None,
            continue_unconverged_seed: false,
            contact_vertex_rule: crate::contact::VertexRule::Ownership,
            rigid_mode_interval: 0,
        }
    }
}

/// One step of the test, summarised: the same record as an inflation step.
pub use crate::procedure::inflate::InflateStep as CleftStepSummary;

/// The summary keys a clefting test's MCAP file records in its summary metadata (the CLI and
/// Python write the same ones, from the serialised [`CleftTestSummary`]).
pub const MCAP_SUMMARY_KEYS: [&str; 7] = [
    "V_sym_m3",
    "V_cleft_m3",
    "CF6",
    "clefted",
    "lobes_ingested",
    "intersections",
    "converged",
];

/// The figures of a clefting test (the CLI's `--json` keys are these names).
#[derive(Clone, Debug, Serialize)]
pub struct CleftTestSummary {
    /// Design name.
    pub design: String,
    /// Film triangles of the hull.
    pub n_triangles: usize,
    /// Method of the test's steps.
    pub method: CleftMethod,
    /// Relaxation algorithm of every quasi-static step (the symmetric start always, the
    /// clefting steps with the quasi-static method): `"kinetic-damping"`, `"fire"` or `"lbfgs"`.
    pub relaxation: Relaxation,
    /// Symmetric volume, m³.
    #[serde(rename = "V_sym_m3")]
    pub v_sym_m3: f64,
    /// Volume at the end of the test, m³.
    #[serde(rename = "V_cleft_m3")]
    pub v_cleft_m3: f64,
    /// Volume at the end of the test with an overlapping region counted once,
    /// `V_cleft − overclosed + inverted` (m³, [`crate::measure::overclosed`]): with contact off,
    /// where the film can pass through itself, this is the volume PHYSICS.md §9 names; `V_cleft`
    /// and `CF6` stay the divergence-theorem figures. Equal to `V_cleft` to the bit when the
    /// film does not pass through itself.
    #[serde(rename = "V_cleft_once_m3")]
    pub v_cleft_once_m3: f64,
    /// Overclosed volume at the end of the test: what the divergence theorem counts more than
    /// once in overlapping regions, `∫ (w − 1)[w ≥ 2] dV` (m³).
    pub overclosed_m3: f64,
    /// Inverted volume at the end of the test: outside space wrapped by film turned inside out,
    /// which the divergence theorem counts negatively, `∫ (−w)[w ≤ −1] dV` (m³).
    pub inverted_m3: f64,
    /// `(V_cleft/V_sym − 1)·100`.
    #[serde(rename = "CF6")]
    pub cf6: f64,
    /// `CF6 > 0.8`.
    pub clefted: bool,
    /// Lobes ingested by the cleft (from the Δθ jump on the equatorial ring).
    pub lobes_ingested: f64,
    /// Strain energy of the symmetric state, J.
    pub strain_energy_sym_j: f64,
    /// Strain energy at the end, J.
    pub strain_energy_cleft_j: f64,
    /// `Δε_M`, J.
    #[serde(rename = "delta_strain_energy_J")]
    pub delta_strain_energy_j: f64,
    /// Area-weighted mean differential pressure over the clefted hull, Pa.
    pub mean_pressure_pa: f64,
    /// `Δε_P = −p̄·ΔV`, J.
    #[serde(rename = "delta_gas_potential_J")]
    pub delta_gas_potential_j: f64,
    /// `Δε = Δε_P + Δε_M`, J.
    #[serde(rename = "delta_total_J")]
    pub delta_total_j: f64,
    /// Change of strain energy plus load potentials (exact hydrostatic and gravity potentials), J.
    #[serde(rename = "delta_total_potential_J")]
    pub delta_total_potential_j: f64,
    /// Distance the bottom fitting centre moved from its symmetric position, m.
    pub bottom_fitting_shift_m: f64,
    /// Horizontal distance the free bottom fitting had moved at the end of the seeding step, m
    /// (how far the seed broke the symmetry).
    pub seed_lateral_shift_m: f64,
    /// Lobes ingested at the end of the seeding step (the shape the release starts from), by
    /// the rule of [`lobes_ingested`](Self::lobes_ingested). Why report it: the release keeps
    /// or opens the cleft the seed made, and how deep that cleft was decides it (VALIDATION,
    /// "the seed decides": on coarse nasa-b1 a 4.6-lobe seed deploys, a 14-lobe one stays).
    /// 0 when the seed did not run (the symmetric start failed).
    pub seed_lobes_ingested: f64,
    /// Intersecting pairs of non-adjacent film triangles at the end of the seeding step: with
    /// contact off, how far the seed's cleft was made by the film passing through itself.
    /// 0 when the seed did not run.
    pub seed_intersections: usize,
    /// Tendon force at the equator on the seam opposite the cleft, N.
    pub tendon_force_away_n: f64,
    /// Largest and smallest tendon force anywhere, N.
    pub tendon_force_max_n: f64,
    /// Smallest tendon force anywhere, N.
    pub tendon_force_min_n: f64,
    /// Height and largest radius at the end, m.
    pub height_m: f64,
    /// Largest radius at the end, m.
    pub max_radius_m: f64,
    /// Intersecting pairs of non-adjacent film triangles in the final mesh.
    pub intersections: usize,
    /// Self-contact was on.
    pub contact: bool,
    /// How contact vertices' pairs were combined: `"ownership"` or `"inclusion-exclusion"`
    /// ([`CleftTestConfig::contact_vertex_rule`]).
    pub contact_rule: &'static str,
    /// How the top fitting was held.
    pub top_fitting: TopFitting,
    /// Every step converged.
    pub converged: bool,
    /// The seeding step reached its tolerance (`false` also when it was never run).
    pub seed_converged: bool,
    /// Every release sub-step reached its tolerance and the volume settled (`false` also when
    /// the release was never run). With [`CleftTestConfig::continue_unconverged_seed`] this can
    /// hold while `converged` does not.
    pub release_converged: bool,
    /// Relaxation iterations (or time steps) of the test, symmetric inflation included.
    pub iterations: u64,
    /// Wall time of the whole test, s.
    pub wall_s: f64,
    /// Follow-up: volume after raising `Δp_D`, m³.
    #[serde(rename = "raised_V_m3", skip_serializing_if = "Option::is_none")]
    pub raised_v_m3: Option<f64>,
    /// Follow-up: the raised `Δp_D`, Pa.
    #[serde(
        rename = "raised_dp_bottom_Pa",
        skip_serializing_if = "Option::is_none"
    )]
    pub raised_dp_bottom_pa: Option<f64>,
    /// Follow-up: lobes ingested after raising `Δp_D`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub raised_lobes_ingested: Option<f64>,
    /// Per step.
    pub steps: Vec<CleftStepSummary>,
}

/// Per-node and per-element results of a clefting test (for figures, files and Python).
#[derive(Clone, Debug, Default)]
pub struct CleftFields {
    /// Node positions of the symmetric state.
    pub x_sym: Vec<[f64; 3]>,
    /// Node positions at the end.
    pub x_cleft: Vec<[f64; 3]>,
    /// Symmetric `(r, θ, z)` of every node about the symmetric axis.
    pub cyl_sym: Vec<[f64; 3]>,
    /// `Δz, Δr, Δθ` at the end relative to the symmetric state.
    pub displacement: CylindricalFields,
    /// True stress `(σ_meridional, σ_hoop)` per triangle at the end, Pa.
    pub stress_cleft: Vec<[f64; 2]>,
    /// The same in the symmetric state, Pa.
    pub stress_sym: Vec<[f64; 2]>,
    /// Film strain energy per unit reference area of every triangle at the end, J/m²
    /// ([`strain_energy_density`]).
    pub energy_density_cleft: Vec<f64>,
    /// The same in the symmetric state, J/m².
    pub energy_density_sym: Vec<f64>,
    /// Tendon force per seam, bottom to top, at the end, N.
    pub tendon_force_cleft: Vec<Vec<f64>>,
    /// Tendon force per seam in the symmetric state, N.
    pub tendon_force_sym: Vec<Vec<f64>>,
    /// Where each of those bars sits along its tendon: unstressed length from the bottom end
    /// to the bar's middle, m ([`tendon_stations`]).
    pub tendon_station_m: Vec<Vec<f64>>,
    /// Seam index nearest to the cleft and opposite to it.
    pub cleft_seam: usize,
    /// Seam opposite the cleft.
    pub away_seam: usize,
    /// Strain energy and iteration after every frame of the test (for the energy history).
    pub energy_history: Vec<(u64, f64, f64)>,
    /// Each step of the test (seed, release sub-steps, follow-up) in order: its name and the
    /// index in `energy_history` of its first frame, so the figure can tell the steps apart.
    pub energy_steps: Vec<(String, usize)>,
}

/// A finished clefting test.
pub struct CleftTest {
    /// The hull model.
    pub balloon: Balloon,
    /// The simulation at the end.
    pub sim: Simulation,
    /// The figures.
    pub summary: CleftTestSummary,
    /// The fields.
    pub fields: CleftFields,
}

impl std::fmt::Debug for CleftTest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CleftTest")
            .field("summary", &self.summary)
            .finish()
    }
}

/// The symmetric starting point of a test: the hull model at its symmetric equilibrium with the
/// test's loads attached (`loads[pressure]` is the gas pressure) and the inflation constraints.
pub struct SymmetricStart {
    /// Hull model.
    pub balloon: Balloon,
    /// Simulation at the symmetric state.
    pub sim: Simulation,
    /// Index of the pressure load in `sim.loads`.
    pub pressure: usize,
    /// Steps run so far.
    pub steps: Vec<CleftStepSummary>,
    /// Iterations so far.
    pub iterations: u64,
}

impl std::fmt::Debug for SymmetricStart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SymmetricStart")
            .field("steps", &self.steps)
            .finish()
    }
}

fn pressure_load(b: &Balloon, dp: f64, gradient: f64) -> HydrostaticPressure {
    HydrostaticPressure::new(&b.mesh, b.bottom, b.top, dp, gradient)
}

/// Runs one step of the test with the configured method and summarises it (`settle`: a release
/// sub-step or the follow-up, which take [`CleftTestConfig::rigid_mode_interval`]); a quasi-static step
/// that misses its tolerance is reported with `converged = false`, an interruption or a model
/// error ends the test.
fn run(
    sim: &mut Simulation,
    b: &Balloon,
    name: &str,
    cfg: &CleftTestConfig,
    method: CleftMethod,
    max_iterations: Option<u64>,
    settle: bool,
    observer: &mut dyn Observer,
) -> Result<CleftStepSummary> {
    let step = match method {
        CleftMethod::QuasiStatic => {
            let mut relax = cfg.relax.clone();
            if let Some(n) = max_iterations {
                relax.max_iterations = n;
            }
            if settle {
                relax.rigid_mode_interval = cfg.rigid_mode_interval;
            }
            Step::quasi_static(name, 1.0, relax)
        }
        CleftMethod::Explicit => {
            let mut s = Step::explicit(name, cfg.explicit_duration_s, cfg.explicit.clone());
            s.start_at_rest = true;
            s
        }
    };
    let t0 = Instant::now();
    let report = match sim.run_step(&step, observer) {
        Ok(r) => r,
        Err(CoreError::NotConverged { report, .. }) => *report,
        Err(e) => return Err(e),
    };
    sim.evaluate();
    Ok(CleftStepSummary {
        name: name.into(),
        converged: report.converged,
        iterations: report.iterations,
        residual: report.residual,
        volume_m3: shape(b, &sim.state).volume_m3,
        strain_energy_j: strain_energy(b, sim).total_j,
        wall_s: t0.elapsed().as_secs_f64(),
        element_force_s: report.element_force_s,
        contact: report.contact,
        residual_hotspots: report.residual_hotspots,
        rigid_corrections: report.rigid_corrections,
    })
}

/// Step 0: the symmetric equilibrium of the full hull at the test load.
pub fn symmetric_start(
    design: &Design,
    cfg: &CleftTestConfig,
    observer: &mut dyn Observer,
) -> Result<SymmetricStart> {
    let mut icfg = InflateConfig::for_design(design, cfg.resolution, cfg.symmetry);
    icfg.dp_bottom = cfg.dp_bottom;
    icfg.gradient = cfg.gradient;
    icfg.gravity = cfg.gravity;
    icfg.relax = cfg.relax.clone();
    icfg.options = cfg.options;
    let inflation = inflate(design, &icfg, observer)?;
    let mut steps: Vec<CleftStepSummary> = inflation
        .summary
        .steps
        .iter()
        .map(|s| CleftStepSummary {
            name: format!("symmetric: {}", s.name),
            ..s.clone()
        })
        .collect();
    let mut iterations = inflation.summary.iterations;
    let (balloon, mut sim) = inflation.hull_state(design, cfg.options)?;
    sim.constraints.fix_body(balloon.bottom);
    *sim.constraints.body_mut(balloon.top) = BodyConstraint {
        translation: [AxisMotion::Fixed, AxisMotion::Fixed, AxisMotion::Free],
        rotation: [AxisMotion::Fixed, AxisMotion::Fixed, AxisMotion::Fixed],
    };
    let pressure = sim.add_load(
        Box::new(pressure_load(&balloon, cfg.dp_bottom, cfg.gradient)),
        Amplitude::Constant(1.0),
    );
    if cfg.gravity > 0.0 {
        sim.add_load(
            Box::new(Gravity {
                g: [0.0, 0.0, -cfg.gravity],
            }),
            Amplitude::Constant(1.0),
        );
    }
    if !inflation.summary.converged {
        steps.push(run(
            &mut sim,
            &balloon,
            "symmetric: full hull",
            cfg,
            CleftMethod::QuasiStatic,
            None,
            false,
            observer,
        )?);
        return Ok(SymmetricStart {
            balloon,
            sim,
            pressure,
            steps,
            iterations,
        });
    }
    let s = run(
        &mut sim,
        &balloon,
        "symmetric: full hull",
        cfg,
        CleftMethod::QuasiStatic,
        None,
        false,
        observer,
    )?;
    iterations += s.iterations;
    steps.push(s);
    Ok(SymmetricStart {
        balloon,
        sim,
        pressure,
        steps,
        iterations,
    })
}

/// The film node nearest to the seeding point `F` (lower hull, radial distance `R/3` from the
/// axis, on the crown line of lobe 0), and the patch pinned in step 1: that node and its one-ring
/// neighbours (nodes sharing a triangle with it), excluding fitting rim nodes.
pub fn seed_patch(
    b: &Balloon,
    x: &[[f64; 3]],
    frame: &CylindricalFrame,
    equator_radius: f64,
) -> (u32, Vec<u32>) {
    let mesh = &b.mesh;
    let target_r = equator_radius / 3.0;
    let crown = mesh.half_lobe_intervals as u32;
    let (_, _, z_eq) = {
        // the equatorial height: the mean axial height of the middle station
        let mid = (mesh.divisions / 2) as u32;
        let (n, zs) = (0..mesh.n_nodes())
            .filter(|&i| mesh.node_station[i] == mid)
            .fold((0usize, 0.0), |(n, s), i| {
                (n + 1, s + frame.coordinates(x[i]).2)
            });
        (0.0, 0.0, zs / n.max(1) as f64)
    };
    let mut best = (f64::INFINITY, 0u32);
    for i in 0..mesh.n_nodes() {
        if mesh.node_lobe[i] != 0
            || mesh.node_across[i] != crown
            || b.model.node_body[i] != crate::model::NO_BODY
        {
            continue;
        }
        let (r, _, z) = frame.coordinates(x[i]);
        if z >= z_eq {
            continue;
        }
        let d = (r - target_r).abs();
        if d < best.0 {
            best = (d, i as u32);
        }
    }
    let f = best.1;
    let mut patch = vec![f];
    for t in &mesh.triangles {
        if t.contains(&f) {
            for &n in t {
                if !patch.contains(&n) && b.model.node_body[n as usize] == crate::model::NO_BODY {
                    patch.push(n);
                }
            }
        }
    }
    patch.sort_unstable();
    (f, patch)
}

/// The pressure of step 1: `Δp(z)` on Ω2 only. Ω1 is fixed as a set of elements when the step
/// starts — the film triangles whose centroid lies below the height of `F`, and the bottom
/// fitting disc — rather than re-evaluated from the moving centroids, which would switch the
/// load of the triangles at the boundary on and off as they move (a discontinuous load, on
/// which the relaxation chatters instead of converging).
fn region_two_pressure(
    b: &Balloon,
    sim: &Simulation,
    cfg: &CleftTestConfig,
    z_f: f64,
) -> HydrostaticPressure {
    let x = &sim.state.x;
    let omega1: Vec<u32> = b
        .mesh
        .triangles
        .iter()
        .enumerate()
        .filter(|(_, t)| {
            (x[t[0] as usize][2] + x[t[1] as usize][2] + x[t[2] as usize][2]) / 3.0 < z_f
        })
        .map(|(e, _)| e as u32)
        .collect();
    let mut p = pressure_load(b, cfg.dp_bottom, cfg.gradient).without_triangles(&omega1);
    p.discs.retain(|(body, _)| *body != b.bottom);
    p
}

fn body_position(sim: &Simulation, body: usize) -> [f64; 3] {
    sim.state.bodies[body].position
}

/// The area-weighted mean differential pressure over the film of the current hull, Pa.
fn mean_pressure(b: &Balloon, sim: &Simulation, dp: f64, gradient: f64) -> f64 {
    let x = &sim.state.x;
    let z_d = body_position(sim, b.bottom)[2];
    let (mut pa, mut a) = (0.0, 0.0);
    for t in &b.mesh.triangles {
        let (p0, p1, p2) = (x[t[0] as usize], x[t[1] as usize], x[t[2] as usize]);
        let u = [p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]];
        let v = [p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]];
        let c = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        let area = 0.5 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        let zc = (p0[2] + p1[2] + p2[2]) / 3.0;
        pa += area * (dp + gradient * (zc - z_d));
        a += area;
    }
    pa / a
}

fn frame_of(b: &Balloon, sim: &Simulation) -> Result<CylindricalFrame> {
    CylindricalFrame::through(body_position(sim, b.bottom), body_position(sim, b.top)).ok_or_else(
        || CoreError::Input {
            file: "clefting test".into(),
            message: "clefting test: the two fitting centres coincide (the hull has collapsed)"
                .into(),
        },
    )
}

/// The nodes of the equatorial ring (the middle station), excluding nothing.
fn equator_ring(b: &Balloon) -> Vec<u32> {
    let mid = (b.mesh.divisions / 2) as u32;
    (0..b.mesh.n_nodes() as u32)
        .filter(|&i| b.mesh.node_station[i as usize] == mid)
        .collect()
}

/// Lobes ingested, the seam nearest the cleft and the seam opposite it.
fn cleft_location(b: &Balloon, cyl_sym: &[[f64; 3]], d: &CylindricalFields) -> (f64, usize, usize) {
    let ring = equator_ring(b);
    let theta: Vec<f64> = cyl_sym.iter().map(|c| c[1]).collect();
    let lobes = lobes_ingested(&ring, &theta, &d.dtheta, &d.dr, b.mesh.lobes);
    let deepest = ring
        .iter()
        .copied()
        .min_by(|&a, &c| d.dr[a as usize].total_cmp(&d.dr[c as usize]))
        .unwrap_or(0);
    let n = b.mesh.lobes.max(1);
    let lobe_angle = 2.0 * std::f64::consts::PI / n as f64;
    // seam k sits at θ = k·2π/n in the mesh's symmetric frame
    let k = (theta[deepest as usize].rem_euclid(2.0 * std::f64::consts::PI) / lobe_angle).round()
        as usize
        % n;
    (lobes, k, (k + n / 2) % n)
}

/// Runs the clefting test of `design`: [`symmetric_start`] then [`cleft_from_symmetric`], with
/// one observer throughout (the symmetric inflation may run on a sector model, so a recorder
/// that needs the hull model should instead be attached to [`cleft_from_symmetric`] alone).
pub fn cleft_test(
    design: &Design,
    cfg: &CleftTestConfig,
    observer: &mut dyn Observer,
) -> Result<CleftTest> {
    let t0 = Instant::now();
    let start = symmetric_start(design, cfg, observer)?;
    let mut test = cleft_from_symmetric(design, cfg, start, observer)?;
    test.summary.wall_s = t0.elapsed().as_secs_f64();
    Ok(test)
}

/// Steps 1 and 2 (and the optional follow-up) from a symmetric start. `summary.wall_s` counts
/// from here; [`cleft_test`] replaces it by the whole test's.
pub fn cleft_from_symmetric(
    design: &Design,
    cfg: &CleftTestConfig,
    start: SymmetricStart,
    observer: &mut dyn Observer,
) -> Result<CleftTest> {
    let t0 = Instant::now();
    let SymmetricStart {
        balloon,
        mut sim,
        pressure,
        mut steps,
        mut iterations,
    } = start;
    // One frame of the symmetric start, before the seed: a run file then plays the cleft's
    // formation from the hull it starts from (a relaxation records frames every `frame_every`
    // iterations and at the end of a step, never at its iteration 0). Sent to the caller's
    // observer only, so the energy history (which starts at the symmetric state in its own
    // right) does not count it twice.
    sim.send_frame(observer, 0, "symmetric start", 0, 1.0, None);
    let mut history = EnergyHistory {
        inner: observer,
        rows: Vec::new(),
        steps: Vec::new(),
        offset: 0,
        last: 0,
    };
    let b = &balloon;

    // Symmetric figures.
    let x_sym = sim.state.x.clone();
    let frame_sym = frame_of(b, &sim)?;
    let v_sym = shape(b, &sim.state).volume_m3;
    let u_sym = strain_energy(b, &sim).total_j;
    let pot_sym = sim.load_potential();
    let stress_sym = stress_fields(&sim);
    let energy_density_sym = strain_energy_density(&sim);
    let tendon_sym = tendon_forces(b, &sim);
    let bottom_sym = body_position(&sim, b.bottom);
    let cyl_sym: Vec<[f64; 3]> = x_sym
        .iter()
        .map(|&p| {
            let (r, t, z) = frame_sym.coordinates(p);
            [r, t, z]
        })
        .collect();
    let mut converged = steps.iter().all(|s| s.converged);
    let mut seed_lateral = 0.0;
    let (mut seed_lobes, mut seed_intersections) = (0.0, 0);
    let mut seed_converged = false;
    let mut release_converged = false;
    if cfg.contact {
        // The default contact options: only pairs sharing a node are left out. (Leaving out
        // pairs less than three edges apart, `ContactOptions::exclusion_rings = 3`, let the
        // gathered hull pass through itself: 463 intersecting pairs on nasa-b1 at thesis
        // resolution, 460 of them within the excluded rings.)
        sim.enable_contact_by_altitude(
            cfg.contact_gap_fraction,
            crate::contact::ContactOptions {
                vertex_rule: cfg.contact_vertex_rule,
                ..crate::contact::ContactOptions::default()
            },
        )?;
    }

    if converged {
        // Step 1: seed the cleft.
        let equator_radius = design.curve.radius;
        let (f_node, patch) = seed_patch(b, &sim.state.x, &frame_sym, equator_radius);
        let z_f = sim.state.x[f_node as usize][2];
        sim.constraints.release_body(b.bottom);
        // The top fitting is held where it is (translations; rotations free, PHYSICS.md §6)
        // through the test: with `F` pinned the hull can then only tilt about the line from `F`
        // to the top fitting ("the hull tilts about F", PROCEDURES.md §3). Left free to rise, as
        // in the symmetric inflation, the buoyant hull (net lift b·V − weight ≈ 420 N for
        // nasa-b1) floats up by metres on the pin, and the bottom fitting ends far from the
        // 0.26 m shift of the reference.
        let z_top = match cfg.top_fitting {
            TopFitting::Held => AxisMotion::Fixed,
            TopFitting::FreeVertical => AxisMotion::Free,
        };
        *sim.constraints.body_mut(b.top) = BodyConstraint {
            translation: [AxisMotion::Fixed, AxisMotion::Fixed, z_top],
            rotation: [AxisMotion::Free, AxisMotion::Free, AxisMotion::Free],
        };
        sim.constraints.fix_all(&patch, &sim.state);
        sim.loads[pressure].load = Box::new(region_two_pressure(b, &sim, cfg, z_f));
        let s = run(
            &mut sim,
            b,
            "seed cleft",
            cfg,
            cfg.method,
            cfg.seed_max_iterations,
            false,
            &mut history,
        )?;
        let p = body_position(&sim, b.bottom);
        seed_lateral = (p[0] - bottom_sym[0]).hypot(p[1] - bottom_sym[1]);
        // The seed's cleft, measured as the final one is (`run` ends with an evaluation).
        let seed_displacement =
            cylindrical_displacements(&x_sym, &frame_sym, &sim.state.x, &frame_of(b, &sim)?);
        seed_lobes = cleft_location(b, &cyl_sym, &seed_displacement).0;
        seed_intersections = crate::contact::count_intersections(&sim.state.x, &b.mesh.triangles);
        iterations += s.iterations;
        converged &= s.converged;
        seed_converged = s.converged;
        steps.push(s);

        // Step 2: release, in sub-steps until the volume settles.
        if seed_converged || cfg.continue_unconverged_seed {
            sim.constraints.fix_body(b.bottom);
            sim.constraints.release(&patch);
            sim.loads[pressure].load = Box::new(pressure_load(b, cfg.dp_bottom, cfg.gradient));
            let mut v_prev = f64::NAN;
            let mut settled = false;
            for k in 1..=cfg.max_release_substeps.max(2) {
                let s = run(
                    &mut sim,
                    b,
                    &format!("release {k}"),
                    cfg,
                    cfg.method,
                    None,
                    true,
                    &mut history,
                )?;
                iterations += s.iterations;
                let step_ok = s.converged;
                let v = s.volume_m3;
                steps.push(s);
                if !step_ok {
                    break;
                }
                if ((v - v_prev) / v).abs() < cfg.volume_tolerance {
                    settled = true;
                    break;
                }
                v_prev = v;
            }
            // A sub-step that missed its tolerance ends the release unsettled; every sub-step
            // converged but the volume kept changing: not a settled shape either.
            release_converged = settled;
            converged &= settled;
        }
    }

    // Clefted figures.
    sim.evaluate();
    let frame_cleft = frame_of(b, &sim)?;
    let sh = shape(b, &sim.state);
    let v_cleft = sh.volume_m3;
    // The test runs on the full hull, so this is always `Some`; NaN would flag otherwise.
    let once = counted_once_volume(b, &sim.state);
    let u_cleft = strain_energy(b, &sim).total_j;
    let pot_cleft = sim.load_potential();
    let displacement = cylindrical_displacements(&x_sym, &frame_sym, &sim.state.x, &frame_cleft);
    let (lobes, cleft_seam, away_seam) = cleft_location(b, &cyl_sym, &displacement);
    let tendon_cleft = tendon_forces(b, &sim);
    let mid_bar = |forces: &Vec<f64>| forces.get(forces.len() / 2).copied().unwrap_or(0.0);
    let all_forces = tendon_cleft.iter().flatten().copied();
    let (fmin, fmax) = all_forces.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), f| {
        (lo.min(f), hi.max(f))
    });
    let p_mean = mean_pressure(b, &sim, cfg.dp_bottom, cfg.gradient);
    let dv = v_cleft - v_sym;
    let d_u = u_cleft - u_sym;
    let bottom_now = body_position(&sim, b.bottom);
    let shift = ((bottom_now[0] - bottom_sym[0]).powi(2)
        + (bottom_now[1] - bottom_sym[1]).powi(2)
        + (bottom_now[2] - bottom_sym[2]).powi(2))
    .sqrt();
    let intersections = crate::contact::count_intersections(&sim.state.x, &b.mesh.triangles);
    let c6 = cf6(v_sym, v_cleft);

    let mut summary = CleftTestSummary {
        design: design.name.clone(),
        n_triangles: b.mesh.triangles.len(),
        method: cfg.method,
        relaxation: cfg.relax.algorithm,
        v_sym_m3: v_sym,
        v_cleft_m3: v_cleft,
        v_cleft_once_m3: once.map_or(f64::NAN, |c| c.once_m3),
        overclosed_m3: once.map_or(f64::NAN, |c| c.overclosed_m3),
        inverted_m3: once.map_or(f64::NAN, |c| c.inverted_m3),
        cf6: c6,
        clefted: c6 > CF6_CLEFTED,
        lobes_ingested: lobes,
        strain_energy_sym_j: u_sym,
        strain_energy_cleft_j: u_cleft,
        delta_strain_energy_j: d_u,
        mean_pressure_pa: p_mean,
        delta_gas_potential_j: -p_mean * dv,
        delta_total_j: -p_mean * dv + d_u,
        delta_total_potential_j: (u_cleft + pot_cleft) - (u_sym + pot_sym),
        bottom_fitting_shift_m: shift,
        seed_lateral_shift_m: seed_lateral,
        seed_lobes_ingested: seed_lobes,
        seed_intersections,
        tendon_force_away_n: tendon_cleft.get(away_seam).map(mid_bar).unwrap_or(0.0),
        tendon_force_max_n: fmax,
        tendon_force_min_n: fmin,
        height_m: sh.height_m,
        max_radius_m: sh.max_radius_m,
        intersections,
        contact: cfg.contact,
        contact_rule: cfg.contact_vertex_rule.name(),
        top_fitting: cfg.top_fitting,
        converged,
        seed_converged,
        release_converged,
        iterations,
        wall_s: 0.0,
        raised_v_m3: None,
        raised_dp_bottom_pa: None,
        raised_lobes_ingested: None,
        steps,
    };

    // Follow-up: raise the pressure and relax again.
    // (after an unconverged seed the user asked to go on with, a settled release suffices)
    if let (Some(dp), true) = (cfg.raise_dp_bottom, release_converged) {
        sim.loads[pressure].load = Box::new(pressure_load(b, dp, cfg.gradient));
        let s = run(
            &mut sim,
            b,
            &format!("raise to {dp} Pa"),
            cfg,
            cfg.method,
            None,
            true,
            &mut history,
        )?;
        summary.iterations += s.iterations;
        summary.converged &= s.converged;
        summary.raised_v_m3 = Some(s.volume_m3);
        summary.raised_dp_bottom_pa = Some(dp);
        let fr = frame_of(b, &sim)?;
        let d = cylindrical_displacements(&x_sym, &frame_sym, &sim.state.x, &fr);
        summary.raised_lobes_ingested = Some(cleft_location(b, &cyl_sym, &d).0);
        summary.intersections =
            crate::contact::count_intersections(&sim.state.x, &b.mesh.triangles);
        summary.steps.push(s);
    }
    summary.wall_s = t0.elapsed().as_secs_f64();
    let fields = CleftFields {
        x_sym,
        x_cleft: sim.state.x.clone(),
        cyl_sym,
        displacement,
        stress_cleft: stress_fields(&sim),
        stress_sym,
        energy_density_cleft: strain_energy_density(&sim),
        energy_density_sym,
        tendon_force_cleft: tendon_cleft,
        tendon_force_sym: tendon_sym,
        tendon_station_m: tendon_stations(b),
        cleft_seam,
        away_seam,
        energy_history: history.rows,
        energy_steps: history.steps,
    };
    Ok(CleftTest {
        balloon,
        sim,
        summary,
        fields,
    })
}

/// Passes every call through and keeps `(cumulative iteration, strain energy, kinetic energy)`
/// at each frame, for the energy-history figure.
struct EnergyHistory<'a> {
    inner: &'a mut dyn Observer,
    rows: Vec<(u64, f64, f64)>,
    /// Each step's name and the index of its first row in `rows`.
    steps: Vec<(String, usize)>,
    offset: u64,
    last: u64,
}

impl Observer for EnergyHistory<'_> {
    fn on_step_start(&mut self, info: &crate::observer::StepInfo<'_>) {
        self.offset += self.last;
        self.last = 0;
        self.steps.push((info.name.to_string(), self.rows.len()));
        self.inner.on_step_start(info);
    }
    fn on_frame(&mut self, frame: &crate::observer::Frame<'_>) {
        self.last = frame.iteration;
        let e = frame.energies;
        self.rows
            .push((self.offset + frame.iteration, e.strain(), e.kinetic));
        self.inner.on_frame(frame);
    }
    fn on_progress(&mut self, iteration: u64, progress: f64, residual: Option<f64>) {
        self.inner.on_progress(iteration, progress, residual);
    }
    fn on_step_end(&mut self, report: &StepReport) {
        self.last = report.iterations;
        self.inner.on_step_end(report);
    }
    fn should_stop(&mut self) -> bool {
        self.inner.should_stop()
    }
}
