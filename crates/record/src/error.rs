//! The one error type of the crate: every variant names the file or the field at fault.

use std::path::PathBuf;

/// Errors of the writers and of the run-file reader. Each variant names the offending file, field
/// or index and says what was expected, so a caller can fix its input without reading this crate.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file system refused a create, write or rename.
    #[error("cannot write {path}: {source} (check that the folder exists and is writable)")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A run file could not be read.
    #[error("cannot read {path}: {source} (check the path)")]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The MCAP library reported an error while writing.
    #[error("MCAP writer failed on {path}: {source}")]
    Mcap {
        path: PathBuf,
        #[source]
        source: mcap::McapError,
    },
    /// The MCAP library could not read a run file (not MCAP, or cut off before its topology).
    #[error("{path}: not MCAP, or cut off before the mesh it records ({source})")]
    McapRead {
        path: PathBuf,
        #[source]
        source: mcap::McapError,
    },
    /// A slice has the wrong length for the mesh it describes.
    #[error("{field}: expected {expected} values (one per {per}), got {got}")]
    Length {
        field: String,
        expected: usize,
        got: usize,
        per: &'static str,
    },
    /// A triangle or bar refers to a node that does not exist.
    #[error("{what} {index} refers to node {node}, but the mesh has only {n_nodes} nodes")]
    NodeIndex {
        what: &'static str,
        index: usize,
        node: u32,
        n_nodes: usize,
    },
    /// The hull colouring needs a field the frame did not provide.
    #[error(
        "hull colouring {coloring} needs frame field `{field}`, which is empty: pass it in Frame or choose another HullColoring"
    )]
    MissingColorField {
        coloring: &'static str,
        field: &'static str,
    },
    /// A figure could not be drawn or encoded.
    #[error("figure {path}: {reason}")]
    Figure { path: PathBuf, reason: String },
    /// A buffer handed to a decoder is not a valid message of this crate's layout.
    #[error("cannot decode {what}: {reason}")]
    Decode { what: &'static str, reason: String },
}

/// Result with [`RecordError`].
pub type Result<T> = std::result::Result<T, RecordError>;

pub(crate) fn io_err(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> RecordError + '_ {
    move |source| RecordError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Checks that `got == expected` for a field, naming it in the error.
pub(crate) fn check_len(field: &str, got: usize, expected: usize, per: &'static str) -> Result<()> {
    if got == expected {
        Ok(())
    } else {
        Err(RecordError::Length {
            field: field.to_string(),
            expected,
            got,
            per,
        })
    }
}
