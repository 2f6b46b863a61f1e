//! Reading a run file back: one pass over an MCAP file written by [`crate::McapRecorder`],
//! decoding the topology, every exact frame (handed to a visitor, so a long run is never held in
//! memory whole), the last energy and metric messages and the metadata records.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use crate::error::{RecordError, Result};
use crate::layout::{DecodedFrame, DecodedTopology, decode_frame, decode_topology};
use crate::mcap_recorder::topics;

/// What one pass over a run file found.
#[derive(Debug, Clone, Default)]
pub struct RunScan {
    /// The mesh topology (`/topology`), if the file has one.
    pub topology: Option<DecodedTopology>,
    /// Number of `/frame` messages.
    pub n_frames: usize,
    /// The last exact frame.
    pub last_frame: Option<DecodedFrame>,
    /// The last `/energies` message, as JSON.
    pub last_energies: Option<serde_json::Value>,
    /// Number of `/energies` messages.
    pub n_energies: usize,
    /// The last `/metrics` message, as JSON.
    pub last_metrics: Option<serde_json::Value>,
    /// Metadata records by name (`cleft.run`, `cleft.summary`).
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// The file ends inside a record (a `.partial` file of a run still writing or killed,
    /// or a cut copy): everything before it was read, the rest is lost.
    pub truncated: bool,
}

impl RunScan {
    /// Whether the `cleft.summary` record says the run completed (`complete = "true"`). A file
    /// without that record (a `.partial` file of a killed run) did not.
    pub fn complete(&self) -> bool {
        self.metadata
            .get(topics::SUMMARY_METADATA)
            .and_then(|m| m.get("complete"))
            .is_some_and(|v| v == "true")
    }
}

/// Reads the run file at `path`, calling `on_frame(index, frame)` for every exact frame in file
/// order. The topology message precedes the frames in files this crate writes, so it is
/// available in the returned scan. A file that ends inside a record after its topology (a run
/// still writing, or killed) is read as far as it is intact and flagged
/// [`truncated`](RunScan::truncated); one that breaks off before is an error.
pub fn scan_run(
    path: impl AsRef<Path>,
    mut on_frame: impl FnMut(usize, &DecodedFrame) -> Result<()>,
) -> Result<RunScan> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|source| RecordError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mcap_err = |source| RecordError::McapRead {
        path: path.to_path_buf(),
        source,
    };
    let mut topics_by_id: HashMap<u16, String> = HashMap::new();
    let mut scan = RunScan::default();
    let mut last_frame_bytes: Option<Vec<u8>> = None;
    for record in mcap::read::ChunkFlattener::new(&bytes).map_err(mcap_err)? {
        let record = match record {
            Ok(r) => r,
            Err(e) if scan.topology.is_none() => return Err(mcap_err(e)),
            Err(_) => {
                scan.truncated = true;
                break;
            }
        };
        match record {
            mcap::records::Record::Channel(c) => {
                topics_by_id.insert(c.id, c.topic);
            }
            mcap::records::Record::Message { header, data } => {
                let topic = topics_by_id
                    .get(&header.channel_id)
                    .map(String::as_str)
                    .unwrap_or("");
                match topic {
                    topics::TOPOLOGY => scan.topology = Some(decode_topology(&data)?),
                    topics::FRAME => {
                        let frame = decode_frame(&data)?;
                        on_frame(scan.n_frames, &frame)?;
                        scan.n_frames += 1;
                        last_frame_bytes = Some(data.into_owned());
                    }
                    topics::ENERGIES => {
                        scan.n_energies += 1;
                        scan.last_energies = serde_json::from_slice(&data).ok();
                    }
                    topics::METRICS => scan.last_metrics = serde_json::from_slice(&data).ok(),
                    _ => {}
                }
            }
            mcap::records::Record::Metadata(m) => {
                scan.metadata.insert(m.name, m.metadata);
            }
            _ => {}
        }
    }
    if let Some(b) = last_frame_bytes {
        scan.last_frame = Some(decode_frame(&b)?);
    }
    Ok(scan)
}
