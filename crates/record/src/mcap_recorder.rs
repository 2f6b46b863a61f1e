//! The MCAP trajectory writer: Foxglove scene, exact frames, energy and metric series.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use foxglove::Encode as _;
use foxglove::messages::SceneUpdate;
use mcap::records::{MessageHeader, Metadata};

use crate::clock::{LogClock, MonotonicClock};
use crate::error::{RecordError, Result, io_err};
use crate::json;
use crate::layout::{self, FRAME_SCHEMA_TEXT, TOPOLOGY_SCHEMA_TEXT};
use crate::mesh::{Energies, Frame, Topology};
use crate::partial::{partial_path, promote};
use crate::scene::{ColorRange, HullColoring, SceneBuilder};

/// Topic names and schema names, as written in the file.
pub mod topics {
    /// `foxglove.SceneUpdate` (protobuf): the coloured hull.
    pub const HULL: &str = "/hull";
    /// `cleft.Frame` (binary, see [`crate::layout`]): exact positions, stresses, states.
    pub const FRAME: &str = "/frame";
    /// `cleft.Topology` (binary): triangles and bars, one message at log time 0.
    pub const TOPOLOGY: &str = "/topology";
    /// `cleft.Energies` (JSON).
    pub const ENERGIES: &str = "/energies";
    /// `cleft.Metrics` (JSON).
    pub const METRICS: &str = "/metrics";
    /// Message and schema encoding of `/frame` and `/topology` (a custom, documented layout).
    pub const BINARY_ENCODING: &str = "cleft-binary";
    /// Name of the metadata record written at finish.
    pub const SUMMARY_METADATA: &str = "cleft.summary";
    /// Name of the metadata record written at creation from [`McapOptions::run_info`](super::McapOptions::run_info).
    pub const RUN_METADATA: &str = "cleft.run";
}

/// Options of [`McapRecorder`]; `McapOptions::default()` is the recommended setting.
#[derive(Debug, Clone)]
pub struct McapOptions {
    /// Field that colours the hull. Default: major principal stress.
    pub coloring: HullColoring,
    /// Range of the colour map. Default: per frame, stated in the entity metadata.
    pub color_range: ColorRange,
    /// Mapping of simulation time / step to log time. Default: 1 s simulated = 1 s log.
    pub clock: LogClock,
    /// zstd worker threads. Default 1: one background thread compresses while the solver
    /// steps, instead of `mcap`'s default of one per physical core which competes with rayon.
    /// 0 compresses inline on the calling thread.
    pub compression_threads: u32,
    /// Write the `/hull` scene with each frame. Default true; false keeps only exact frames
    /// (≈ 3× smaller files, faster).
    pub write_hull: bool,
    /// Key/values written once as the `cleft.run` metadata record (command line, version, …).
    pub run_info: Vec<(String, String)>,
}

impl Default for McapOptions {
    fn default() -> Self {
        Self {
            coloring: HullColoring::default(),
            color_range: ColorRange::default(),
            clock: LogClock::default(),
            compression_threads: 1,
            write_hull: true,
            run_info: Vec::new(),
        }
    }
}

/// What [`McapRecorder::finish`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct McapStats {
    /// The final file.
    pub path: PathBuf,
    /// Frames written (each is one `/frame` and, if enabled, one `/hull` message).
    pub frames: u64,
    /// `/energies` messages.
    pub energies: u64,
    /// `/metrics` messages.
    pub metrics: u64,
    /// Whether the summary says `complete = true`.
    pub complete: bool,
}

struct Channels {
    hull: u16,
    frame: u16,
    topology: u16,
    energies: u16,
    metrics: u16,
}

struct OwnedTopology {
    n_nodes: usize,
    triangles: Vec<[u32; 3]>,
    bars: Vec<[u32; 2]>,
}

