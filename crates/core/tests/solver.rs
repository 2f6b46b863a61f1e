//! Solver checks: undamped explicit energy conservation, the bar-mass period, rigid bodies in
//! equilibrium, the same bits for 1 and 2 threads, and where a capped step reports its
//! residual.

use cleft_core::materials::{Cable, FilmLaw};
use cleft_core::procedure::shear::{ShearConfig, ShearMethod, run_shear};
use cleft_core::{
    Amplitude, CoreError, ExplicitSettings, FilmSection, Gravity, ModelBuilder, NoObserver,
    RESIDUAL_HOTSPOTS, RelaxSettings, RigidBody, Simulation, Step, Tendon,
};

/// A pre-stretched square membrane (boundary fixed at 1% biaxial stretch), interior nodes
/// displaced in plane and released: an undamped explicit run conserves energy.
#[test]
fn undamped_explicit_oscillation_conserves_energy() {
    let n = 8;
    let mut b = ModelBuilder::new();
    let f = b.add_film(FilmSection::new(FilmLaw::isotropic(1e9, 0.3), 1e-4, 1000.0));
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let mut boundary = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            b.add_node([i as f64 / n as f64, j as f64 / n as f64, 0.0]);
            if i == 0 || j == 0 || i == n || j == n {
                boundary.push(id(i, j));
            }
        }
    }
    for j in 0..n {
        for i in 0..n {
            let (a, bb, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            for t in [[a, bb, c], [a, c, d]] {
                let p = |k: u32| [b.node_position(k)[0], b.node_position(k)[1]];
                b.add_triangle(t, [p(t[0]), p(t[1]), p(t[2])], f);
            }
        }
    }
    let mut sim = Simulation::new(b.build().unwrap());
    for a in 0..sim.model.n_nodes() {
        let x0 = sim.model.x0[a];
        sim.state.x[a] = [1.01 * x0[0], 1.01 * x0[1], 0.0];
        let is_b = boundary.contains(&(a as u32));
        if !is_b {
            sim.state.x[a][0] +=
                2e-3 * (std::f64::consts::PI * x0[0]).sin() * (std::f64::consts::PI * x0[1]).sin();
            sim.state.x[a][2] =
                5e-3 * (std::f64::consts::PI * x0[0]).sin() * (std::f64::consts::PI * x0[1]).sin();
        }
    }
    sim.constraints.fix_all(&boundary, &sim.state);
    let u0 = sim.evaluate().strain();
    let set = ExplicitSettings {
        bulk_viscosity: 0.0,
        ..Default::default()
    };
    // c = √(E/ρ(1−ν²)) ≈ 1048 m/s: 20 ms is ~10 in-plane periods, a few out-of-plane ones
    let r = sim
        .run_step(&Step::explicit("free", 0.02, set), &mut NoObserver)
        .unwrap();
    let err = r.energy_balance_error.unwrap();
    println!(
        "energy balance error {err:e}, U0 {u0}, U end {}, KE end {}",
        r.energies.strain(),
        r.energies.kinetic
    );
    assert!(err < 0.01, "energy drift {err}");
    // and the motion was real: energy went back and forth between strain and kinetic
    assert!(r.energies.kinetic > 1e-4 * u0 || (r.energies.strain() - u0).abs() > 1e-4 * u0);
}

/// A massless bar of length 1 m and EA = 1000 N from node `a` at the origin to node `c` on
/// the x axis, which carries a point mass of 2 kg; `a` fixed.
fn bar_with_point_mass() -> (Simulation, u32, u32) {
    let mut b = ModelBuilder::new();
    let a = b.add_node([0.0, 0.0, 0.0]);
    let c = b.add_node([1.0, 0.0, 0.0]);
    let t = b.add_tendon(Tendon {
        cable: Cable { ea: 1000.0 },
        mass_per_length: 0.0,
    });
    b.add_bar([a, c], 1.0, t);
    b.add_point_mass(c, 2.0);
    let mut sim = Simulation::new(b.build().unwrap());
    sim.constraints.fix_all(&[a], &sim.state);
    (sim, a, c)
}

