//! Self-contact in the solver (issue 5, item 4): a pressurised sheet pushed onto a fixed
//! sheet, a membrane strip folded flat onto itself by a moving edge, and a sheet sliding
//! across another. Each run with contact ends with no intersecting pair of film triangles
//! (the exact check `contact::count_intersections`), and the same run with contact off ends
//! with intersections, so the check can fail. And the contact forces the frames carry
//! (`Frame::contact_force`, the VTU field `contact_force`): on a free sheet at rest they are
//! the pressure's resultant.

use cleft_core::contact::{ContactOptions, count_intersections};
use cleft_core::{
    Amplitude, ExplicitSettings, Gravity, Model, ModelBuilder, NoObserver, RelaxSettings,
    Simulation, Step, StepReport,
};

mod common;
use common::{Pressure, boundary, film, ramp, sheet};

/// Contact gap of every test: 1 cm, a quarter of the smallest triangle altitude (≈ 3.5 cm).
const GAP: f64 = 0.01;

fn intersections(sim: &Simulation) -> usize {
    count_intersections(&sim.state.x, &sim.model.triangles.nodes)
}

fn relax_settings() -> RelaxSettings {
    RelaxSettings {
        increments: 4,
        max_iterations: 100_000,
        ..RelaxSettings::default()
    }
}

/// The lower sheet (1.3 × 1.3 m, cells 0.1, z = 0, fully fixed) and a 1 × 1 m upper sheet
/// (cells 0.125, prestretched 0.5 %, boundary 5 cm above) shifted in x by `shift`.
fn two_sheets(shift: f64) -> (Model, Vec<u32>, Vec<u32>, Vec<[u32; 3]>) {
    let mut b = ModelBuilder::new();
    let (lower, _) = sheet(&mut b, 13, 13, 0.1, 1.0, |u, v| [u - 0.15, v - 0.15, 0.0]);
    let (upper, upper_tris) = sheet(&mut b, 8, 8, 0.125, 1.0 / 1.005, |u, v| {
        [u + shift, v, 0.05]
    });
    let frame = boundary(&upper, 8, 8);
    (b.build().unwrap(), lower, frame, upper_tris)
}

/// Lowest z of the upper sheet's nodes.
fn lowest(sim: &Simulation, upper_tris: &[[u32; 3]]) -> f64 {
    upper_tris
        .iter()
        .flatten()
        .map(|&i| sim.state.x[i as usize][2])
        .fold(f64::INFINITY, f64::min)
}

/// 60 Pa on `tris`, ramped linearly over the step (t 0 → 1).
fn add_pressure(sim: &mut Simulation, tris: &[[u32; 3]]) {
    sim.add_load(
        Box::new(Pressure {
            p: 60.0,
            tris: tris.to_vec(),
        }),
        ramp(),
    );
}

/// Pressure 60 Pa ramped on the upper sheet, quasi-static.
fn pressed(contact: bool) -> (Simulation, StepReport, f64) {
    pressed_with(contact, ContactOptions::default())
}

/// [`pressed`] with the contact options given.
fn pressed_with(contact: bool, opts: ContactOptions) -> (Simulation, StepReport, f64) {
    let (model, lower, frame, upper_tris) = two_sheets(0.0);
    let mut sim = Simulation::new(model);
    sim.constraints.fix_all(&lower, &sim.state);
    sim.constraints.fix_all(&frame, &sim.state);
    add_pressure(&mut sim, &upper_tris);
    sim.enable_contact(GAP, opts).unwrap();
    let step = Step::quasi_static("press", 1.0, relax_settings()).with_contact(contact);
    let report = sim.run_step(&step, &mut NoObserver).unwrap();
    let low = lowest(&sim, &upper_tris);
    (sim, report, low)
}

