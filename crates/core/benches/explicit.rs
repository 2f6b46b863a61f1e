//! Solver loop cost: ns per film triangle per explicit time step and per quasi-static (kinetic
//! damping) iteration on the Wong–Pellegrino sheet (isotropic wrinkling law; bulk viscosity on
//! in the explicit loop), at ~2 000 and ~20 000 triangles.
//!
//! Run: `cargo bench -p cleft-core --bench explicit` (criterion, wall time, 100 steps or
//! iterations per sample).
//!
//! On a shared machine wall time is noisy; `CLEFT_BENCH_CPU=1 cargo bench -p cleft-core --bench
//! explicit` instead runs each case for a fixed count and prints wall time *and* process CPU
//! time (utime + stime from `/proc/self/stat`) per triangle and step. With `RAYON_NUM_THREADS=1`
//! the CPU figure is the serial cost of one step, the least load-sensitive number.

use cleft_core::procedure::shear::{ShearConfig, ShearMethod, rectangle_model};
use cleft_core::{Amplitude, ExplicitSettings, NoObserver, RelaxSettings, Simulation, Step};
use criterion::{Criterion, criterion_group};
use std::time::Instant;

/// The sheared sheet: bottom edge fixed, top edge moved along x by an amplitude `a(t)`.
fn sheet(n: usize, amplitude: Amplitude) -> (Simulation, usize) {
    let cfg = ShearConfig::isotropic(n, ShearMethod::Explicit);
    let (model, _, _) = rectangle_model(&cfg).unwrap();
    let nt = model.n_triangles();
    let top = model.node_set("top").unwrap().to_vec();
    let bottom = model.node_set("bottom").unwrap().to_vec();
    let mut sim = Simulation::new(model);
    sim.constraints.fix_all(&bottom, &sim.state);
    sim.constraints.fix(&top, [false, true, true], &sim.state);
    let a = sim.constraints.add_amplitude(amplitude);
    sim.constraints.prescribe(&top, 0, 3e-3, a, &sim.state);
    (sim, nt)
}

/// Explicit case: linear shear ramp over 1 s; returns the simulation and the duration of 100
/// stable steps.
fn explicit_case(n: usize) -> (Simulation, usize, f64) {
    let (mut sim, nt) = sheet(
        n,
        Amplitude::Linear {
            t0: 0.0,
            t1: 1.0,
            a0: 0.0,
            a1: 1.0,
        },
    );
    sim.run_step(
        &Step::explicit("probe", 1e-9, ExplicitSettings::default()),
        &mut NoObserver,
    )
    .unwrap();
    let dt = 0.8
        * cleft_core::solver::stable::stable_time_step(&sim.model, &sim.model.node_mass, 1.0, 0.06);
    (sim, nt, 100.0 * dt)
}

fn explicit_step(duration: f64) -> Step {
    Step::explicit(
        "b",
        duration,
        ExplicitSettings {
            frames: 1,
            ..Default::default()
        },
    )
}

/// Quasi-static case: the full 3 mm shear held constant, relaxed from the flat sheet, so the
/// iterations see the wrinkled/taut mix of the real test.
fn relax_case(n: usize) -> (Simulation, usize) {
    sheet(n, Amplitude::Constant(1.0))
}

/// A quasi-static step of exactly `iterations` kinetic-damping iterations (the tolerance is out
/// of reach, so the step ends at its cap with `NotConverged`, which is ignored).
fn relax_step(iterations: u64) -> Step {
    Step::quasi_static(
        "b",
        0.0,
        RelaxSettings {
            tolerance: 1e-300,
            max_iterations: iterations,
            ..Default::default()
        },
    )
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("explicit");
    g.sample_size(10);
    for n in [2000usize, 20000] {
        let (mut sim, nt, duration) = explicit_case(n);
        g.bench_function(format!("{nt}_triangles_x100_steps"), |b| {
            b.iter(|| {
                sim.run_step(&explicit_step(duration), &mut NoObserver)
                    .unwrap();
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("relax");
    g.sample_size(10);
    for n in [2000usize, 20000] {
        let (mut sim, nt) = relax_case(n);
        g.bench_function(format!("{nt}_triangles_x100_iterations"), |b| {
            b.iter(|| {
                let _ = sim.run_step(&relax_step(100), &mut NoObserver);
            })
        });
    }
    g.finish();
}

/// Process CPU time (user + system), s, from `/proc/self/stat` (clock ticks of 1/100 s).
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // fields after the parenthesised command name: state is field 3, utime 14, stime 15
    let rest = s.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn cpu_mode() {
    let threads = rayon::current_num_threads();
    println!("threads {threads}; ns per triangle per step (wall, process CPU)");
    for n in [2000usize, 20000] {
        let (mut sim, nt, duration) = explicit_case(n);
        let reps = (1_000_000 / nt).max(1); // ~1e8 triangle-steps
        sim.run_step(&explicit_step(duration), &mut NoObserver)
            .unwrap();
        let (w, c) = (Instant::now(), cpu_seconds());
        for _ in 0..reps {
            sim.run_step(&explicit_step(duration), &mut NoObserver)
                .unwrap();
        }
        let per = 1e9 / (reps as f64 * 100.0 * nt as f64);
        println!(
            "explicit {nt:>6} triangles: wall {:6.1}  cpu {:6.1}",
            w.elapsed().as_secs_f64() * per,
            (cpu_seconds() - c) * per
        );
        let (mut sim, nt) = relax_case(n);
        let _ = sim.run_step(&relax_step(100), &mut NoObserver);
        let (w, c) = (Instant::now(), cpu_seconds());
        for _ in 0..reps {
            let _ = sim.run_step(&relax_step(100), &mut NoObserver);
        }
        println!(
            "relax    {nt:>6} triangles: wall {:6.1}  cpu {:6.1}",
            w.elapsed().as_secs_f64() * per,
            (cpu_seconds() - c) * per
        );
    }
}

criterion_group!(benches, bench);

fn main() {
    if std::env::var_os("CLEFT_BENCH_CPU").is_some() {
        cpu_mode();
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
