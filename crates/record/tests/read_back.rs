//! `scan_run` reads back exactly what `McapRecorder` wrote: topology, every frame in order, the
//! last energies and the completion flag; a run finished as incomplete says so.

use cleft_record::*;

fn tmpdir(name: &str) -> tempfile::TempDir {
    // Removed when the test ends, so test runs leave nothing behind in the temp folder.
    tempfile::TempDir::with_prefix(format!("cleft-read-{name}-")).unwrap()
}

fn write_run(path: &std::path::Path, frames: u64, complete: bool) -> Vec<Vec<[f64; 3]>> {
    let tris = vec![[0u32, 1, 2], [0, 2, 3]];
    let topo = Topology {
        n_nodes: 4,
        triangles: &tris,
        bars: &[],
    };
    let mut rec = McapRecorder::create(path, topo, McapOptions::default()).unwrap();
    let mut written = Vec::new();
    for f in 0..frames {
        let s = f as f64;
        let pos = vec![
            [0.0, 0.0, s],
            [1.0 + s, 0.0, 0.0],
            [1.0, 1.0, 0.5 * s],
            [0.0, 1.0, 0.0],
        ];
        let stress = vec![[1e6 * s, 2.0, 0.25], [3.0, 4.0, -5.0]];
        let state = vec![0u8, 1];
        rec.write_frame(&Frame {
            stress: &stress,
            state: &state,
            ..Frame::new(0.5 * s, f, &pos)
        })
        .unwrap();
        rec.write_energies(&Energies {
            time: 0.5 * s,
            step: f,
            kinetic: s,
            strain: 2.0 * s,
            ..Default::default()
        })
        .unwrap();
        written.push(pos);
    }
    if complete {
        rec.finish().unwrap()
    } else {
        rec.finish_incomplete("interrupted").unwrap()
    };
    written
}

#[test]
fn scan_run_returns_every_frame_in_order_and_the_last_energies() {
    let tmp = tmpdir("all");
    let dir = tmp.path();
    let path = dir.join("run.mcap");
    let written = write_run(&path, 6, true);
    let mut seen = Vec::new();
    let scan = scan_run(&path, |i, f| {
        assert_eq!(i as u64, f.step);
        seen.push(f.positions.clone());
        Ok(())
    })
    .unwrap();
    assert_eq!(seen, written);
    assert_eq!(scan.n_frames, 6);
    assert_eq!(scan.n_energies, 6);
    let topo = scan.topology.as_ref().expect("topology");
    assert_eq!(topo.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    let last = scan.last_frame.as_ref().unwrap();
    assert_eq!(last.positions, written[5]);
    assert_eq!(last.stress[0], [5e6, 2.0, 0.25]);
    let e = scan.last_energies.as_ref().unwrap();
    assert_eq!(e["strain"].as_f64(), Some(10.0));
    assert!(scan.complete());
}

#[test]
fn an_interrupted_run_reads_back_as_incomplete() {
    let tmp = tmpdir("incomplete");
    let dir = tmp.path();
    let path = dir.join("run.mcap");
    write_run(&path, 2, false);
    let scan = scan_run(&path, |_, _| Ok(())).unwrap();
    assert_eq!(scan.n_frames, 2);
    assert!(!scan.complete());
    assert_eq!(scan.metadata["cleft.summary"]["reason"], "interrupted");
}

#[test]
fn a_missing_file_is_an_error_naming_it() {
    let err = scan_run("/nonexistent/run.mcap", |_, _| Ok(()))
        .unwrap_err()
        .to_string();
    assert!(err.contains("cannot read /nonexistent/run.mcap"), "{err}");
}