#[test]
fn pressurised_sheet_rests_on_a_fixed_sheet() {
    // Without contact the sheet bulges through the lower one. Hencky's clamped circular
    // membrane, centre sag w₀ = 0.662·a·(p a/(E t))^(1/3) (ν = 0.3), bounds the square's sag:
    // between the inscribed circle (a = 0.5 m: 0.103 m) and the circumscribed one
    // (a = 0.707 m: 0.163 m), for p = 60 Pa, E·t = 1 kN/m — far more than the 5 cm to the
    // lower sheet.
    let (off, r_off, low_off) = pressed(false);
    assert!(r_off.converged);
    let hencky = |a: f64| 0.662 * a * (60.0 * a / 1000.0f64).powf(1.0 / 3.0);
    let sag = 0.05 - low_off;
    assert!(
        sag > 0.95 * hencky(0.5) && sag < hencky(0.5f64.sqrt()),
        "sag without contact {sag} vs Hencky {} … {}",
        hencky(0.5),
        hencky(0.5f64.sqrt())
    );
    assert!(intersections(&off) > 0);
    let c = r_off.contact.unwrap();
    assert!(!c.on && c.evaluations == 0 && off.energies.contact == 0.0);

    let (on, r_on, low_on) = pressed(true);
    assert!(r_on.converged, "{r_on:?}");
    assert_eq!(intersections(&on), 0);
    // It rests on the lower sheet, within the gap (penalty penetration < gap).
    assert!(
        low_on > 0.0 && low_on < GAP,
        "lowest z with contact {low_on}"
    );
    let c = r_on.contact.unwrap();
    assert!(
        c.on && c.active_pairs > 10 && c.max_penetration < GAP,
        "{c:?}"
    );
    assert!(on.energies.contact > 0.0 && (on.energies.contact - c.energy).abs() == 0.0);
    // The stage timers are parts of the step's wall time (reset at the step's start, so a
    // timer carried over from an earlier step or counted twice would exceed it).
    for r in [&r_off, &r_on] {
        let contact_s = r.contact.map_or(0.0, |c| c.time_s);
        assert!(
            r.element_force_s > 0.0 && r.element_force_s + contact_s <= r.wall_s,
            "element {} s + contact {contact_s} s vs wall {} s",
            r.element_force_s,
            r.wall_s
        );
    }
}

#[test]
fn inclusion_exclusion_holds_the_pressed_sheet_where_ownership_does() {
    // Flat film on flat film: both rules count each pressed vertex once (the
    // Euler-characteristic weights sum to one wherever its closest point lies), so the sheet
    // comes to rest at the same height, within the gap, without passing through.
    let ie = ContactOptions {
        vertex_rule: cleft_core::contact::VertexRule::InclusionExclusion,
        ..ContactOptions::default()
    };
    let (sim, r, low) = pressed_with(true, ie);
    assert!(r.converged, "{r:?}");
    assert_eq!(intersections(&sim), 0);
    assert!(low > 0.0 && low < GAP, "lowest z {low}");
    let (_, _, low_own) = pressed(true);
    assert!(
        (low - low_own).abs() < 0.02 * GAP,
        "rest height {low} (inclusion–exclusion) vs {low_own} (ownership)"
    );
}

#[test]
fn sheet_slides_across_another() {
    // The pressed sheet's frame is then dragged 0.3 m along x (quasi-static, 6 increments):
    // the sheet slides across the lower one (frictionless).
    let run = |contact: bool| {
        let (model, lower, frame, upper_tris) = two_sheets(0.0);
        let mut sim = Simulation::new(model);
        sim.constraints.fix_all(&lower, &sim.state);
        sim.constraints.fix_all(&frame, &sim.state);
        add_pressure(&mut sim, &upper_tris);
        sim.enable_contact(GAP, ContactOptions::default()).unwrap();
        let press = Step::quasi_static("press", 1.0, relax_settings()).with_contact(contact);
        sim.run_step(&press, &mut NoObserver).unwrap();
        let x_before: f64 = upper_tris
            .iter()
            .flatten()
            .map(|&i| sim.state.x[i as usize][0])
            .sum();
        let a = sim.constraints.add_amplitude(Amplitude::Linear {
            t0: 1.0,
            t1: 2.0,
            a0: 0.0,
            a1: 1.0,
        });
        sim.constraints.prescribe(&frame, 0, 0.3, a, &sim.state);
        let slide = Step::quasi_static(
            "slide",
            1.0,
            RelaxSettings {
                increments: 6,
                ..relax_settings()
            },
        )
        .with_contact(contact);
        let report = sim.run_step(&slide, &mut NoObserver).unwrap();
        let x_after: f64 = upper_tris
            .iter()
            .flatten()
            .map(|&i| sim.state.x[i as usize][0])
            .sum();
        let mean_shift = (x_after - x_before) / (3 * upper_tris.len()) as f64;
        (
            intersections(&sim),
            report,
            mean_shift,
            lowest(&sim, &upper_tris),
        )
    };
    let (n_off, _, _, low_off) = run(false);
    assert!(n_off > 0 && low_off < -0.05, "{n_off} {low_off}");
    let (n_on, r, shift, low) = run(true);
    assert_eq!(n_on, 0);
    assert!(r.converged);
    // The whole sheet moved with its frame (0.3 m; the film follows within its stretch).
    assert!((shift - 0.3).abs() < 0.03, "mean shift {shift}");
    assert!(low > 0.0 && low < GAP, "lowest z {low}");
    let c = r.contact.unwrap();
    assert!(c.on && c.active_pairs > 10 && c.list_builds > 1, "{c:?}");
}

