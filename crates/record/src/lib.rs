//! Trajectory files and figures of cleft, from plain slices.
//!
//! This crate knows nothing of the solver's types: every writer takes node positions
//! `&[[f64; 3]]`, triangles `&[[u32; 3]]`, bars `&[[u32; 2]]` and per-node / per-element
//! numbers. File layouts are documented in `docs/file-formats.md`.
//!
//! - [`McapRecorder`]: one MCAP file per run — `/hull` (`foxglove.SceneUpdate`, the hull
//!   coloured by σ1 or wrinkle state, playable in Foxglove), `/frame` (exact numbers,
//!   [`layout`]), `/topology`, `/energies` and `/metrics` (JSON, chartable in Foxglove's Plot
//!   panel), and a `cleft.summary` metadata record saying whether the run completed.
//! - [`VtuSeries`]: one `.vtu` per frame plus a `.pvd` collection for ParaView.
//! - [`figure`]: PNG heat maps and line plots with a built-in bitmap font.
//!
//! Every file is written under `NAME.partial` and renamed when complete ([`partial_path`]).
//!
//! Wiring in an observer:
//!
//! ```no_run
//! use cleft_record::*;
//! # let (positions, triangles, stress, state): (Vec<[f64;3]>, Vec<[u32;3]>, Vec<[f64;3]>, Vec<u8>) = Default::default();
//! let topo = Topology { n_nodes: positions.len(), triangles: &triangles, bars: &[] };
//! let mut mcap = McapRecorder::create("out/run.mcap", topo, McapOptions::default())?;
//! let mut vtu = VtuSeries::create("out", "run", topo)?;
//! // every frame:
//! let frame = Frame { stress: &stress, state: &state, ..Frame::new(0.1, 10, &positions) };
//! mcap.write_frame(&frame)?;
//! mcap.write_energies(&Energies { time: 0.1, step: 10, kinetic: 1.0, ..Default::default() })?;
//! vtu.write_frame(0.1, 10, &positions, &[], &[Field::triple("stress", &stress)], &[])?;
//! // at the end (or on Ctrl-C: mcap.finish_incomplete("interrupted"))
//! mcap.finish()?;
//! vtu.finish()?;
//! # Ok::<(), RecordError>(())
//! ```

mod clock;
pub mod color;
mod error;
pub mod figure;
mod json;
pub mod layout;
mod mcap_recorder;
mod mesh;
mod partial;
pub mod read;
mod scene;
mod vtu;

pub use clock::LogClock;
pub use error::{RecordError, Result};
pub use json::{ENERGIES_SCHEMA, METRICS_SCHEMA};
pub use mcap_recorder::{McapOptions, McapRecorder, McapStats, topics};
pub use mesh::{Energies, Frame, Topology, edge_cross, major_principal, wrinkle_state};
pub use partial::partial_path;
pub use read::{RunScan, scan_run};
pub use scene::{ColorRange, HullColoring};
pub use vtu::{Field, FieldValues, VtuSeries};