impl OwnedTopology {
    fn view(&self) -> Topology<'_> {
        Topology {
            n_nodes: self.n_nodes,
            triangles: &self.triangles,
            bars: &self.bars,
        }
    }
}

struct Open {
    writer: mcap::Writer<BufWriter<File>>,
    channels: Channels,
    sequence: u32,
}

/// Streams a run into an MCAP file.
///
/// The file is written as `PATH.partial` and renamed to `PATH` by [`finish`](Self::finish) /
/// [`finish_incomplete`](Self::finish_incomplete) (or by `Drop`, which finishes as incomplete),
/// after the `cleft.summary` metadata record (`complete = "true"/"false"`) is written. A
/// killed process leaves only `PATH.partial`.
///
/// ```no_run
/// use cleft_record::{Energies, Frame, McapOptions, McapRecorder, Topology};
/// let pos = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
/// let tris = [[0u32, 1, 2]];
/// let topo = Topology { n_nodes: 3, triangles: &tris, bars: &[] };
/// let mut rec = McapRecorder::create("run.mcap", topo, McapOptions::default())?;
/// let stress = [[1e6, 0.0, 0.0]];
/// rec.write_frame(&Frame { stress: &stress, ..Frame::new(0.0, 0, &pos) })?;
/// rec.write_energies(&Energies { time: 0.0, step: 0, ..Default::default() })?;
/// rec.write_metrics(0.0, 0, &[("volume_m3", 1.0)])?;
/// rec.finish()?;
/// # Ok::<(), cleft_record::RecordError>(())
/// ```
pub struct McapRecorder {
    open: Option<Open>,
    path: PathBuf,
    partial: PathBuf,
    topo: OwnedTopology,
    options: McapOptions,
    clock: MonotonicClock,
    scene: SceneBuilder,
    bytes: Vec<u8>,
    text: String,
    summary: BTreeMap<String, String>,
    frames: u64,
    energies: u64,
    metrics: u64,
    last_time: f64,
    last_step: u64,
}

impl std::fmt::Debug for McapRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapRecorder")
            .field("path", &self.path)
            .field("frames", &self.frames)
            .finish_non_exhaustive()
    }
}

