//! Write-to-temporary-then-rename: a file only appears under its final name once complete.
//!
//! Naming: the final path with `.partial` appended (`run.mcap` is written as
//! `run.mcap.partial`, `shear_000003.vtu` as `shear_000003.vtu.partial`). A run killed before
//! it finalises (SIGKILL, power loss, abort) therefore leaves only `*.partial` files, never a
//! truncated file that looks finished.

use std::path::{Path, PathBuf};

use crate::error::{Result, io_err};

/// `path` with `.partial` appended to its file name.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// Renames `partial` onto `final_path` (atomic on one file system; replaces an older file).
pub(crate) fn promote(partial: &Path, final_path: &Path) -> Result<()> {
    std::fs::rename(partial, final_path).map_err(io_err(final_path))
}

/// Writes `bytes` to `path` through its `.partial` name, so readers never see half a file.
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = partial_path(path);
    std::fs::write(&tmp, bytes).map_err(io_err(&tmp))?;
    promote(&tmp, path)
}
