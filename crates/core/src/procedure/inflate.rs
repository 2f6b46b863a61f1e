//! Symmetric inflation (PROCEDURES.md §2).
//!
//! From the initial lobed shape: bottom fitting fixed, top fitting free to move vertically only
//! (its other translations and all rotations held), then
//!
//! 1. `uniform pressure`: `Δp_D` everywhere (film and discs), no gradient, no gravity; relax;
//! 2. `gradient and gravity`: `Δp(z) = Δp_D + b(z − z_D)` and gravity on film, tendons and
//!    fittings; relax (the hull elongates);
//! 3. `hold k` (k = 1..hold_steps): restart at rest at the same load and relax again
//!    ("converge at constant load"), which proves the state stays put.
//!
//! On the full hull, or on the half-lobe sector between the mirror planes through seam 0 and
//! through the crown of lobe 0 (nodes on a plane slide in it; the seam's tendon carries half its
//! stiffness and mass; the fittings' loads and masses are the sector's share), replicated to the
//! full hull by rotation and mirroring ([`Inflation::hull_positions`]). Every step is the same
//! quasi-static relaxation with the same settings for every design.

use std::time::Instant;

use serde::Serialize;

use crate::amplitude::Amplitude;
use crate::balloon::{Balloon, BalloonOptions, balloon_model};
use crate::error::{CoreError, Result};
use crate::external::Gravity;
use crate::geometry::{Design, Resolution, SectorMesh, build_hull, build_sector};
use crate::loads::HydrostaticPressure;
use crate::measure::{Shape, StrainEnergy, cyclic_asymmetry, shape, strain_energy, tendon_forces};
use crate::observer::Observer;
use crate::procedure::step::{RelaxSettings, Step};
use crate::rigid::{AxisMotion, BodyConstraint};
use crate::solver::Simulation;

/// Which part of the hull is solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Symmetry {
    /// All lobes.
    FullHull,
    /// Half a lobe with mirror planes, replicated.
    HalfLobeSector,
}

/// Settings of the inflation.
#[derive(Clone, Debug)]
pub struct InflateConfig {
    /// Mesh resolution.
    pub resolution: Resolution,
    /// Full hull or half-lobe sector.
    pub symmetry: Symmetry,
    /// `Δp_D`, Pa.
    pub dp_bottom: f64,
    /// `b`, Pa/m.
    pub gradient: f64,
    /// Gravity, m/s² (0 = off).
    pub gravity: f64,
    /// Relaxation settings of every step (the solver's defaults unless a caller changes them).
    pub relax: RelaxSettings,
    /// Constant-load restarts after the gradient step.
    pub hold_steps: usize,
    /// Model options (fitting mass).
    pub options: BalloonOptions,
    /// Self-contact of the film in every step (default off). The symmetric inflation folds
    /// nothing, so no pair becomes active and the result is the same either way; on, it
    /// checks exactly that and measures what the contact stage costs (docs/PERFORMANCE.md).
    pub contact: bool,
    /// With `contact`: each node's gap as a fraction of the smallest reference altitude of
    /// its triangles (`Simulation::enable_contact_by_altitude`); 0.2, as the clefting test.
    pub contact_gap_fraction: f64,
}

impl InflateConfig {
    /// The design's test load at `resolution`, default relaxation, no hold steps.
    pub fn for_design(design: &Design, resolution: Resolution, symmetry: Symmetry) -> Self {
        InflateConfig {
            resolution,
            symmetry,
            dp_bottom: design.load.dp_bottom_pa,
            gradient: design.load.gradient_pa_per_m,
            gravity: design.load.gravity_m_s2,
            relax: RelaxSettings::default(),
            hold_steps: 0,
            options: BalloonOptions::default(),
            contact: false,
            contact_gap_fraction: 0.2,
        }
    }
}

