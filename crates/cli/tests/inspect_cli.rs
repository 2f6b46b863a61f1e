//! `cleft inspect` and `cleft export-vtk` on run files written by the record crate: frame count,
//! final energies, the intersection count of the last frame (a planted crossing pair is found, a
//! separated mesh has none), and bad input exits with code 2.

use std::path::Path;
use std::process::Command;

use cleft_record::{Energies, Frame, McapOptions, McapRecorder, Topology};

fn tmpdir(name: &str) -> tempfile::TempDir {
    // Removed when the test ends, so test runs leave nothing behind in the temp folder.
    tempfile::TempDir::with_prefix(format!("cleft-inspect-{name}-")).unwrap()
}

/// Two triangles sharing no node: the second crosses the first when `cross`, else lies 1 m above.
fn write_two_triangles(path: &Path, cross: bool, frames: u64) {
    let tris = vec![[0u32, 1, 2], [3, 4, 5]];
    let topo = Topology {
        n_nodes: 6,
        triangles: &tris,
        bars: &[],
    };
    let mut rec = McapRecorder::create(path, topo, McapOptions::default()).unwrap();
    for f in 0..frames {
        let z = if cross && f + 1 == frames { -0.5 } else { 1.0 };
        let pos = vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.2, 0.2, z],
            [0.2, 0.2, z + 1.0],
            [0.3, 0.9, z + 0.5],
        ];
        let stress = vec![[1.0, 2.0, 0.0]; 2];
        let state = vec![0u8; 2];
        rec.write_frame(&Frame {
            stress: &stress,
            state: &state,
            ..Frame::new(f as f64, f, &pos)
        })
        .unwrap();
        rec.write_energies(&Energies {
            time: f as f64,
            step: f,
            strain: 3.5,
            ..Default::default()
        })
        .unwrap();
    }
    rec.finish().unwrap();
}

fn cleft() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cleft"))
}

/// `cleft export-vtk RUN --out DIR`.
fn export_vtk(run: &Path, out: &Path) -> std::process::Output {
    cleft()
        .arg("export-vtk")
        .arg(run)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn inspect_json(path: &Path) -> serde_json::Value {
    let out = cleft()
        .args(["inspect", "--json"])
        .arg(path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn inspect_counts_frames_energies_and_intersections_of_the_last_frame() {
    let tmp = tmpdir("count");
    let dir = tmp.path();
    let crossing = dir.join("crossing.mcap");
    write_two_triangles(&crossing, true, 3);
    let j = inspect_json(&crossing);
    assert_eq!(j["frames"], 3);
    assert_eq!(j["complete"], true);
    assert_eq!(j["intersections"], 1);
    assert_eq!(j["energies"]["strain"], 3.5);

    let apart = dir.join("apart.mcap");
    write_two_triangles(&apart, false, 2);
    let j = inspect_json(&apart);
    assert_eq!(j["frames"], 2);
    assert_eq!(j["intersections"], 0);
    // The table form runs too and names the count.
    let out = cleft().arg("inspect").arg(&apart).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("intersections 0"));
}

#[test]
fn export_vtk_writes_every_frame_and_a_pvd() {
    let tmp = tmpdir("vtk");
    let dir = tmp.path();
    let run = dir.join("run.mcap");
    write_two_triangles(&run, false, 4);
    let out_dir = dir.join("vtk");
    let out = export_vtk(&run, &out_dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let vtus = std::fs::read_dir(&out_dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "vtu")
        })
        .count();
    assert_eq!(vtus, 4);
    let pvd = std::fs::read_to_string(out_dir.join("run.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 4);
}

#[test]
fn bad_run_files_exit_with_code_2_naming_the_file() {
    let tmp = tmpdir("bad");
    let dir = tmp.path();
    let missing = dir.join("missing.mcap");
    let out = cleft().arg("inspect").arg(&missing).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.mcap"));
    let junk = dir.join("junk.mcap");
    std::fs::write(&junk, b"not an mcap file").unwrap();
    // Regression: reading a file that is not MCAP said "MCAP writer failed".
    for cmd in ["inspect", "export-vtk"] {
        let out = cleft().arg(cmd).arg(&junk).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{cmd}: {err}");
        assert!(err.contains("junk.mcap: not MCAP"), "{cmd}: {err}");
        assert!(!err.contains("writer"), "{cmd}: {err}");
    }
}

/// Regression: `export-vtk --out` onto a file exited 1 ("cannot create …: File exists"); an
/// output folder that cannot be made is bad input naming `--out`, as in the other commands.
#[test]
fn export_vtk_onto_a_file_is_bad_input_naming_out() {
    let tmp = tmpdir("vtk-file");
    let dir = tmp.path();
    let run = dir.join("run.mcap");
    write_two_triangles(&run, false, 2);
    let where_ = dir.join("a-file");
    std::fs::write(&where_, b"not a folder").unwrap();
    let out = export_vtk(&run, &where_);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains(&format!("--out {}: is a file", where_.display())),
        "{err}"
    );
}

/// A run file cut short (what a `.partial` file of a run still writing, or killed, looks like):
/// `inspect` reads it as far as it is intact, says so, and still counts the intersections of
/// the last intact frame.
#[test]
fn inspect_reads_a_truncated_file_as_far_as_it_is_intact() {
    let tmp = tmpdir("truncated");
    let d = tmp.path();
    let full = d.join("run.mcap");
    // Enough frames for several chunks (the chunk size counts uncompressed bytes).
    write_two_triangles(&full, false, 20_000);
    let bytes = std::fs::read(&full).unwrap();
    let cut = d.join("run.mcap.partial");
    std::fs::write(&cut, &bytes[..bytes.len() * 6 / 10]).unwrap();
    let v = inspect_json(&cut);
    assert_eq!(v["truncated"], serde_json::json!(true), "{v}");
    assert_eq!(v["complete"], serde_json::json!(false));
    let frames = v["frames"].as_u64().unwrap();
    assert!(frames > 0 && frames < 20_000, "{frames} frames read");
    assert_eq!(v["intersections"], serde_json::json!(0));
    let whole = inspect_json(&full);
    assert_eq!(whole["truncated"], serde_json::json!(false));
    assert_eq!(whole["frames"].as_u64(), Some(20_000));
    // Cut before anything intact: still a clear error with exit code 2.
    let stub = d.join("stub.mcap.partial");
    std::fs::write(&stub, &bytes[..64]).unwrap();
    let out = cleft().arg("inspect").arg(&stub).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}
