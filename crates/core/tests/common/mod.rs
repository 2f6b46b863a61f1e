//! Film sheets, a follower pressure, its ramp and the pressed-sheet step for the contact tests
//! (`contact_sheets.rs`) and the probes `examples/fold_probe.rs` and
//! `examples/free_sheet_probe.rs`, which include this file by path.
#![allow(dead_code)]

use cleft_core::materials::FilmLaw;
use cleft_core::{
    Amplitude, CoreError, ExternalLoad, FilmSection, LoadContext, ModelBuilder, RelaxSettings,
    Step, StepReport,
};

/// The ramp every pressed-sheet load follows: factor 0 at t = 0 to 1 at t = 1.
pub fn ramp() -> Amplitude {
    Amplitude::Linear {
        t0: 0.0,
        t1: 1.0,
        a0: 0.0,
        a1: 1.0,
    }
}

/// The pressed-sheet step: quasi-static over t ∈ [0, 1], the default relaxation in four
/// increments, at most `cap` iterations each.
pub fn pressed_step(cap: u64) -> Step {
    let set = RelaxSettings {
        increments: 4,
        max_iterations: cap,
        ..RelaxSettings::default()
    };
    Step::quasi_static("press", 1.0, set)
}

/// A step's outcome, whether or not it reached its tolerance: converged, the relative
/// residual, the iterations and the most contact pairs that carried force (None without
/// contact). Any other error is a bug of the probe: it panics.
pub fn outcome(out: &Result<StepReport, CoreError>) -> (bool, f64, u64, Option<usize>) {
    match out {
        Ok(r) => (
            true,
            r.residual.unwrap_or(0.0),
            r.iterations,
            r.contact.map(|c| c.max_active_pairs),
        ),
        Err(CoreError::NotConverged {
            residual,
            iterations,
            report,
            ..
        }) => (
            false,
            *residual,
            *iterations,
            report.contact.map(|c| c.max_active_pairs),
        ),
        Err(e) => panic!("{e}"),
    }
}

/// Isotropic film: E = 10 MPa, ν = 0.3, t = 0.1 mm, ρ = 1000 kg/m³ (E·t = 1 kN/m, 0.1 kg/m²).
pub fn film() -> FilmSection {
    FilmSection::new(FilmLaw::isotropic(1.0e7, 0.3), 1.0e-4, 1000.0)
}

/// Adds an `nx × ny` grid of cells `h` (alternating diagonals, counter-clockwise seen from
/// +z) with nodes at `map(u, v)` and the reference shape `(u, v)·pre` (`pre < 1`: the sheet is
/// prestretched by 1/pre). Returns the node ids (row-major, `(nx+1)·(ny+1)`) and the
/// triangles.
pub fn sheet(
    b: &mut ModelBuilder,
    nx: usize,
    ny: usize,
    h: f64,
    pre: f64,
    map: impl Fn(f64, f64) -> [f64; 3],
) -> (Vec<u32>, Vec<[u32; 3]>) {
    let f = b.add_film(film());
    let mut ids = Vec::new();
    let mut uv = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            let (u, v) = (i as f64 * h, j as f64 * h);
            ids.push(b.add_node(map(u, v)));
            uv.push([u * pre, v * pre]);
        }
    }
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut tris = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (a, bb, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            let local = if (i + j) % 2 == 0 {
                [[a, bb, c], [a, c, d]]
            } else {
                [[a, bb, d], [bb, c, d]]
            };
            for t in local {
                let nodes = t.map(|k| ids[k]);
                b.add_triangle(nodes, t.map(|k| uv[k]), f);
                tris.push(nodes);
            }
        }
    }
    (ids, tris)
}

/// Boundary nodes of a grid made by [`sheet`].
pub fn boundary(ids: &[u32], nx: usize, ny: usize) -> Vec<u32> {
    let mut out = Vec::new();
    for j in 0..=ny {
        for i in 0..=nx {
            if i == 0 || j == 0 || i == nx || j == ny {
                out.push(ids[j * (nx + 1) + i]);
            }
        }
    }
    out
}

/// A uniform follower pressure `p` on the listed triangles, pushing against their normal
/// (`−p·a/3` on each corner, `a = ½(x₂ − x₁)×(x₃ − x₁)` the current area vector).
pub struct Pressure {
    /// Pa.
    pub p: f64,
    /// The loaded triangles.
    pub tris: Vec<[u32; 3]>,
}

impl ExternalLoad for Pressure {
    fn name(&self) -> &str {
        "test pressure"
    }
    fn add_forces(
        &mut self,
        ctx: &LoadContext<'_>,
        x: &[[f64; 3]],
        f: &mut [[f64; 3]],
        _body: &mut [cleft_core::BodyLoad],
    ) {
        let s = -self.p * ctx.factor / 6.0;
        for t in &self.tris {
            let [a, b, c] = t.map(|i| x[i as usize]);
            let n = cleft_core::record::edge_cross(a, b, c);
            for &i in t {
                for k in 0..3 {
                    f[i as usize][k] += s * n[k];
                }
            }
        }
    }
}