/// A point mass on a bar: period `2π√(mL0/EA)` and energy exchange, explicit, undamped.
#[test]
fn bar_mass_period_matches_analytic() {
    let (mut sim, _, c) = bar_with_point_mass();
    sim.constraints.fix(&[c], [false, true, true], &sim.state);
    sim.state.x[c as usize][0] = 1.01; // stretched 1%: oscillates about L0 but goes slack below
    // with no compression the motion is half a cosine in tension then free flight; check the
    // time to reach L0 = quarter period of the tensile oscillation
    let omega = (1000.0f64 / (2.0 * 1.0)).sqrt();
    let quarter = std::f64::consts::FRAC_PI_2 / omega;
    let set = ExplicitSettings {
        bulk_viscosity: 0.0,
        safety: 0.1,
        ..Default::default()
    };
    sim.run_step(&Step::explicit("q", quarter, set), &mut NoObserver)
        .unwrap();
    let x = sim.state.x[c as usize][0];
    // central differences lag by a phase of ≈ ωt·(ωΔt)²/24 = 2.6e-3 rad here: 2.6e-5 m
    assert!(
        (x - 1.0).abs() < 5e-5,
        "at a quarter period the bar is back at L0: x = {x}"
    );
    // speed = ω·0.01
    let v = sim.state.v[c as usize][0];
    assert!((v.abs() / (omega * 0.01) - 1.0).abs() < 1e-2, "v = {v}");
}

/// A rigid body of mass M hung from two vertical tendons through two tied nodes; gravity on:
/// quasi-static equilibrium stretches each bar by `Mg/(2EA)·L0`.
#[test]
fn rigid_body_hangs_on_two_bars() {
    for algorithm in cleft_core::Relaxation::ALL {
        rigid_body_hangs_on_two_bars_with(algorithm);
    }
}

fn rigid_body_hangs_on_two_bars_with(algorithm: cleft_core::Relaxation) {
    let mut b = ModelBuilder::new();
    let a0 = b.add_node([-1.0, 0.0, 2.0]);
    let a1 = b.add_node([1.0, 0.0, 2.0]);
    let t0 = b.add_node([-1.0, 0.0, 0.0]);
    let t1 = b.add_node([1.0, 0.0, 0.0]);
    let ten = b.add_tendon(Tendon {
        cable: Cable { ea: 1.0e4 },
        mass_per_length: 0.0,
    });
    b.add_bar([a0, t0], 2.0, ten);
    b.add_bar([a1, t1], 2.0, ten);
    let m = 10.0;
    let i = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    b.add_body(RigidBody::new(
        "weight",
        [0.0, 0.0, 0.0],
        m,
        i,
        vec![t0, t1],
    ));
    let mut sim = Simulation::new(b.build().unwrap());
    sim.constraints.fix_all(&[a0, a1], &sim.state);
    // one translation along x and the rotation about z are mechanisms of two vertical bars:
    // fix them
    sim.constraints.body_mut(0).translation[0] = cleft_core::AxisMotion::Fixed;
    sim.constraints.body_mut(0).translation[1] = cleft_core::AxisMotion::Fixed;
    sim.constraints.body_mut(0).rotation[2] = cleft_core::AxisMotion::Fixed;
    sim.constraints.body_mut(0).rotation[0] = cleft_core::AxisMotion::Fixed;
    sim.add_load(Box::new(Gravity::default()), Amplitude::Constant(1.0));
    let set = RelaxSettings {
        tolerance: 1e-9,
        algorithm,
        ..RelaxSettings::default()
    };
    sim.run_step(&Step::quasi_static("hang", 1.0, set), &mut NoObserver)
        .unwrap_or_else(|e| panic!("{}: {e}", algorithm.name()));
    let g = 9.80665;
    let dz = m * g / 2.0 / 1.0e4 * 2.0;
    let z = sim.state.bodies[0].position[2];
    assert!(
        (z + dz).abs() < 1e-6 * dz.max(1.0),
        "{}: body z = {z}, expected {}",
        algorithm.name(),
        -dz
    );
    for &t in &[t0, t1] {
        assert!((sim.state.x[t as usize][2] + dz).abs() < 1e-6);
    }
    assert!((sim.fields.bar[0].axial - m * g / 2.0).abs() < 1e-6 * m * g);
}

fn shear_positions(threads: usize) -> Vec<[f64; 3]> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut cfg = ShearConfig::isotropic(2400, ShearMethod::Explicit);
        cfg.schedule.segments.truncate(1);
        let (sim, _) = run_shear(&cfg, &mut NoObserver).unwrap();
        sim.state.x.clone()
    })
}

