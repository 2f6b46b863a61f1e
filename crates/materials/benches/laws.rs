//! ns per evaluation of each film law (issue 2 item 6). Run with
//! `cargo bench -p cleft-materials --bench laws -- --warm-up-time 1 --measurement-time 3`.
//! Each benchmark evaluates a fixed set of 64 strains of its state (so branch prediction sees a
//! realistic mix of angles) and reports the time per 64 calls; divide by 64 for one call.

use cleft_materials::{
    FilmLaw, FilmState, LawInput, MembraneLaw, Orthotropic, StrainHistory, Voigt,
    WrinklingCriterion,
};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

fn strains(e1: f64, e2: f64) -> Vec<Voigt> {
    (0..64)
        .map(|k| {
            let phi = k as f64 * std::f64::consts::PI / 64.0 + 0.01;
            let (s, c) = phi.sin_cos();
            [
                e1 * c * c + e2 * s * s,
                e1 * s * s + e2 * c * c,
                2.0 * (e1 - e2) * s * c,
            ]
        })
        .collect()
}

fn bench_law(
    c: &mut Criterion,
    name: &str,
    law: &FilmLaw,
    strains: &[Voigt],
    history: &StrainHistory,
    want: FilmState,
) {
    for e in strains {
        assert_eq!(
            law.respond(&LawInput {
                strain: *e,
                time: 3600.0,
                history
            })
            .state,
            want,
            "{name}: wrong state"
        );
    }
    let mut g = c.benchmark_group("film_law");
    g.throughput(Throughput::Elements(strains.len() as u64));
    g.bench_function(name, |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for e in strains {
                acc += law
                    .respond(black_box(&LawInput {
                        strain: *e,
                        time: 3600.0,
                        history,
                    }))
                    .stress[0];
            }
            acc
        })
    });
    g.finish();
}

fn laws(c: &mut Criterion) {
    let h = StrainHistory::default();
    let iso = FilmLaw::isotropic(250e6, 0.678);
    bench_law(
        c,
        "isotropic_taut",
        &iso,
        &strains(1e-3, 5e-4),
        &h,
        FilmState::Taut,
    );
    bench_law(
        c,
        "miller_hedgepeth",
        &iso,
        &strains(1e-3, -2e-3),
        &h,
        FilmState::Wrinkled,
    );
    let ortho = Orthotropic::from_engineering(300e6, 200e6, 0.5, 60e6).unwrap();
    let ki = FilmLaw::kang_im(ortho, WrinklingCriterion::Mixed);
    bench_law(
        c,
        "kang_im_wrinkled",
        &ki,
        &strains(1e-3, -2e-3),
        &h,
        FilmState::Wrinkled,
    );
    let sf = FilmLaw::sf420(293.0);
    bench_law(
        c,
        "sf420_taut",
        &sf,
        &strains(0.05, 0.03),
        &h,
        FilmState::Taut,
    );
    bench_law(
        c,
        "sf420_wrinkled",
        &sf,
        &strains(0.05, -0.06),
        &h,
        FilmState::Wrinkled,
    );
    let mut two = StrainHistory {
        count: 2,
        ..Default::default()
    };
    two.start_time[1] = 1800.0;
    two.start_strain[1] = [0.02, -0.03, 0.01];
    bench_law(
        c,
        "sf420_wrinkled_two_increments",
        &sf,
        &strains(0.05, -0.06),
        &two,
        FilmState::Wrinkled,
    );
    let sep = FilmLaw::Sf420(Box::new(
        cleft_materials::Sf420Film::new(293.0)
            .with_superposition(cleft_materials::sf420::Superposition::Separate),
    ));
    bench_law(
        c,
        "sf420_separate_two_increments",
        &sep,
        &strains(0.05, -0.06),
        &two,
        FilmState::Wrinkled,
    );
}

criterion_group!(benches, laws);
criterion_main!(benches);
