//! The procedures of `cleft._cleft`, one file each: [`crate::shear`], [`crate::inflate`],
//! [`crate::cleft_test`].

use pyo3::prelude::*;

/// Add every procedure to `_cleft`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    crate::shear::register(m)?;
    crate::inflate::register(m)?;
    crate::cleft_test::register(m)?;
    Ok(())
}
