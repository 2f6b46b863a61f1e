//! Errors of the geometry crate. Each names the file and field (or index) and says how to fix it.

use thiserror::Error;

/// Why a design file was rejected.
#[derive(Debug, Error)]
pub enum DesignError {
    /// The file could not be read.
    #[error("design file {file}: cannot read it: {message}")]
    Io {
        /// Path of the file.
        file: String,
        /// The operating system's reason.
        message: String,
    },
    /// The TOML is malformed, has an unknown key, a missing key or a value of the wrong type.
    #[error(
        "design file {file}: {message}\n  fix: correct or remove the key named above (see data/designs/*.toml for the accepted fields)"
    )]
    Parse {
        /// Path of the file.
        file: String,
        /// The TOML reader's message (it names the key and the line).
        message: String,
    },
    /// A field has a value that is out of range.
    #[error("design file {file}: field `{field}` = {value}: {problem}\n  fix: {fix}")]
    Field {
        /// Path of the file.
        file: String,
        /// Dotted name of the field, e.g. `film.thickness_m`.
        field: String,
        /// The offending value as written.
        value: String,
        /// What is wrong with it.
        problem: String,
        /// How to fix it.
        fix: String,
    },
    /// `--pattern NAME` asked for an alternative the file does not define.
    #[error(
        "design file {file}: no alternative pattern `{name}`; the file defines: {available}\n  fix: pass one of those names, or add [alternative_patterns.{name}] to the file"
    )]
    UnknownAlternative {
        /// Path of the file.
        file: String,
        /// The requested name.
        name: String,
        /// Names that exist.
        available: String,
    },
}

/// Why a mesh could not be built.
#[derive(Debug, Error)]
pub enum MeshError {
    /// A resolution string or number that we cannot use.
    #[error(
        "resolution `{given}`: {problem}\n  fix: use coarse, medium, thesis, fine, or MxQ with M an even number of divisions along the gore (>= 2) and Q an even number of triangles across half a lobe (>= 2), e.g. 68x2"
    )]
    Resolution {
        /// What was given.
        given: String,
        /// What is wrong.
        problem: String,
    },
}