impl McapRecorder {
    /// Creates `path.partial`, writes the schemas, channels, the `/topology` message and the
    /// `cleft.run` metadata.
    pub fn create(
        path: impl AsRef<Path>,
        topology: Topology<'_>,
        options: McapOptions,
    ) -> Result<Self> {
        topology.validate()?;
        let path = path.as_ref().to_path_buf();
        let partial = partial_path(&path);
        let file = File::create(&partial).map_err(io_err(&partial))?;
        let mcap_err = |source| RecordError::Mcap {
            path: partial.clone(),
            source,
        };
        let mut writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_threads(options.compression_threads)
            .profile("")
            .library(concat!("cleft-record ", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::with_capacity(1 << 20, file))
            .map_err(mcap_err)?;

        let none = BTreeMap::new();
        let s = SceneUpdate::get_schema().expect("foxglove ships the SceneUpdate schema");
        let hull_schema = writer
            .add_schema(&s.name, &s.encoding, &s.data)
            .map_err(mcap_err)?;
        let hull = writer
            .add_channel(hull_schema, topics::HULL, "protobuf", &none)
            .map_err(mcap_err)?;
        let frame_schema = writer
            .add_schema(
                "cleft.Frame",
                topics::BINARY_ENCODING,
                FRAME_SCHEMA_TEXT.as_bytes(),
            )
            .map_err(mcap_err)?;
        let frame = writer
            .add_channel(frame_schema, topics::FRAME, topics::BINARY_ENCODING, &none)
            .map_err(mcap_err)?;
        let topo_schema = writer
            .add_schema(
                "cleft.Topology",
                topics::BINARY_ENCODING,
                TOPOLOGY_SCHEMA_TEXT.as_bytes(),
            )
            .map_err(mcap_err)?;
        let topo_ch = writer
            .add_channel(
                topo_schema,
                topics::TOPOLOGY,
                topics::BINARY_ENCODING,
                &none,
            )
            .map_err(mcap_err)?;
        let en_schema = writer
            .add_schema(
                "cleft.Energies",
                "jsonschema",
                json::ENERGIES_SCHEMA.as_bytes(),
            )
            .map_err(mcap_err)?;
        let energies = writer
            .add_channel(en_schema, topics::ENERGIES, "json", &none)
            .map_err(mcap_err)?;
        let me_schema = writer
            .add_schema(
                "cleft.Metrics",
                "jsonschema",
                json::METRICS_SCHEMA.as_bytes(),
            )
            .map_err(mcap_err)?;
        let metrics = writer
            .add_channel(me_schema, topics::METRICS, "json", &none)
            .map_err(mcap_err)?;

        if !options.run_info.is_empty() {
            writer
                .write_metadata(&Metadata {
                    name: topics::RUN_METADATA.into(),
                    metadata: options.run_info.iter().cloned().collect(),
                })
                .map_err(mcap_err)?;
        }
        let mut bytes = Vec::new();
        layout::encode_topology(&topology, &mut bytes);
        writer
            .write_to_known_channel(
                &MessageHeader {
                    channel_id: topo_ch,
                    sequence: 0,
                    log_time: 0,
                    publish_time: 0,
                },
                &bytes,
            )
            .map_err(mcap_err)?;

        let clock = MonotonicClock::new(options.clock);
        Ok(Self {
            open: Some(Open {
                writer,
                channels: Channels {
                    hull,
                    frame,
                    topology: topo_ch,
                    energies,
                    metrics,
                },
                sequence: 1,
            }),
            path,
            partial,
            topo: OwnedTopology {
                n_nodes: topology.n_nodes,
                triangles: topology.triangles.to_vec(),
                bars: topology.bars.to_vec(),
            },
            options,
            clock,
            scene: SceneBuilder::new(),
            bytes,
            text: String::new(),
            summary: BTreeMap::new(),
            frames: 0,
            energies: 0,
            metrics: 0,
            last_time: f64::NAN,
            last_step: 0,
        })
    }

    /// The final path (without `.partial`).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Frames written so far.
    pub fn frames_written(&self) -> u64 {
        self.frames
    }

    fn put(&mut self, channel: fn(&Channels) -> u16, log_time: u64, which: Buf) -> Result<()> {
        let open = self.open.as_mut().expect("recorder used after finish");
        let header = MessageHeader {
            channel_id: channel(&open.channels),
            sequence: open.sequence,
            log_time,
            publish_time: log_time,
        };
        open.sequence = open.sequence.wrapping_add(1);
        let data = match which {
            Buf::Bytes => &self.bytes[..],
            Buf::Text => self.text.as_bytes(),
        };
        open.writer
            .write_to_known_channel(&header, data)
            .map_err(|source| RecordError::Mcap {
                path: self.partial.clone(),
                source,
            })
    }

    /// Writes one frame: `/frame` (exact numbers) and, unless disabled, `/hull` (the scene).
    pub fn write_frame(&mut self, frame: &Frame<'_>) -> Result<()> {
        let topo = self.topo.view();
        frame.validate(&topo)?;
        let t = self.clock.log_time(frame.time, frame.step);
        if self.options.write_hull {
            let scene = self.scene.build(
                &topo,
                frame,
                self.options.coloring,
                self.options.color_range,
                t,
            )?;
            self.bytes.clear();
            prost::Message::encode(scene, &mut self.bytes)
                .expect("a Vec<u8> grows, so encoding cannot run out of space");
            self.put(|c| c.hull, t, Buf::Bytes)?;
        }
        layout::encode_frame(frame, &mut self.bytes);
        self.put(|c| c.frame, t, Buf::Bytes)?;
        self.frames += 1;
        self.last_time = frame.time;
        self.last_step = frame.step;
        Ok(())
    }

    /// Writes one `/energies` message.
    pub fn write_energies(&mut self, e: &Energies) -> Result<()> {
        let t = self.clock.log_time(e.time, e.step);
        json::energies(&mut self.text, e);
        self.put(|c| c.energies, t, Buf::Text)?;
        self.energies += 1;
        Ok(())
    }

    /// Writes one `/metrics` message with `time`, `step` and the named numbers (names are
    /// free; keep them stable over a run so Foxglove can plot `/metrics.NAME`).
    pub fn write_metrics(&mut self, time: f64, step: u64, values: &[(&str, f64)]) -> Result<()> {
        let t = self.clock.log_time(time, step);
        json::metrics(&mut self.text, time, step, values);
        self.put(|c| c.metrics, t, Buf::Text)?;
        self.metrics += 1;
        Ok(())
    }

    /// Adds a key/value to the `cleft.summary` metadata written at finish (e.g. the JSON
    /// summary of the run, or `"converged" = "true"`). Later values replace earlier ones.
    pub fn set_summary(&mut self, key: impl Into<String>, value: impl Into<String>) {
        self.summary.insert(key.into(), value.into());
    }

    /// Finishes a run that completed: writes `cleft.summary` with `complete = "true"`, the
    /// MCAP summary section, and renames `PATH.partial` to `PATH`.
    pub fn finish(mut self) -> Result<McapStats> {
        self.finish_inner(true, "")
    }

    /// Finishes an interrupted run (Ctrl-C, error, non-convergence that stops the run): the
    /// same as [`finish`](Self::finish) with `complete = "false"` and `reason` in the summary.
    pub fn finish_incomplete(mut self, reason: &str) -> Result<McapStats> {
        self.finish_inner(false, reason)
    }

    fn finish_inner(&mut self, complete: bool, reason: &str) -> Result<McapStats> {
        let Some(mut open) = self.open.take() else {
            unreachable!("finish consumes the recorder, Drop checks `open`")
        };
        let mcap_err = |source| RecordError::Mcap {
            path: self.partial.clone(),
            source,
        };
        let mut meta = self.summary.clone();
        meta.insert("complete".into(), complete.to_string());
        if !reason.is_empty() {
            meta.insert("reason".into(), reason.into());
        }
        meta.insert("frames".into(), self.frames.to_string());
        meta.insert("energies".into(), self.energies.to_string());
        meta.insert("metrics".into(), self.metrics.to_string());
        meta.insert("last_step".into(), self.last_step.to_string());
        meta.insert("last_time".into(), format!("{:?}", self.last_time));
        meta.insert("n_nodes".into(), self.topo.n_nodes.to_string());
        meta.insert("n_triangles".into(), self.topo.triangles.len().to_string());
        meta.insert("n_bars".into(), self.topo.bars.len().to_string());
        let _ = open.channels.topology;
        open.writer
            .write_metadata(&Metadata {
                name: topics::SUMMARY_METADATA.into(),
                metadata: meta,
            })
            .map_err(mcap_err)?;
        open.writer.finish().map_err(mcap_err)?;
        let buf = open.writer.into_inner();
        let file = buf.into_inner().map_err(|e| RecordError::Io {
            path: self.partial.clone(),
            source: e.into_error(),
        })?;
        drop(file);
        promote(&self.partial, &self.path)?;
        Ok(McapStats {
            path: self.path.clone(),
            frames: self.frames,
            energies: self.energies,
            metrics: self.metrics,
            complete,
        })
    }
}

enum Buf {
    Bytes,
    Text,
}

impl Drop for McapRecorder {
    /// A recorder dropped without `finish` (early return, panic unwinding) still leaves a
    /// valid file, marked `complete = "false"`; errors are ignored here.
    fn drop(&mut self) {
        if self.open.is_some() {
            let _ = self.finish_inner(false, "recorder dropped without finish()");
        }
    }
}
