//! Explicit loop cost: ns per film triangle per time step on the Wong–Pellegrino sheet
//! (isotropic wrinkling law, bulk viscosity on), at ~2 000 and ~20 000 triangles.
//! Run: `cargo bench -p cleft-core --bench explicit`.

use cleft_core::procedure::shear::{ShearConfig, ShearMethod, rectangle_model};
use cleft_core::{Amplitude, ExplicitSettings, NoObserver, Simulation, Step};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("explicit");
    g.sample_size(10);
    for n in [2000usize, 20000] {
        let cfg = ShearConfig::isotropic(n, ShearMethod::Explicit);
        let (model, _, _) = rectangle_model(&cfg).unwrap();
        let nt = model.n_triangles();
        let top = model.node_set("top").unwrap().to_vec();
        let bottom = model.node_set("bottom").unwrap().to_vec();
        let mut sim = Simulation::new(model);
        sim.constraints.fix_all(&bottom, &sim.state);
        sim.constraints.fix(&top, [false, true, true], &sim.state);
        let a = sim.constraints.add_amplitude(Amplitude::Linear {
            t0: 0.0,
            t1: 1.0,
            a0: 0.0,
            a1: 1.0,
        });
        sim.constraints.prescribe(&top, 0, 3e-3, a, &sim.state);
        // 100 steps of the stable size per iteration of the benchmark
        let probe = sim
            .run_step(
                &Step::explicit("probe", 1e-9, ExplicitSettings::default()),
                &mut NoObserver,
            )
            .unwrap();
        let _ = probe;
        let dt = 0.8
            * cleft_core::solver::stable::stable_time_step(
                &sim.model,
                &sim.model.node_mass,
                1.0,
                0.06,
            );
        let steps = 100.0;
        g.bench_function(format!("{nt}_triangles_x100_steps"), |b| {
            b.iter(|| {
                sim.run_step(
                    &Step::explicit(
                        "b",
                        steps * dt,
                        ExplicitSettings {
                            frames: 1,
                            ..Default::default()
                        },
                    ),
                    &mut NoObserver,
                )
                .unwrap();
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
