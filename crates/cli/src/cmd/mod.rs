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

/// The `--out` folder made before a run starts (core `create_out_dir`), so one that cannot be
/// made is bad input named as the flag (exit 2), not an I/O failure after the model was built.
pub fn create_out_dir(dir: Option<&Path>) -> anyhow::Result<()> {
    match dir {
        Some(dir) => cleft_core::record_observer::create_out_dir(dir)
            .map_err(|e| crate::error::input(format!("--out {e}"))),
        None => Ok(()),
    }
}