#[test]
fn strip_folded_flat_onto_itself_by_a_moving_edge() {
    // A 1 m × 0.2 m strip (cells 5 cm) lying on z = 0: its first half is held on the ground,
    // its far edge is carried over the top (half circle of radius 0.35 m about x = 0.5) to
    // x = 0.15, z = 3·gap, so the second half folds back over the first with 0.15 m of slack,
    // which gravity drapes onto the first half (explicit dynamics, 0.6 s). Without contact it
    // falls through the first half.
    let run = |contact: bool| {
        let mut b = ModelBuilder::new();
        let (ids, _) = sheet(&mut b, 20, 4, 0.05, 1.0, |u, v| [u, v, 0.0]);
        let model = b.build().unwrap();
        let node = |i: usize, j: usize| ids[j * 21 + i];
        let held: Vec<u32> = (0..=10)
            .flat_map(|i| (0..=4).map(move |j| (i, j)))
            .map(|(i, j)| node(i, j))
            .collect();
        let edge: Vec<u32> = (0..=4).map(|j| node(20, j)).collect();
        let mut sim = Simulation::new(model);
        sim.constraints.fix_all(&held, &sim.state);
        // Edge path: x = 0.5 + R cos θ − …, piecewise linear in time through points of the
        // arc, so x and z are two tables of the same times.
        let n = 16;
        let (mut tx, mut tz) = (Vec::new(), Vec::new());
        for k in 0..=n {
            let th = std::f64::consts::PI * k as f64 / n as f64;
            let t = 0.3 * k as f64 / n as f64;
            // From (1, 0) over the top to (0.15, 3·gap): centre (0.575, 0), radius 0.425,
            // then lowered onto the end height.
            let x = 0.575 + 0.425 * th.cos();
            let z = 0.425 * th.sin() + 3.0 * GAP * (k as f64 / n as f64);
            tx.push([t, x - 1.0]);
            tz.push([t, z]);
        }
        let ax = sim.constraints.add_amplitude(Amplitude::Table(tx));
        let az = sim.constraints.add_amplitude(Amplitude::Table(tz));
        sim.constraints.prescribe(&edge, 0, 1.0, ax, &sim.state);
        sim.constraints.prescribe(&edge, 2, 1.0, az, &sim.state);
        sim.constraints.fix(&edge, [false, true, false], &sim.state);
        sim.add_load(Box::new(Gravity::default()), Amplitude::Constant(1.0));
        sim.enable_contact(GAP, ContactOptions::default()).unwrap();
        let step = Step::explicit("fold", 0.6, ExplicitSettings::default()).with_contact(contact);
        let report = sim.run_step(&step, &mut NoObserver).unwrap();
        let free: Vec<u32> = (12..20)
            .flat_map(|i| (0..=4).map(move |j| (i, j)))
            .map(|(i, j)| node(i, j))
            .collect();
        let low = free
            .iter()
            .map(|&i| sim.state.x[i as usize][2])
            .fold(f64::INFINITY, f64::min);
        let x_edge = sim.state.x[edge[0] as usize][0];
        (intersections(&sim), report, low, x_edge)
    };
    let (n_off, _, low_off, _) = run(false);
    assert!(n_off > 0 && low_off < -0.02, "{n_off} {low_off}");
    let (n_on, r, low, x_edge) = run(true);
    assert!((x_edge - 0.15).abs() < 1e-9, "edge ended at x = {x_edge}");
    assert_eq!(n_on, 0, "lowest z of the folded half {low}");
    // The folded half lies on the first one: above it, within a few gaps.
    assert!(low > 0.0 && low < 3.0 * GAP, "lowest z {low}");
    let c = r.contact.unwrap();
    assert!(c.on && c.max_active_pairs > 10, "{c:?}");
}

