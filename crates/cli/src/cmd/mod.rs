//! One module per subcommand.
pub mod cleft_test;
pub mod design;
pub mod design_load;
pub mod inflate;
pub mod inspect;
pub mod materials;
pub mod relaxation;
pub mod shear;

use std::path::Path;

/// Creates the `--out` folder (and its parents) before a run starts, so a folder that cannot be
/// made is bad input named as the flag (exit 2), not an I/O failure after the model was built.
pub fn create_out_dir(dir: Option<&Path>) -> anyhow::Result<()> {
    if let Some(dir) = dir {
        if dir.exists() && !dir.is_dir() {
            return Err(crate::error::input(format!(
                "--out {}: is a file, not a folder (give a folder for the run's files)",
                dir.display()
            )));
        }
        std::fs::create_dir_all(dir)
            .map_err(|e| crate::error::input(format!("--out {}: {e}", dir.display())))?;
    }
    Ok(())
}
