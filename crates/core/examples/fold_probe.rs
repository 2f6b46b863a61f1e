//! A diagnostic of the contact-on stall (docs/VALIDATION.md, stall item 20): one film folded
//! onto itself like a hairpin, its upper layer pressed onto its lower one, relaxed under each
//! vertex rule. Prints one line per case: converged or not, the relative residual, the
//! iterations, the most pairs that carried force, how low the upper layer came (in gaps), the
//! intersecting pairs, and the share of the free nodes' squared residual across the layers
//! (along z; the rest is along them). It asserts nothing: it is a probe, not a test.
//!
//!     cargo run --release -p cleft-core --example fold_probe -- [CAP] [dead]
//!
//! `CAP`: iterations per increment (default 20 000; 4 increments). `dead`: a dead load of the
//! same magnitude along −z instead of the follower pressure.
//!
//! The strip is 0.2 m wide (4 cells of h = 5 cm): 10 cells lying fixed on z = 0, `nb` cells
//! bent through a half circle of radius `nb·h/π` (1 cell: 1.6 cm; 2 cells: 3.2 cm), and 10
//! cells of upper layer lying back over the lower one at twice that radius. 60 Pa on the upper
//! layer's triangles pushes it onto the lower layer; its far edge is held where it starts, or
//! free. Film E·t = 1 kN/m, ν = 0.3, stress-free as built (the bend's chords a little slack);
//! gap 0.2 × the cells' altitude (7.1 mm), as the balloons take it.

use cleft_core::contact::{ContactOptions, VertexRule, count_intersections};
use cleft_core::{BodyLoad, ExternalLoad, LoadContext, ModelBuilder, NoObserver, Simulation};

/// The contact tests' sheet builder, follower pressure, ramp and pressed-sheet step.
#[path = "../tests/common/mod.rs"]
mod common;
use common::{Pressure, outcome, pressed_step, ramp, sheet};

/// A dead load along −z on the listed triangles: `p·A₀/3` on each corner, `A₀ = h²/2` the
/// reference area of this probe's triangles.
struct DeadLoad {
    p: f64,
    area0: f64,
    tris: Vec<[u32; 3]>,
}

impl ExternalLoad for DeadLoad {
    fn name(&self) -> &str {
        "probe dead load"
    }
    fn add_forces(
        &mut self,
        ctx: &LoadContext<'_>,
        _x: &[[f64; 3]],
        f: &mut [[f64; 3]],
        _body: &mut [BodyLoad],
    ) {
        let fz = -self.p * ctx.factor * self.area0 / 3.0;
        for t in &self.tris {
            for &i in t {
                f[i as usize][2] += fz;
            }
        }
    }
}

/// nu cells along u (h each): 10 lower, nb in the bend, the rest upper.
fn run(rule: VertexRule, far_edge_held: bool, nb: usize, cap: u64, dead: bool) {
    let h = 0.05;
    let (n_low, n_up, nv) = (10usize, 10usize, 4usize);
    let nu = n_low + nb + n_up;
    let l1 = n_low as f64 * h;
    let arc = nb as f64 * h;
    let r = arc / std::f64::consts::PI;
    let gap = 0.2 * h / 2f64.sqrt();
    let map = |u: f64, v: f64| -> [f64; 3] {
        if u <= l1 {
            [u, v, 0.0]
        } else if u <= l1 + arc {
            let ph = (u - l1) / r;
            [l1 + r * ph.sin(), v, r - r * ph.cos()]
        } else {
            [l1 - (u - l1 - arc), v, 2.0 * r]
        }
    };
    let mut b = ModelBuilder::new();
    let (ids, tris) = sheet(&mut b, nu, nv, h, 1.0, map);
    let id = |i: usize, j: usize| j * (nu + 1) + i;
    // `sheet` makes two triangles per cell, cell (i, j) at 2·(j·nu + i)
    let upper_tris: Vec<[u32; 3]> = tris
        .iter()
        .enumerate()
        .filter(|(t, _)| (t / 2) % nu >= n_low + nb)
        .map(|(_, t)| *t)
        .collect();
    let lower: Vec<u32> = (0..=nv)
        .flat_map(|j| (0..=n_low).map(move |i| (i, j)))
        .map(|(i, j)| ids[id(i, j)])
        .collect();
    let far: Vec<u32> = (0..=nv).map(|j| ids[id(nu, j)]).collect();
    let mut sim = Simulation::new(b.build().unwrap());
    sim.constraints.fix_all(&lower, &sim.state);
    if far_edge_held {
        sim.constraints.fix_all(&far, &sim.state);
    }
    let load: Box<dyn ExternalLoad> = if dead {
        Box::new(DeadLoad {
            p: 60.0,
            area0: 0.5 * h * h,
            tris: upper_tris.clone(),
        })
    } else {
        // the upper layer lies upside down (its normals point down): −p pushes it down
        Box::new(Pressure {
            p: -60.0,
            tris: upper_tris.clone(),
        })
    };
    sim.add_load(load, ramp());
    let opts = ContactOptions {
        vertex_rule: rule,
        ..ContactOptions::default()
    };
    sim.enable_contact(gap, opts).unwrap();
    let out = sim.run_step(&pressed_step(cap), &mut NoObserver);
    let (conv, res, it, pairs) = outcome(&out);
    let low = upper_tris
        .iter()
        .flatten()
        .map(|&i| sim.state.x[i as usize][2])
        .fold(f64::INFINITY, f64::min);
    let xint = count_intersections(&sim.state.x, &sim.model.triangles.nodes);
    // Where the out-of-balance force sits at the end (the last residual's forces: film, load
    // and contact): across the layers (z) or along them (x, y), over the free nodes.
    let mut held = vec![false; sim.model.n_nodes()];
    for &i in lower
        .iter()
        .chain(if far_edge_held { &far[..] } else { &[][..] })
    {
        held[i as usize] = true;
    }
    let (mut rz, mut rxy) = (0.0, 0.0);
    for (a, (fe, fi)) in sim.fields.f_ext.iter().zip(&sim.fields.f_int).enumerate() {
        if !held[a] {
            rz += (fe[2] - fi[2]).powi(2);
            rxy += (fe[0] - fi[0]).powi(2) + (fe[1] - fi[1]).powi(2);
        }
    }
    let share_z = rz / (rz + rxy).max(1e-300);
    println!(
        "dead {dead} rule {:?} far_held {far_edge_held} nb {nb} r {:.4} gap {:.4}: converged {conv} residual {res:.2e} iterations {it} pairs {pairs:?} lowest upper z {low:.4} ({:.2} gaps) intersections {xint} residual² across the layers {:.0}%",
        rule,
        r,
        gap,
        low / gap,
        100.0 * share_z
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cap = args.first().and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let dead = args.iter().any(|a| a == "dead");
    for nb in [1, 2] {
        for held in [true, false] {
            for rule in [VertexRule::Ownership, VertexRule::InclusionExclusion] {
                run(rule, held, nb, cap, dead);
            }
        }
    }
}