fn relax_positions(threads: usize, algorithm: cleft_core::Relaxation) -> Vec<[f64; 3]> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut cfg = ShearConfig::isotropic(2400, ShearMethod::QuasiStatic);
        cfg.relax.algorithm = algorithm;
        let (sim, _) = run_shear(&cfg, &mut NoObserver).unwrap();
        sim.state.x.clone()
    })
}

#[test]
fn one_and_two_threads_give_identical_bits() {
    let a = shear_positions(1);
    let b = shear_positions(2);
    assert!(
        a.iter()
            .zip(&b)
            .all(|(p, q)| p.iter().zip(q).all(|(u, v)| u.to_bits() == v.to_bits()))
    );
    for algorithm in [
        cleft_core::Relaxation::KineticDamping,
        cleft_core::Relaxation::Lbfgs,
    ] {
        let a = relax_positions(1, algorithm);
        let b = relax_positions(2, algorithm);
        assert!(
            a.iter()
                .zip(&b)
                .all(|(p, q)| p.iter().zip(q).all(|(u, v)| u.to_bits() == v.to_bits())),
            "{}",
            algorithm.name()
        );
    }
}

/// Stops the run at its `stop_at`-th progress call and remembers what it was told.
struct StopAfter {
    stop_at: usize,
    calls: usize,
    last_iteration: u64,
    reported: Option<(u64, bool)>,
}

impl cleft_core::Observer for StopAfter {
    fn on_progress(&mut self, iteration: u64, _progress: f64, _residual: Option<f64>) {
        self.calls += 1;
        self.last_iteration = iteration;
    }
    fn on_step_end(&mut self, report: &cleft_core::StepReport) {
        self.reported = Some((report.iterations, report.interrupted));
    }
    fn should_stop(&mut self) -> bool {
        self.calls >= self.stop_at
    }
}

/// An interrupted step says how far it got, in its error and in its report: the relaxation the
/// iteration of the progress call that stopped it; the explicit loop the time steps done (the
/// progress call comes after time step `i`, so `i + 1`). (Session 14: the message gave only the
/// step time, which a relaxation barely advances, and the explicit report claimed every time
/// step of the step.)
#[test]
fn an_interrupted_step_reports_the_iterations_it_did() {
    let build = || {
        // c hangs from the bar under gravity (free along z only): always in tension, so a
        // relaxation creeps towards an equilibrium it cannot reach at a zero tolerance.
        let (mut sim, _, c) = bar_with_point_mass();
        sim.constraints.fix(&[c], [true, true, false], &sim.state);
        sim.add_load(Box::new(Gravity::default()), Amplitude::Constant(1.0));
        sim
    };
    let explicit = Step::explicit(
        "long",
        100.0,
        ExplicitSettings {
            bulk_viscosity: 0.0,
            safety: 0.1,
            ..Default::default()
        },
    );
    let relax = RelaxSettings {
        tolerance: 1e-300, // never met (round-off): only the observer ends it
        ..RelaxSettings::default()
    };
    let quasi = Step::quasi_static("endless", 1.0, relax);
    for (step, extra) in [(explicit, 1), (quasi, 0)] {
        let mut sim = build();
        let mut obs = StopAfter {
            stop_at: 3,
            calls: 0,
            last_iteration: 0,
            reported: None,
        };
        match sim.run_step(&step, &mut obs) {
            Err(cleft_core::CoreError::Interrupted { iterations, .. }) => {
                assert!(obs.last_iteration > 0, "{}", step.name);
                assert_eq!(iterations, obs.last_iteration + extra, "{}", step.name);
                assert_eq!(obs.reported, Some((iterations, true)), "{}", step.name);
                let msg = cleft_core::CoreError::Interrupted {
                    step: step.name.clone(),
                    time: 0.0,
                    iterations,
                }
                .to_string();
                assert!(
                    msg.contains(&format!("after {iterations} iterations")),
                    "{msg}"
                );
            }
            other => panic!("{}: expected Interrupted, got {:?}", step.name, other.err()),
        }
    }
}