/// One step of the inflation, summarised.
#[derive(Clone, Debug, Serialize)]
pub struct InflateStep {
    /// Step name.
    pub name: String,
    /// Reached its tolerance.
    pub converged: bool,
    /// Relaxation iterations.
    pub iterations: u64,
    /// Final relative residual.
    pub residual: Option<f64>,
    /// Hull volume at the end, m³.
    pub volume_m3: f64,
    /// Hull strain energy at the end, J.
    pub strain_energy_j: f64,
    /// Wall time, s.
    pub wall_s: f64,
    /// Of it, the element force stage (film and tendon internal forces, summed over every
    /// evaluation of the step; with the gas pressure's film part, fused into that stage), s:
    /// compare with `contact.time_s`.
    pub element_force_s: f64,
    /// Self-contact statistics of the step (list builds, candidates, time in the contact
    /// stage), when the simulation has a contact stage.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact: Option<crate::solver::contact_stage::ContactReport>,
    /// A step that stopped short of its tolerance: the nodes holding the most out-of-balance
    /// force where it stopped ([`crate::StepReport::residual_hotspots`]); not written when
    /// empty.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub residual_hotspots: Vec<crate::ResidualHotspot>,
    /// What the rigid-mode correction did ([`crate::StepReport::rigid_corrections`]); not
    /// written when it was off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rigid_corrections: Option<crate::RigidCorrections>,
}

/// The result of an inflation (whole-hull figures also for a sector).
#[derive(Clone, Debug, Serialize)]
pub struct InflateSummary {
    /// Design name.
    pub design: String,
    /// Full hull or sector.
    pub symmetry: Symmetry,
    /// Shape at the end.
    pub shape: Shape,
    /// Strain energy at the end.
    pub strain: StrainEnergy,
    /// Tendon force at the bar nearest to the equator, N.
    pub equator_tendon_force_n: f64,
    /// Full-hull runs: largest deviation from cyclic symmetry (m), see
    /// [`crate::measure::cyclic_asymmetry`].
    pub cyclic_asymmetry_m: Option<f64>,
    /// Film triangles of the full hull.
    pub n_triangles: usize,
    /// Film triangles actually solved (sector or hull).
    pub n_triangles_solved: usize,
    /// Self-contact was on.
    pub contact: bool,
    /// Intersecting pairs of film triangles of the full hull at the end (the replicated
    /// hull for a sector run; `contact::count_intersections`).
    pub intersections: usize,
    /// Every step converged.
    pub converged: bool,
    /// Relaxation iterations over all steps.
    pub iterations: u64,
    /// Wall time of the whole procedure, s.
    pub wall_s: f64,
    /// Per step.
    pub steps: Vec<InflateStep>,
}

/// An inflated balloon: the model, the simulation at its final state, the sector map if any.
pub struct Inflation {
    /// The balloon model that was solved.
    pub balloon: Balloon,
    /// The simulation at the end.
    pub sim: Simulation,
    /// The sector's map to the full hull (sector runs).
    pub sector: Option<SectorMesh>,
    /// The figures.
    pub summary: InflateSummary,
}

impl std::fmt::Debug for Inflation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Inflation")
            .field("summary", &self.summary)
            .finish()
    }
}

impl Inflation {
    /// Node positions of the full hull (replicated from the sector by rotation and mirroring; the
    /// hull mesh is `self.sector.hull` then, else `self.balloon.mesh`).
    pub fn hull_positions(&self) -> Vec<[f64; 3]> {
        match &self.sector {
            Some(s) => s.replicate(&self.sim.state.x),
            None => self.sim.state.x.clone(),
        }
    }
}