/// How the gap is chosen in [`pressed_with_sliver`].
#[derive(Clone, Copy, Debug)]
enum GapRule {
    /// One gap, 0.2 × the smallest altitude of the whole mesh.
    Uniform,
    /// 0.2 × the smallest altitude round each node (`enable_contact_by_altitude`).
    PerNode,
}

/// The pressed sheets of [`pressed`] plus one small fixed triangle far away (altitude 5 mm, as
/// the slivers at a balloon's fittings), which sets a uniform gap of 1 mm.
fn pressed_with_sliver(rule: GapRule) -> (Simulation, StepReport, f64) {
    let mut b = ModelBuilder::new();
    let (lower, _) = sheet(&mut b, 13, 13, 0.1, 1.0, |u, v| [u - 0.15, v - 0.15, 0.0]);
    let (upper, upper_tris) = sheet(&mut b, 8, 8, 0.125, 1.0 / 1.005, |u, v| [u, v, 0.05]);
    let f = b.add_film(film());
    let sliver = [[5.0, 5.0, 0.0], [5.1, 5.0, 0.0], [5.05, 5.005, 0.0]];
    let s = sliver.map(|p| b.add_node(p));
    b.add_triangle(s, sliver.map(|p| [p[0], p[1]]), f);
    let model = b.build().unwrap();
    let h_min = model
        .triangles
        .height
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    assert!((h_min - 0.005).abs() < 1e-4, "sliver altitude {h_min}");
    let mut sim = Simulation::new(model);
    sim.constraints.fix_all(&lower, &sim.state);
    sim.constraints.fix_all(&boundary(&upper, 8, 8), &sim.state);
    sim.constraints.fix_all(&s, &sim.state);
    add_pressure(&mut sim, &upper_tris);
    match rule {
        GapRule::Uniform => sim.enable_contact(0.2 * h_min, ContactOptions::default()),
        GapRule::PerNode => sim.enable_contact_by_altitude(0.2, ContactOptions::default()),
    }
    .unwrap();
    let step = Step::quasi_static("press", 1.0, relax_settings());
    let report = sim.run_step(&step, &mut NoObserver).unwrap();
    let low = lowest(&sim, &upper_tris);
    (sim, report, low)
}

#[test]
fn node_gaps_hold_a_pressed_sheet_that_a_gap_set_by_one_small_triangle_lets_through() {
    // Regression (issue 6, nasa-b1 at thesis resolution with contact on ended with 558
    // intersecting pairs): one gap for the whole mesh is set by its smallest triangle, here
    // 1 mm; the mass-scaled penalty k = 0.05·m cannot hold 60 Pa on 0.125 m cells within 2 mm,
    // so the pressed sheet goes through the lower one. With a gap per node (0.2 × the
    // altitudes round it: ≈ 14 mm between the two sheets) it rests on it.
    let (uni, _, low_uni) = pressed_with_sliver(GapRule::Uniform);
    let (per, r_per, low_per) = pressed_with_sliver(GapRule::PerNode);
    let n_uni = intersections(&uni);
    let n_per = intersections(&per);
    eprintln!(
        "uniform gap: {n_uni} intersections, lowest z {low_uni:.4}; node gaps: {n_per}, {low_per:.4}"
    );
    assert!(
        n_uni > 0,
        "uniform 1 mm gap: lowest z {low_uni}, no intersection"
    );
    assert!(r_per.converged, "{r_per:?}");
    assert_eq!(n_per, 0, "node gaps: lowest z {low_per}");
    let c = r_per.contact.unwrap();
    let gaps = per.contact.as_ref().unwrap().contact().node_gaps().to_vec();
    // The pair gap between the sheets: the smaller, the lower sheet's 0.2·0.1/√2.
    let g_pair = 0.2 * 0.1 / 2f64.sqrt();
    assert!(
        (gaps[0] - g_pair).abs() < 1e-12,
        "corner node gap {}",
        gaps[0]
    );
    assert!(low_per > 0.0 && low_per < g_pair, "lowest z {low_per}");
    assert!(c.max_penetration < g_pair, "{c:?}");
}

/// The last frame's contact forces (copied), and how many frames came.
#[derive(Default)]
struct LastContactForces {
    forces: Option<Vec<[f64; 3]>>,
    frames: usize,
}

impl cleft_core::Observer for LastContactForces {
    fn on_frame(&mut self, frame: &cleft_core::Frame<'_>) {
        self.forces = frame.contact_force.map(<[_]>::to_vec);
        self.frames += 1;
    }
}