/// Twelve point masses of 1, 2, …, 12 kg, each at the end of its own bar (1 m along x from a
/// fixed anchor), in gravity, relaxed with a cap of 0 iterations: the step stops at rest, where
/// each mass's out-of-balance force is its weight `m·g` straight down (the bars are
/// unstretched and horizontal). So the report must list the ten heaviest, heaviest first,
/// each with `m·g` and a share `m²/Σm²` of the squared residual, at its node's position; the
/// anchors (fixed) never. A converged step lists none.
#[test]
fn a_capped_step_reports_the_nodes_that_hold_its_residual() {
    let g = 9.80665;
    let mut b = ModelBuilder::new();
    let ten = b.add_tendon(Tendon {
        cable: Cable { ea: 1000.0 },
        mass_per_length: 0.0,
    });
    let mut anchors = Vec::new();
    let mut ends = Vec::new();
    for k in 0..12 {
        let y = k as f64;
        let a = b.add_node([0.0, y, 0.0]);
        let c = b.add_node([1.0, y, 0.0]);
        b.add_bar([a, c], 1.0, ten);
        b.add_point_mass(c, (k + 1) as f64);
        anchors.push(a);
        ends.push(c);
    }
    let mut sim = Simulation::new(b.build().unwrap());
    sim.constraints.fix_all(&anchors, &sim.state);
    sim.add_load(Box::new(Gravity::default()), Amplitude::Constant(1.0));
    let set = RelaxSettings {
        max_iterations: 0,
        ..RelaxSettings::default()
    };
    let err = sim
        .run_step(&Step::quasi_static("hang", 1.0, set), &mut NoObserver)
        .unwrap_err();
    let CoreError::NotConverged { report, .. } = err else {
        panic!("{err}")
    };
    let h = &report.residual_hotspots;
    assert_eq!(h.len(), RESIDUAL_HOTSPOTS);
    let sum_m2: f64 = (1..=12).map(|m| (m * m) as f64).sum();
    for (i, spot) in h.iter().enumerate() {
        let k = 11 - i; // the 12 kg mass first
        let m = (k + 1) as f64;
        assert_eq!(spot.node, ends[k], "entry {i}");
        assert_eq!(spot.position, [1.0, k as f64, 0.0]);
        assert!(
            (spot.magnitude_n - m * g).abs() <= 1e-12 * m * g,
            "{spot:?}"
        );
        assert!(
            (spot.residual_n[2] + m * g).abs() <= 1e-12 * m * g,
            "{spot:?}"
        );
        assert_eq!([spot.residual_n[0], spot.residual_n[1]], [0.0, 0.0]);
        assert!((spot.share - m * m / sum_m2).abs() <= 1e-12, "{spot:?}");
        assert_eq!(spot.contact_n, 0.0);
    }

    // the same model relaxed to its tolerance: nothing to report
    let relaxed = RelaxSettings {
        tolerance: 1e-6,
        ..RelaxSettings::default()
    };
    let r = sim
        .run_step(
            &Step::quasi_static("hang on", 1.0, relaxed),
            &mut NoObserver,
        )
        .unwrap();
    assert!(r.converged && r.residual_hotspots.is_empty(), "{r:?}");
}

/// Regression: a quasi-static step with `frame_every = 0` panicked with a division by zero in
/// its loop (`it % frame_every`); it is a bad parameter, reported as such before the step runs.
#[test]
fn a_zero_frame_interval_is_a_bad_parameter_not_a_panic() {
    let (mut sim, _, _) = bar_with_point_mass();
    let set = RelaxSettings {
        frame_every: 0,
        ..RelaxSettings::default()
    };
    let err = sim
        .run_step(&Step::quasi_static("hold", 1.0, set), &mut NoObserver)
        .unwrap_err();
    match err {
        CoreError::BadParameter { field, .. } => {
            assert!(field.contains("frame_every"), "field: {field}")
        }
        other => panic!("expected BadParameter naming frame_every, got {other}"),
    }
}