impl Inflation {
    /// The full hull at the inflated state: for a sector run, the hull model of the same design
    /// and resolution with the replicated positions (fittings where the sector's are), evaluated
    /// once (stresses, energies) — so hull-wide fields and an independent whole-hull strain
    /// energy are available; for a hull run, a copy.
    pub fn hull_state(
        &self,
        design: &Design,
        options: BalloonOptions,
    ) -> Result<(Balloon, Simulation)> {
        let mesh = match &self.sector {
            Some(s) => s.hull.clone(),
            None => self.balloon.mesh.clone(),
        };
        let hull = balloon_model(design, mesh, options)?;
        let mut sim = Simulation::new(hull.model.clone());
        sim.state.x = self.hull_positions();
        sim.state.bodies = self.sim.state.bodies.clone();
        sim.evaluate();
        Ok((hull, sim))
    }
}

/// Builds the model for `cfg` (hull or sector) with its constraints, ready to inflate.
pub fn prepare(
    design: &Design,
    cfg: &InflateConfig,
) -> Result<(Balloon, Simulation, Option<SectorMesh>)> {
    let (mesh, sector) = match cfg.symmetry {
        Symmetry::FullHull => (build_hull(design, cfg.resolution), None),
        Symmetry::HalfLobeSector => {
            let s = build_sector(design, cfg.resolution);
            (s.sector.clone(), Some(s))
        }
    };
    let balloon = balloon_model(design, mesh, cfg.options)?;
    let mut sim = Simulation::new(balloon.model.clone());
    sim.constraints.fix_body(balloon.bottom);
    *sim.constraints.body_mut(balloon.top) = BodyConstraint {
        translation: [AxisMotion::Fixed, AxisMotion::Fixed, AxisMotion::Free],
        rotation: [AxisMotion::Fixed, AxisMotion::Fixed, AxisMotion::Fixed],
    };
    // mirror planes (sector): group the free nodes by plane normal
    let mut planes: Vec<([f64; 3], Vec<u32>)> = Vec::new();
    for (n, nv) in balloon.mesh.mirror_normal.iter().enumerate() {
        if let Some(nv) = nv
            && balloon.model.node_body[n] == crate::model::NO_BODY
        {
            match planes.iter_mut().find(|(p, _)| p == nv) {
                Some((_, v)) => v.push(n as u32),
                None => planes.push((*nv, vec![n as u32])),
            }
        }
    }
    for (nv, nodes) in planes {
        sim.constraints.mirror(&nodes, nv, [0.0; 3]);
    }
    Ok((balloon, sim, sector))
}

/// The symmetric inflation's `Δp_D` must be positive: its first step ramps a *uniform* `Δp_D`
/// onto the unstrained hull (PROCEDURES.md §2), and a uniform suction (or none) has no inflated
/// equilibrium — the hull, without contact in this step, collapses through itself to an
/// inverted shape of negative volume (the 48-lobe test balloon at −1 Pa: V = −26.5 m³, and a
/// clefting test from it reported CF6 = −93%). States below zero are reached from an inflated
/// one, as the deflation procedure does (§4), e.g. the clefting test's follow-up `raise_dp_bottom`.
pub fn check_dp_bottom(dp_bottom: f64) -> Result<()> {
    if dp_bottom > 0.0 && dp_bottom.is_finite() {
        return Ok(());
    }
    Err(CoreError::BadParameter {
        field: "dp_bottom".into(),
        value: dp_bottom,
        reason: "must be > 0: the inflation ramps a uniform Δp_D on first, and a uniform suction \
                 collapses the hull through itself; reach lower pressures from an inflated state \
                 (the clefting test's follow-up, `raise_dp_bottom` / --raise-to)",
    })
}

