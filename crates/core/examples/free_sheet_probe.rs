//! A diagnostic of the contact-on stall (docs/VALIDATION.md, stall items 15 and 21): a free,
//! stress-free 1 × 1 m sheet (8 × 8 cells) starting 1.5 gaps above a fixed 1.3 × 1.3 m sheet
//! (13 × 13 cells), gap 1 cm, 60 Pa follower pressure ramped onto it in four increments, under
//! each vertex rule, with both sheets' nodes contact vertices (two-sided, the default) and with
//! the fixed sheet's nodes left out (one-sided). Prints one line per case: converged or not,
//! the relative residual, the iterations, the net contact force over the sum of its norms
//! (Newton's third law: round-off), the contact force on the free sheet against the pressure's
//! resultant (60 N at the full load; a step that misses its tolerance stops before it), its
//! lowest z, its x extent (0 … 1 m when built) and the intersecting
//! pairs. It asserts nothing: it is a probe, not a test (the one-sided case is the test
//! `a_free_sheets_pressure_reaches_the_fixed_sheet_as_the_frames_contact_forces`).
//!
//!     cargo run --release -p cleft-core --example free_sheet_probe -- [CAP]
//!
//! `CAP`: iterations per increment (default 20 000).

use cleft_core::contact::{ContactOptions, VertexRule, count_intersections};
use cleft_core::{ModelBuilder, NoObserver, Simulation};

#[path = "../tests/common/mod.rs"]
mod common;
use common::{Pressure, outcome, pressed_step, ramp, sheet};

const GAP: f64 = 0.01;

fn run(rule: VertexRule, one_sided: bool, cap: u64) {
    let mut b = ModelBuilder::new();
    let (lower, _) = sheet(&mut b, 13, 13, 0.1, 1.0, |u, v| [u - 0.15, v - 0.15, 0.0]);
    let (upper, upper_tris) = sheet(&mut b, 8, 8, 0.125, 1.0, |u, v| [u, v, 1.5 * GAP]);
    let mut sim = Simulation::new(b.build().unwrap());
    sim.constraints.fix_all(&lower, &sim.state);
    sim.add_load(
        Box::new(Pressure {
            p: 60.0,
            tris: upper_tris.clone(),
        }),
        ramp(),
    );
    let opts = ContactOptions {
        vertex_rule: rule,
        ..ContactOptions::default()
    };
    sim.enable_contact(GAP, opts).unwrap();
    if one_sided {
        let mut excluded = vec![false; sim.model.n_nodes()];
        for &i in &lower {
            excluded[i as usize] = true;
        }
        let stage = sim.contact.as_mut().unwrap();
        stage.contact_mut().set_node_excluded(&excluded).unwrap();
    }
    let out = sim.run_step(&pressed_step(cap), &mut NoObserver);
    let (conv, res, it, _) = outcome(&out);
    sim.evaluate();
    let fc = sim.contact.as_ref().unwrap().forces().to_vec();
    let norm: f64 = fc
        .iter()
        .map(|f| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt())
        .sum();
    let net: Vec<f64> = (0..3).map(|k| fc.iter().map(|f| f[k]).sum()).collect();
    let lift: f64 = upper.iter().map(|&i| fc[i as usize][2]).sum();
    // the pressure's resultant at the load factor reached (a step that misses its tolerance
    // stops within its increment, before the full 60 Pa)
    let load: f64 = -upper
        .iter()
        .map(|&i| sim.fields.f_ext[i as usize][2])
        .sum::<f64>();
    let low = upper_tris
        .iter()
        .flatten()
        .map(|&i| sim.state.x[i as usize][2])
        .fold(f64::INFINITY, f64::min);
    let xs: Vec<f64> = upper.iter().map(|&i| sim.state.x[i as usize][0]).collect();
    let (x0, x1) = xs
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    println!(
        "rule {rule:?} one_sided {one_sided}: converged {conv} residual {res:.2e} iterations {it} net/Σ|f| {:.2e} contact force on the sheet {lift:.3} N, pressure on it {load:.3} N, lowest z {low:.5} x {x0:.4}…{x1:.4} intersections {}",
        (net[0].powi(2) + net[1].powi(2) + net[2].powi(2)).sqrt() / norm.max(1e-300),
        count_intersections(&sim.state.x, &sim.model.triangles.nodes)
    );
}

fn main() {
    let cap = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20_000);
    for one_sided in [false, true] {
        for rule in [VertexRule::Ownership, VertexRule::InclusionExclusion] {
            run(rule, one_sided, cap);
        }
    }
}
