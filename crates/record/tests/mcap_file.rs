//! The MCAP file read back with the `mcap` crate's reader: channels, schemas, counts,
//! exact frame contents, the scene's triangle count, the summary metadata and the
//! `.partial` rename.

use std::collections::BTreeMap;

use cleft_record::layout::{decode_frame, decode_topology};
use cleft_record::*;
use foxglove::Decode as _;
use foxglove::messages::SceneUpdate;

fn tmpdir(name: &str) -> tempfile::TempDir {
    // Removed when the test ends, so test runs leave nothing behind in the temp folder.
    tempfile::TempDir::with_prefix(format!("cleft-record-{name}-")).unwrap()
}

/// Unit square split in two triangles plus one diagonal bar.
type Mesh = (Vec<[f64; 3]>, Vec<[u32; 3]>, Vec<[u32; 2]>);

fn square() -> Mesh {
    (
        vec![[0., 0., 0.], [1., 0., 0.], [1., 1., 0.], [0., 1., 0.]],
        vec![[0, 1, 2], [0, 2, 3]],
        vec![[1, 3]],
    )
}

fn summary_metadata(bytes: &[u8]) -> BTreeMap<String, String> {
    let summary = mcap::Summary::read(bytes)
        .unwrap()
        .expect("summary section");
    let idx = summary
        .metadata_indexes
        .iter()
        .find(|m| m.name == "cleft.summary")
        .expect("cleft.summary metadata");
    mcap::read::metadata(bytes, idx).unwrap().metadata
}

#[test]
fn mcap_reads_back_with_counts_schemas_and_exact_frames() {
    let tmp = tmpdir("roundtrip");
    let dir = tmp.path();
    let path = dir.join("run.mcap");
    let (pos0, tris, bars) = square();
    let topo = Topology {
        n_nodes: 4,
        triangles: &tris,
        bars: &bars,
    };
    let mut rec = McapRecorder::create(&path, topo, McapOptions::default()).unwrap();
    assert!(partial_path(&path).exists() && !path.exists());
    let mut written = Vec::new();
    for f in 0..5u64 {
        let pos: Vec<[f64; 3]> = pos0
            .iter()
            .map(|p| [p[0] * (1.0 + f as f64 / 7.0), p[1], p[2] + 0.1 * f as f64])
            .collect();
        let stress = vec![[1e6 + f as f64, -2.0, 0.3], [5e5, 5e5, 1.0 / 3.0]];
        let state = vec![(f % 3) as u8, 1];
        let force = vec![f as f64 * 1.25];
        rec.write_frame(&Frame {
            stress: &stress,
            state: &state,
            bar_force: &force,
            ..Frame::new(0.01 * f as f64, f, &pos)
        })
        .unwrap();
        written.push((pos, stress, state, force));
        rec.write_energies(&Energies {
            time: 0.01 * f as f64,
            step: f,
            kinetic: f as f64,
            ..Default::default()
        })
        .unwrap();
    }
    rec.write_metrics(0.05, 5, &[("volume_m3", 2.5)]).unwrap();
    let stats = rec.finish().unwrap();
    assert!(stats.complete);
    assert!(path.exists() && !partial_path(&path).exists());

    let bytes = std::fs::read(&path).unwrap();
    let mut count: BTreeMap<String, usize> = BTreeMap::new();
    let mut frames = Vec::new();
    let mut last_log = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let topic = m.channel.topic.clone();
        *count.entry(topic.clone()).or_default() += 1;
        let schema = m.channel.schema.as_ref().unwrap();
        match topic.as_str() {
            "/hull" => {
                assert_eq!(schema.name, "foxglove.SceneUpdate");
                assert_eq!(schema.encoding, "protobuf");
                assert_eq!(m.channel.message_encoding, "protobuf");
                let s = SceneUpdate::decode(&m.data[..]).unwrap();
                let e = &s.entities[0];
                assert_eq!(e.frame_id, "world");
                // flat colouring: 3 points per triangle, one colour per point
                assert_eq!(e.triangles[0].points.len(), 3 * tris.len());
                assert_eq!(e.triangles[0].colors.len(), 3 * tris.len());
                assert_eq!(e.lines[0].points.len(), 2 * bars.len());
            }
            "/frame" => {
                assert_eq!(schema.name, "cleft.Frame");
                assert!(m.log_time >= last_log, "log times never decrease");
                last_log = m.log_time;
                frames.push((m.log_time, decode_frame(&m.data).unwrap()));
            }
            "/topology" => {
                let t = decode_topology(&m.data).unwrap();
                assert_eq!(
                    (t.n_nodes, t.triangles, t.bars),
                    (4, tris.clone(), bars.clone())
                );
            }
            "/energies" | "/metrics" => {
                assert_eq!(schema.encoding, "jsonschema");
                assert_eq!(m.channel.message_encoding, "json");
                let v: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
                assert!(v["time"].is_number() && v["step"].is_u64());
            }
            other => panic!("unexpected topic {other}"),
        }
    }
    let expect: BTreeMap<String, usize> = [
        ("/hull", 5),
        ("/frame", 5),
        ("/topology", 1),
        ("/energies", 5),
        ("/metrics", 1),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    assert_eq!(count, expect);
    for (f, ((log, d), (pos, stress, state, force))) in frames.iter().zip(&written).enumerate() {
        // log time = simulation time in ns (1 s = 1 s)
        assert_eq!(*log, (0.01 * f as f64 * 1e9).round() as u64);
        assert_eq!(d.step, f as u64);
        assert_eq!(&d.positions, pos);
        assert_eq!(&d.stress, stress);
        assert_eq!(&d.state, state);
        assert_eq!(&d.bar_force, force);
    }
    let meta = summary_metadata(&bytes);
    assert_eq!(meta["complete"], "true");
    assert_eq!(meta["frames"], "5");
}

