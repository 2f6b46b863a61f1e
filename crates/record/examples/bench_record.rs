//! Time per frame of the writers on a hull-sized mesh (documented in docs/file-formats.md).
//!
//! `cargo run --release -p cleft-record --example bench_record -- [N_THETA N_Z FRAMES]`
//! (default 100 × 100 nodes → 19 800 triangles, 50 frames). Prints ms per MCAP frame with the
//! /hull scene (σ1 colours), without it, per VTU frame, and µs per /energies message.
//! Env `CT=n` sets `McapOptions::compression_threads` (default 1).

use std::time::Instant;

use cleft_record::*;

fn main() -> Result<()> {
    let a: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let (nt, nz, frames) = (
        *a.first().unwrap_or(&100),
        *a.get(1).unwrap_or(&100),
        *a.get(2).unwrap_or(&50),
    );
    let mut tris = Vec::new();
    for k in 0..nz - 1 {
        for j in 0..nt {
            let a = (k * nt + j) as u32;
            let b = (k * nt + (j + 1) % nt) as u32;
            let (c, d) = (a + nt as u32, b + nt as u32);
            tris.push([a, b, d]);
            tris.push([a, d, c]);
        }
    }
    let n = nt * nz;
    let topo = Topology {
        n_nodes: n,
        triangles: &tris,
        bars: &[],
    };
    let dir = std::env::temp_dir().join("cleft-bench-record");
    std::fs::create_dir_all(&dir).unwrap();
    let mut pos = vec![[0.0; 3]; n];
    let mut stress = vec![[0.0; 3]; tris.len()];
    let state = vec![1u8; tris.len()];
    let fill = |f: usize, pos: &mut Vec<[f64; 3]>, stress: &mut Vec<[f64; 3]>| {
        for (i, p) in pos.iter_mut().enumerate() {
            let th = 2.0 * std::f64::consts::PI * (i % nt) as f64 / nt as f64;
            let r = 10.0 + 0.01 * f as f64 + 1e-3 * (i as f64).sin();
            *p = [r * th.cos(), r * th.sin(), 0.1 * (i / nt) as f64];
        }
        for (e, s) in stress.iter_mut().enumerate() {
            *s = [1e6 + (e * 7 % 13) as f64 * 1e5 + f as f64, 2e5, 1e4];
        }
    };
    println!("mesh: {n} nodes, {} triangles, {frames} frames", tris.len());
    for hull in [true, false] {
        let path = dir.join(format!("bench_{hull}.mcap"));
        let opts = McapOptions {
            write_hull: hull,
            ..Default::default()
        };
        let mut rec = McapRecorder::create(&path, topo, opts)?;
        let mut spent = 0.0;
        for f in 0..frames {
            fill(f, &mut pos, &mut stress);
            let t = Instant::now();
            rec.write_frame(&Frame {
                stress: &stress,
                state: &state,
                ..Frame::new(f as f64, f as u64, &pos)
            })?;
            spent += t.elapsed().as_secs_f64();
        }
        let t = Instant::now();
        rec.finish()?;
        let fin = t.elapsed().as_secs_f64();
        let size = std::fs::metadata(&path).unwrap().len() as f64 / 1e6;
        println!(
            "MCAP hull={hull}: {:.2} ms/frame (finish {:.1} ms), {:.2} MB/frame on disk",
            1e3 * spent / frames as f64,
            1e3 * fin,
            size / frames as f64
        );
    }
    let mut rec = McapRecorder::create(dir.join("bench_e.mcap"), topo, McapOptions::default())?;
    let t = Instant::now();
    let m = 100_000;
    for i in 0..m {
        rec.write_energies(&Energies {
            time: i as f64,
            step: i,
            kinetic: 1.0 / (i + 1) as f64,
            ..Default::default()
        })?;
    }
    println!(
        "/energies: {:.2} µs/message",
        1e6 * t.elapsed().as_secs_f64() / m as f64
    );
    rec.finish()?;
    let mut vtu = VtuSeries::create(&dir, "bench", topo)?;
    let t = Instant::now();
    let vf = frames.min(20);
    for f in 0..vf {
        fill(f, &mut pos, &mut stress);
        vtu.write_frame(
            f as f64,
            f as u64,
            &pos,
            &[],
            &[Field::triple("stress", &stress), Field::u8("state", &state)],
            &[],
        )?;
    }
    println!(
        "VTU: {:.2} ms/frame",
        1e3 * t.elapsed().as_secs_f64() / vf as f64
    );
    Ok(())
}
