//! Writes a small, fully determined sample of every file type into OUTDIR, for the Python
//! tests (crates/py/tests/test_record_files.py), which recompute the same values.
//!
//! `cargo run -p cleft-record --example write_sample -- OUTDIR`
//!
//! The sample (every value is given by these formulas, f = frame index 0..3):
//! - a cylinder of radius 1 and height 1, NT = 8 nodes per ring, NZ = 3 rings at z = 0, 0.5, 1;
//!   node `n = k·NT + j` at `(1+0.01 f)·(cos θj, sin θj, z_k)`, `θj = 2πj/NT`;
//! - triangles per quad (a, b, d), (a, d, c) with a = k·NT+j, b = k·NT+(j+1)%NT, c = a+NT,
//!   d = b+NT (32 triangles); bars (k·NT+j, (k+1)·NT+j) (16 bars);
//! - time = 0.1 f, step = 10 f; stress of triangle e = (1e6(e+1)+f, 1e3·e − 5e5, 10 f);
//!   state = (e+f) % 3; bar force b = 100 b + f;
//! - energies i = 0..5: time 0.05 i, step 5 i, kinetic i, strain 2i, viscous 0.5i,
//!   external_work 3.5 i, balance 0; metrics: `volume_m3` = 3 + i, `CF6` = 0.1 i.

use std::f64::consts::PI;
use std::path::PathBuf;

use cleft_record::figure::{HeatMap, LinePlot, Series};
use cleft_record::*;

const NT: usize = 8;
const NZ: usize = 3;
const FRAMES: usize = 3;

fn main() -> Result<()> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "sample_out".into()),
    );
    std::fs::create_dir_all(&out).map_err(|e| RecordError::Io {
        path: out.clone(),
        source: e,
    })?;
    let mut tris = Vec::new();
    let mut bars = Vec::new();
    for k in 0..NZ - 1 {
        for j in 0..NT {
            let a = (k * NT + j) as u32;
            let b = (k * NT + (j + 1) % NT) as u32;
            let (c, d) = (a + NT as u32, b + NT as u32);
            tris.push([a, b, d]);
            tris.push([a, d, c]);
            bars.push([a, c]);
        }
    }
    let n_nodes = NT * NZ;
    let topo = Topology {
        n_nodes,
        triangles: &tris,
        bars: &bars,
    };
    let mut mcap = McapRecorder::create(out.join("sample.mcap"), topo, McapOptions::default())?;
    let mut vtu = VtuSeries::create(&out, "sample", topo)?;
    for f in 0..FRAMES {
        let s = 1.0 + 0.01 * f as f64;
        let pos: Vec<[f64; 3]> = (0..n_nodes)
            .map(|n| {
                let (k, j) = (n / NT, n % NT);
                let th = 2.0 * PI * j as f64 / NT as f64;
                [s * th.cos(), s * th.sin(), s * 0.5 * k as f64]
            })
            .collect();
        let stress: Vec<[f64; 3]> = (0..tris.len())
            .map(|e| {
                [
                    1e6 * (e as f64 + 1.0) + f as f64,
                    1e3 * e as f64 - 5e5,
                    10.0 * f as f64,
                ]
            })
            .collect();
        let state: Vec<u8> = (0..tris.len()).map(|e| ((e + f) % 3) as u8).collect();
        let force: Vec<f64> = (0..bars.len())
            .map(|b| 100.0 * b as f64 + f as f64)
            .collect();
        let (time, step) = (0.1 * f as f64, 10 * f as u64);
        let frame = Frame {
            stress: &stress,
            state: &state,
            bar_force: &force,
            ..Frame::new(time, step, &pos)
        };
        mcap.write_frame(&frame)?;
        let sigma1: Vec<f64> = stress.iter().map(|&s| major_principal(s)).collect();
        let disp: Vec<[f64; 3]> = pos.iter().map(|p| p.map(|x| x * (1.0 - 1.0 / s))).collect();
        vtu.write_frame(
            time,
            step,
            &pos,
            &[Field::triple("displacement", &disp)],
            &[
                Field::triple("stress", &stress),
                Field::scalar("sigma1", &sigma1),
                Field::u8("state", &state),
            ],
            &[Field::scalar("force", &force)],
        )?;
    }
    for i in 0..5 {
        let x = i as f64;
        mcap.write_energies(&Energies {
            time: 0.05 * x,
            step: 5 * i,
            kinetic: x,
            strain: 2.0 * x,
            viscous: 0.5 * x,
            external_work: 3.5 * x,
            balance: 0.0,
        })?;
        mcap.write_metrics(0.05 * x, 5 * i, &[("volume_m3", 3.0 + x), ("CF6", 0.1 * x)])?;
    }
    mcap.set_summary("sample", "write_sample example");
    let stats = mcap.finish()?;
    let pvd = vtu.finish()?;

    // figures: a θ–z heat map of z·cos θ and two line series
    let (nx, ny) = (72, 40);
    let vals: Vec<f64> = (0..nx * ny)
        .map(|i| {
            let (ix, iy) = (i % nx, i / nx);
            let th = 2.0 * PI * (ix as f64 + 0.5) / nx as f64;
            let z = (iy as f64 + 0.5) / ny as f64;
            z * th.cos()
        })
        .collect();
    HeatMap {
        title: "Sample: z cos(theta)",
        x_label: "theta [deg]",
        y_label: "z [m]",
        colorbar_label: "value [m]",
        x_range: (0.0, 360.0),
        y_range: (0.0, 1.0),
        nx,
        ny,
        values: &vals,
        value_range: None,
    }
    .write_png(out.join("heatmap.png"))?;
    let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.05).collect();
    let ke: Vec<f64> = t
        .iter()
        .map(|t| (-0.3 * t).exp() * (2.0 * t).sin().powi(2))
        .collect();
    let se: Vec<f64> = t.iter().map(|t| 1.0 - (-0.3 * t).exp()).collect();
    LinePlot {
        title: "Sample energy history",
        x_label: "time [s]",
        y_label: "energy [J]",
        series: &[
            Series {
                label: "kinetic",
                x: &t,
                y: &ke,
            },
            Series {
                label: "strain",
                x: &t,
                y: &se,
            },
        ],
    }
    .write_png(out.join("lines.png"))?;
    println!(
        "wrote {} ({} frames), {}, heatmap.png, lines.png",
        stats.path.display(),
        stats.frames,
        pvd.display()
    );
    Ok(())
}