#[test]
fn interrupted_and_dropped_runs_are_valid_files_marked_incomplete() {
    let tmp = tmpdir("incomplete");
    let dir = tmp.path();
    let (pos, tris, _) = square();
    let topo = Topology {
        n_nodes: 4,
        triangles: &tris,
        bars: &[],
    };
    let opts = || McapOptions {
        coloring: HullColoring::Solid,
        ..Default::default()
    };
    let a = dir.join("ctrl_c.mcap");
    let mut rec = McapRecorder::create(&a, topo, opts()).unwrap();
    rec.write_frame(&Frame::new(0.0, 0, &pos)).unwrap();
    let st = rec.finish_incomplete("interrupted (Ctrl-C)").unwrap();
    assert!(!st.complete);
    let meta = summary_metadata(&std::fs::read(&a).unwrap());
    assert_eq!(meta["complete"], "false");
    assert_eq!(meta["reason"], "interrupted (Ctrl-C)");

    let b = dir.join("dropped.mcap");
    {
        let mut rec = McapRecorder::create(&b, topo, opts()).unwrap();
        rec.write_frame(&Frame::new(0.0, 0, &pos)).unwrap();
    }
    let meta = summary_metadata(&std::fs::read(&b).unwrap());
    assert_eq!(meta["complete"], "false");
    assert!(!partial_path(&b).exists());
}

#[test]
fn a_run_that_never_finalises_leaves_only_the_partial_file() {
    let tmp = tmpdir("killed");
    let dir = tmp.path();
    let (pos, tris, _) = square();
    let topo = Topology {
        n_nodes: 4,
        triangles: &tris,
        bars: &[],
    };
    let p = dir.join("killed.mcap");
    let mut rec = McapRecorder::create(&p, topo, McapOptions::default()).unwrap();
    rec.write_frame(&Frame {
        stress: &[[1.0, 0.0, 0.0], [2.0, 0.0, 0.0]],
        ..Frame::new(0.0, 0, &pos)
    })
    .unwrap();
    // a killed process runs no destructor
    std::mem::forget(rec);
    assert!(partial_path(&p).exists());
    assert!(!p.exists());
}

#[test]
fn bad_lengths_and_missing_colour_fields_are_errors_naming_the_field() {
    let tmp = tmpdir("errors");
    let dir = tmp.path();
    let (pos, tris, _) = square();
    let topo = Topology {
        n_nodes: 4,
        triangles: &tris,
        bars: &[],
    };
    let mut rec = McapRecorder::create(dir.join("e.mcap"), topo, McapOptions::default()).unwrap();
    let e = rec.write_frame(&Frame::new(0.0, 0, &pos[..3])).unwrap_err();
    assert!(e.to_string().contains("Frame.positions"), "{e}");
    let e = rec.write_frame(&Frame::new(0.0, 0, &pos)).unwrap_err();
    assert!(e.to_string().contains("stress"), "{e}");
    let bad = [[0u32, 1, 9]];
    let e = McapRecorder::create(
        dir.join("f.mcap"),
        Topology {
            n_nodes: 4,
            triangles: &bad,
            bars: &[],
        },
        McapOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("triangle 0 refers to node 9"), "{e}");
}
