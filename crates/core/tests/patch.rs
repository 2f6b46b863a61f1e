//! Patch tests of the film triangle: a uniform stretch of a distorted mesh is reproduced exactly,
//! and a rigid rotation gives zero stress.

use cleft_core::materials::FilmLaw;
use cleft_core::{FilmSection, Model, ModelBuilder, NoObserver, RelaxSettings, Simulation, Step};

const E: f64 = 1.0e9;
const NU: f64 = 0.3;
const T: f64 = 1.0e-4;

/// A unit square with 3×3 cells, interior nodes moved off the grid (distorted), alternating
/// diagonals. Returns the model and the boundary node list.
fn distorted_square() -> (Model, Vec<u32>) {
    let n = 3;
    let mut b = ModelBuilder::new();
    let f = b.add_film(FilmSection::new(FilmLaw::isotropic(E, NU), T, 1000.0));
    let mut boundary = Vec::new();
    for j in 0..=n {
        for i in 0..=n {
            let (mut x, mut y) = (i as f64 / n as f64, j as f64 / n as f64);
            if i > 0 && i < n && j > 0 && j < n {
                x += 0.07 * ((i * 7 + j * 3) as f64).sin();
                y += 0.06 * ((i * 5 + j * 11) as f64).cos();
            } else {
                boundary.push((j * (n + 1) + i) as u32);
            }
            b.add_node([x, y, 0.0]);
        }
    }
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    for j in 0..n {
        for i in 0..n {
            let (a, bb, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            let tris = if (i + j) % 2 == 0 {
                [[a, bb, c], [a, c, d]]
            } else {
                [[a, bb, d], [bb, c, d]]
            };
            for t in tris {
                let p = |k: u32| {
                    let x = b.node_position(k);
                    [x[0], x[1]]
                };
                b.add_triangle(t, [p(t[0]), p(t[1]), p(t[2])], f);
            }
        }
    }
    (b.build().unwrap(), boundary)
}

/// A 3-D map x = R·F2·X + c with a plane stretch F2 = [[l1, g], [0, l2]] and a rotation R.
fn map(x: [f64; 3], l1: f64, l2: f64, g: f64, rot: &[[f64; 3]; 3]) -> [f64; 3] {
    let p = [l1 * x[0] + g * x[1], l2 * x[1], 0.0];
    let mut out = [0.3, -0.2, 0.5];
    for i in 0..3 {
        for k in 0..3 {
            out[i] += rot[i][k] * p[k];
        }
    }
    out
}

fn rotation() -> [[f64; 3]; 3] {
    // 50° about the axis (1, 2, 3)/√14 (Rodrigues)
    let th = 50f64.to_radians();
    let l = 14f64.sqrt();
    let k = [1.0 / l, 2.0 / l, 3.0 / l];
    let (s, c) = th.sin_cos();
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let kx = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]][i][j];
            r[i][j] = c * if i == j { 1.0 } else { 0.0 } + s * kx + (1.0 - c) * k[i] * k[j];
        }
    }
    r
}

#[test]
fn patch_uniform_stretch_of_distorted_mesh_is_exact() {
    let (model, boundary) = distorted_square();
    let (l1, l2, g) = (1.02, 1.01, 0.005);
    let rot = rotation();
    let mut sim = Simulation::new(model);
    // boundary nodes on the mapped positions, interior nodes start at the reference
    for &a in &boundary {
        sim.state.x[a as usize] = map(sim.model.x0[a as usize], l1, l2, g, &rot);
    }
    sim.constraints.fix_all(&boundary, &sim.state);
    let set = RelaxSettings {
        tolerance: 1e-10,
        ..RelaxSettings::default()
    };
    let rep = sim
        .run_step(&Step::quasi_static("patch", 0.0, set), &mut NoObserver)
        .unwrap();
    assert!(rep.converged);
    // every node on the exact map
    for a in 0..sim.model.n_nodes() {
        let want = map(sim.model.x0[a], l1, l2, g, &rot);
        for k in 0..3 {
            assert!(
                (sim.state.x[a][k] - want[k]).abs() < 1e-9,
                "node {a}: {:?} vs {want:?}",
                sim.state.x[a]
            );
        }
    }
    // Green strain of F2 = [[l1, g], [0, l2]]: C = F2ᵀF2
    let (c11, c22, c12) = (l1 * l1, g * g + l2 * l2, l1 * g);
    let e = [0.5 * (c11 - 1.0), 0.5 * (c22 - 1.0), c12];
    let f = E / (1.0 - NU * NU);
    let s = [
        f * (e[0] + NU * e[1]),
        f * (NU * e[0] + e[1]),
        f * 0.5 * (1.0 - NU) * e[2],
    ];
    assert!(s[0] > 0.0 && s[1] > 0.0);
    sim.evaluate();
    for (i, o) in sim.fields.tri.iter().enumerate() {
        for k in 0..3 {
            assert!(
                (o.stress[k] - s[k]).abs() < 1e-6 * s[0],
                "triangle {i}: {:?} vs {s:?}",
                o.stress
            );
        }
    }
    let area = 1.0;
    let u = 0.5 * T * area * (s[0] * e[0] + s[1] * e[1] + s[2] * e[2]);
    assert!((sim.energies.strain_film / u - 1.0).abs() < 1e-8);
}

#[test]
fn rigid_rotation_gives_zero_stress() {
    let (model, _) = distorted_square();
    let rot = rotation();
    let mut sim = Simulation::new(model);
    for a in 0..sim.model.n_nodes() {
        sim.state.x[a] = map(sim.model.x0[a], 1.0, 1.0, 0.0, &rot);
    }
    sim.evaluate();
    let scale = E * T; // N/m: a unit strain would give forces of this order per metre
    for (i, o) in sim.fields.tri.iter().enumerate() {
        for k in 0..3 {
            assert!(
                o.stress[k].abs() < 1e-12 * E,
                "triangle {i}: stress {:?}",
                o.stress
            );
        }
    }
    for f in &sim.fields.f_int {
        for k in 0..3 {
            assert!(f[k].abs() < 1e-12 * scale);
        }
    }
    assert!(sim.energies.strain_film.abs() < 1e-20 * scale);
}