/// Runs the symmetric inflation. A step that misses its tolerance ends the procedure with
/// `converged = false` in the summary (the state stays where the relaxation stopped); an
/// interruption or a model error is returned as an error.
pub fn inflate(
    design: &Design,
    cfg: &InflateConfig,
    observer: &mut dyn Observer,
) -> Result<Inflation> {
    let t0 = Instant::now();
    check_dp_bottom(cfg.dp_bottom)?;
    let (balloon, mut sim, sector) = prepare(design, cfg)?;
    if cfg.contact {
        sim.enable_contact_by_altitude(
            cfg.contact_gap_fraction,
            crate::contact::ContactOptions::default(),
        )?;
    }
    let pressure = HydrostaticPressure::new(
        &balloon.mesh,
        balloon.bottom,
        balloon.top,
        cfg.dp_bottom,
        0.0,
    );
    let ip = sim.add_load(Box::new(pressure), Amplitude::Constant(1.0));
    // One frame of the unstrained lobed hull before the first step (a relaxation records none
    // at its iteration 0), so a run file plays the inflation from the shape it starts from;
    // the evaluation only fills the fields the frame reports (zero stress, the film's state).
    sim.evaluate();
    sim.send_frame(observer, 0, "unstrained", 0, 0.0, None);
    let mut steps = Vec::new();
    let mut converged = true;
    let mut iterations = 0;
    let plan: Vec<String> = [
        "uniform pressure".to_string(),
        "gradient and gravity".to_string(),
    ]
    .into_iter()
    .chain((1..=cfg.hold_steps).map(|k| format!("hold {k}")))
    .collect();
    for (k, name) in plan.iter().enumerate() {
        if k == 1 {
            let full = HydrostaticPressure::new(
                &balloon.mesh,
                balloon.bottom,
                balloon.top,
                cfg.dp_bottom,
                cfg.gradient,
            );
            sim.loads[ip].load = Box::new(full);
            if cfg.gravity > 0.0 {
                sim.add_load(
                    Box::new(Gravity {
                        g: [0.0, 0.0, -cfg.gravity],
                    }),
                    Amplitude::Constant(1.0),
                );
            }
        }
        let step = Step::quasi_static(name, 1.0, cfg.relax.clone()).with_contact(cfg.contact);
        let (report, ok) = match sim.run_step(&step, observer) {
            Ok(r) => (r, true),
            Err(CoreError::NotConverged { report, .. }) => (*report, false),
            Err(e) => return Err(e),
        };
        sim.evaluate();
        iterations += report.iterations;
        steps.push(InflateStep {
            name: name.clone(),
            converged: ok && report.converged,
            iterations: report.iterations,
            residual: report.residual,
            volume_m3: shape(&balloon, &sim.state).volume_m3,
            strain_energy_j: strain_energy(&balloon, &sim).total_j,
            wall_s: report.wall_s,
            element_force_s: report.element_force_s,
            contact: report.contact,
            residual_hotspots: report.residual_hotspots,
            rigid_corrections: report.rigid_corrections,
        });
        if !(ok && report.converged) {
            converged = false;
            break;
        }
    }
    sim.evaluate();
    let forces = tendon_forces(&balloon, &sim);
    let mid = balloon.mesh.divisions / 2;
    let equator_tendon_force_n = forces
        .first()
        .and_then(|f| f.get(mid.min(f.len().saturating_sub(1))))
        .copied()
        .unwrap_or(0.0);
    let intersections = match &sector {
        Some(s) => {
            crate::contact::count_intersections(&s.replicate(&sim.state.x), &s.hull.triangles)
        }
        None => crate::contact::count_intersections(&sim.state.x, &balloon.mesh.triangles),
    };
    let summary = InflateSummary {
        design: design.name.clone(),
        symmetry: cfg.symmetry,
        shape: shape(&balloon, &sim.state),
        strain: strain_energy(&balloon, &sim),
        equator_tendon_force_n,
        cyclic_asymmetry_m: cyclic_asymmetry(&balloon, &sim.state.x),
        n_triangles: cfg.resolution.film_triangles(design.lobes),
        n_triangles_solved: balloon.mesh.triangles.len(),
        contact: cfg.contact,
        intersections,
        converged,
        iterations,
        wall_s: t0.elapsed().as_secs_f64(),
        steps,
    };
    Ok(Inflation {
        balloon,
        sim,
        sector,
        summary,
    })
}
