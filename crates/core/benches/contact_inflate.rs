//! The symmetric inflation (PROCEDURES.md §2, the steps of `procedure::inflate`) with
//! self-contact off and on: wall time, iterations, contact statistics and the intersection
//! count of the end state.
//!
//! Run: `cargo bench -p cleft-core --bench contact_inflate -- [DESIGN.toml] [sector|hull]
//! [coarse|medium|thesis] [GAP_M]` (defaults: data/designs/nasa-b1.toml sector thesis 0.005).
//!
//! Contact: gap 5 mm by default (far below the smallest film triangle altitude away from the
//! fittings), default options (mass-scaled stiffness on the relaxation masses); nodes tied to
//! a fitting are excluded (they move rigidly with it, and the gores meet there).

use std::time::Instant;

use cleft_core::contact::{ContactOptions, count_intersections};
use cleft_core::geometry::{Design, Resolution};
use cleft_core::loads::HydrostaticPressure;
use cleft_core::procedure::inflate::{InflateConfig, Symmetry, prepare};
use cleft_core::{Amplitude, Gravity, NoObserver, Step};

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let file = args
        .first()
        .cloned()
        .unwrap_or_else(|| "data/designs/nasa-b1.toml".into());
    let symmetry = match args.get(1).map(String::as_str) {
        Some("hull") => Symmetry::FullHull,
        _ => Symmetry::HalfLobeSector,
    };
    let resolution = match args.get(2).map(String::as_str) {
        Some("coarse") => Resolution::COARSE,
        Some("medium") => Resolution::MEDIUM,
        _ => Resolution::THESIS,
    };
    let gap: f64 = args.get(3).and_then(|g| g.parse().ok()).unwrap_or(0.005);
    // The bench runs from the crate directory; accept paths relative to the workspace.
    let path = if std::path::Path::new(&file).exists() {
        file.clone()
    } else {
        format!("../../{file}")
    };
    let design = Design::load(&path).expect("design file");
    println!(
        "{file}, {symmetry:?}, resolution {}×{}, gap {gap} m, rayon threads {}",
        resolution.divisions,
        resolution.half_lobe_triangles,
        rayon::current_num_threads()
    );
    println!(
        "{:>8} {:>10} {:>10} {:>9} {:>12} {:>11} {:>9} {:>10} {:>13}",
        "contact",
        "triangles",
        "iterations",
        "wall s",
        "contact s",
        "max pairs",
        "builds",
        "volume m³",
        "intersections"
    );
    let mut walls = Vec::new();
    for contact in [false, true] {
        let cfg = InflateConfig::for_design(&design, resolution, symmetry);
        let (balloon, mut sim, _) = prepare(&design, &cfg).expect("model");
        sim.enable_contact(gap, ContactOptions::default())
            .expect("contact");
        let tied: Vec<bool> = (0..sim.model.n_nodes())
            .map(|n| sim.model.node_body[n] != cleft_core::model::NO_BODY)
            .collect();
        sim.contact
            .as_mut()
            .unwrap()
            .contact_mut()
            .set_node_excluded(&tied)
            .unwrap();
        let ip = sim.add_load(
            Box::new(HydrostaticPressure::new(
                &balloon.mesh,
                balloon.bottom,
                balloon.top,
                cfg.dp_bottom,
                0.0,
            )),
            Amplitude::Constant(1.0),
        );
        let t0 = Instant::now();
        let (mut iterations, mut contact_s, mut max_pairs, mut builds) = (0, 0.0, 0, 0);
        for (k, name) in ["uniform pressure", "gradient and gravity"]
            .iter()
            .enumerate()
        {
            if k == 1 {
                sim.loads[ip].load = Box::new(HydrostaticPressure::new(
                    &balloon.mesh,
                    balloon.bottom,
                    balloon.top,
                    cfg.dp_bottom,
                    cfg.gradient,
                ));
                if cfg.gravity > 0.0 {
                    sim.add_load(
                        Box::new(Gravity {
                            g: [0.0, 0.0, -cfg.gravity],
                        }),
                        Amplitude::Constant(1.0),
                    );
                }
            }
            let step = Step::quasi_static(name, 1.0, cfg.relax.clone()).with_contact(contact);
            let r = sim
                .run_step(&step, &mut NoObserver)
                .expect("step converges");
            iterations += r.iterations;
            if let Some(c) = r.contact {
                contact_s += c.time_s;
                max_pairs = max_pairs.max(c.max_active_pairs);
                builds += c.list_builds;
            }
        }
        let wall = t0.elapsed().as_secs_f64();
        walls.push(wall);
        let volume = cleft_core::measure::shape(&balloon, &sim.state).volume_m3;
        let inter = count_intersections(&sim.state.x, &sim.model.triangles.nodes);
        println!(
            "{:>8} {:>10} {:>10} {:>9.2} {:>12.3} {:>11} {:>9} {:>10.2} {:>13}",
            if contact { "on" } else { "off" },
            sim.model.n_triangles(),
            iterations,
            wall,
            contact_s,
            max_pairs,
            builds,
            volume,
            inter
        );
    }
    println!("time with contact / without: {:.3}", walls[1] / walls[0]);
}