/// A film square of 1 m in the x–z plane (E·t = 1e5 N/m, 0.1 kg/m²), stretched 1% in a rigid
/// frame (a body of 0.1 kg tying the square's edge nodes), hangs from two soft vertical tendons
/// (EA = 20 N, 1 m) at its top corners under gravity. Its slowest mode is the rigid drop of frame
/// and film together, held by `2EA/L0` = 40 N/m against the taut film's 1e5 N/m: the mode the
/// rigid-mode correction (`RelaxSettings::rigid_mode_interval`) exists for. Returns the
/// iterations, the tendons' vertical force over the weight `W` and the frame's drop over the
/// tendon stretch `W·L0/(2EA)` that equilibrium gives (the tendons stay vertical by symmetry).
fn hanging_frame(rigid_mode_interval: u64) -> (u64, f64, f64) {
    let n = 4;
    let mut b = ModelBuilder::new();
    let (e, nu, t, rho) = (1e9, 0.3, 1e-4, 1000.0);
    let f = b.add_film(FilmSection::new(FilmLaw::isotropic(e, nu), t, rho));
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let stretch = 1.01;
    let mut edge = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (x, z) = (i as f64 / n as f64, j as f64 / n as f64);
            b.add_node([stretch * x, 0.0, stretch * z]);
            if i == 0 || j == 0 || i == n || j == n {
                edge.push(id(i, j));
            }
        }
    }
    let reference = |k: u32| {
        let k = k as usize;
        [
            (k % (n + 1)) as f64 / n as f64,
            (k / (n + 1)) as f64 / n as f64,
        ]
    };
    for j in 0..n {
        for i in 0..n {
            let (a, bb, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            for tri in [[a, bb, c], [a, c, d]] {
                b.add_triangle(
                    tri,
                    [reference(tri[0]), reference(tri[1]), reference(tri[2])],
                    f,
                );
            }
        }
    }
    let ea = 20.0;
    let ten = b.add_tendon(Tendon {
        cable: Cable { ea },
        mass_per_length: 0.0,
    });
    let corners = [id(0, n), id(n, n)];
    let top = stretch;
    let anchors = [
        b.add_node([0.0, 0.0, top + 1.0]),
        b.add_node([stretch, 0.0, top + 1.0]),
    ];
    for k in 0..2 {
        b.add_bar([anchors[k], corners[k]], 1.0, ten);
    }
    let m_frame = 0.1;
    let i = [[1e-2, 0.0, 0.0], [0.0, 1e-2, 0.0], [0.0, 0.0, 1e-2]];
    b.add_body(RigidBody::new(
        "frame",
        [0.5 * stretch, 0.0, 0.5 * stretch],
        m_frame,
        i,
        edge,
    ));
    let mut sim = Simulation::new(b.build().unwrap());
    sim.constraints.fix_all(&anchors, &sim.state);
    sim.add_load(Box::new(Gravity::default()), Amplitude::Constant(1.0));
    let set = RelaxSettings {
        tolerance: 1e-8,
        rigid_mode_interval,
        ..RelaxSettings::default()
    };
    let r = sim
        .run_step(&Step::quasi_static("hang", 1.0, set), &mut NoObserver)
        .unwrap();
    let w = (rho * t * 1.0 + m_frame) * 9.80665;
    let mut lift = 0.0;
    for (k, bar) in sim.fields.bar.iter().enumerate() {
        let (a, c) = (
            sim.state.x[anchors[k] as usize],
            sim.state.x[corners[k] as usize],
        );
        let d = [a[0] - c[0], a[1] - c[1], a[2] - c[2]];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        lift += bar.axial * d[2] / l;
    }
    let drop = top - sim.state.x[corners[0] as usize][2];
    (r.iterations, lift / w, drop / (w * 1.0 / (2.0 * ea)))
}

/// The hanging frame reaches the same equilibrium with and without the rigid-mode correction
/// (the tendons carry the weight, the frame drops by their stretch), and the correction takes
/// the slow drop in fewer iterations.
#[test]
fn rigid_mode_correction_takes_a_hanging_frames_slow_drop_in_fewer_iterations() {
    let (it_plain, lift_plain, drop_plain) = hanging_frame(0);
    let (it_rigid, lift_rigid, drop_rigid) = hanging_frame(50);
    println!(
        "plain: {it_plain} iterations, lift/W {lift_plain}, drop/stretch {drop_plain}; \
         rigid modes: {it_rigid}, {lift_rigid}, {drop_rigid}"
    );
    for (lift, drop) in [(lift_plain, drop_plain), (lift_rigid, drop_rigid)] {
        assert!((lift - 1.0).abs() < 1e-6, "tendons carry {lift} W");
        assert!(
            (drop - 1.0).abs() < 1e-6,
            "frame drop {drop} of the tendon stretch"
        );
    }
    assert!(
        2 * it_rigid < it_plain,
        "rigid modes {it_rigid} iterations against {it_plain}"
    );
}