#[test]
fn a_free_sheets_pressure_reaches_the_fixed_sheet_as_the_frames_contact_forces() {
    // A free 1 × 1 m sheet (no node held) 1.5 gaps above the fixed lower sheet, 60 Pa on it:
    // at rest, Newton's third law makes the contact forces sum to zero over all nodes, and the
    // contact alone holds the sheet up, so on its nodes they sum to the pressure's resultant,
    // p·A with A the sheet's area at rest (an independent number: the load's own formula is
    // not used). The frames carry these forces to the observers and to the VTU files.
    // The fixed sheet's nodes are no contact vertices (one-sided contact): with them, this
    // stress-free sheet does not settle (docs/VALIDATION.md, stall item 15).
    let mut b = ModelBuilder::new();
    let (lower, _) = sheet(&mut b, 13, 13, 0.1, 1.0, |u, v| [u - 0.15, v - 0.15, 0.0]);
    let (upper, upper_tris) = sheet(&mut b, 8, 8, 0.125, 1.0, |u, v| [u, v, 1.5 * GAP]);
    let mut sim = Simulation::new(b.build().unwrap());
    sim.constraints.fix_all(&lower, &sim.state);
    add_pressure(&mut sim, &upper_tris);
    sim.enable_contact(GAP, ContactOptions::default()).unwrap();
    let mut excluded = vec![false; sim.model.n_nodes()];
    for &i in &lower {
        excluded[i as usize] = true;
    }
    let stage = sim.contact.as_mut().unwrap();
    stage.contact_mut().set_node_excluded(&excluded).unwrap();
    let tmp = tempfile::TempDir::with_prefix("cleft-contact-force-").unwrap();
    let mut rec = cleft_core::record_observer::RecordObserver::create(
        tmp.path(),
        "press",
        &sim.model,
        cleft_core::record_observer::RecordOptions {
            mcap: false,
            ..Default::default()
        },
    )
    .unwrap();
    let mut last = LastContactForces::default();
    let step = Step::quasi_static("press", 1.0, relax_settings());
    let report = sim
        .run_step(&step, &mut cleft_core::Observers(vec![&mut last, &mut rec]))
        .unwrap();
    assert!(report.converged, "{report:?}");
    assert_eq!(intersections(&sim), 0);
    let fc = last.forces.expect("contact is on in this step");
    assert!(last.frames > 0);

    let norm_sum: f64 = fc
        .iter()
        .map(|f| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt())
        .sum();
    let total = (0..3)
        .map(|k| fc.iter().map(|f| f[k]).sum::<f64>())
        .collect::<Vec<_>>();
    assert!(
        total.iter().all(|t| t.abs() <= 1e-9 * norm_sum),
        "contact forces sum to {total:?} (Σ|f| = {norm_sum})"
    );

    // The pressure's resultant is p times the sheet's vector area ½ Σ (b − a) × (c − a) (it
    // rests a few mm out of plane, so this is not quite the plane area).
    let x = &sim.state.x;
    let mut area = [0.0; 3];
    for t in &upper_tris {
        let [a, b, c] = t.map(|i| x[i as usize]);
        let (u, v) = (
            [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
            [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
        );
        area[0] += 0.5 * (u[1] * v[2] - u[2] * v[1]);
        area[1] += 0.5 * (u[2] * v[0] - u[0] * v[2]);
        area[2] += 0.5 * (u[0] * v[1] - u[1] * v[0]);
    }
    let lift: [f64; 3] =
        std::array::from_fn(|k| upper.iter().map(|&i| fc[i as usize][k]).sum::<f64>());
    for k in 0..3 {
        assert!(
            (lift[k] - 60.0 * area[k]).abs() <= 1e-5 * 60.0 * area[2],
            "contact force on the sheet {lift:?} N vs p·A = {:?} N",
            area.map(|a| 60.0 * a)
        );
    }
    let low = lowest(&sim, &upper_tris);
    assert!(low > 0.0 && low < GAP, "lowest z {low}");

    // The VTU frames carry the field.
    rec.finish(true, "").unwrap();
    let vtu = std::fs::read_dir(tmp.path())
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "vtu"))
        .max()
        .expect("a VTU frame");
    let text = std::fs::read_to_string(&vtu).unwrap();
    assert!(
        text.contains("Name=\"contact_force\""),
        "{} has no contact_force field",
        vtu.display()
    );
}
