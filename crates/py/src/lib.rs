//! The Python module `cleft._cleft`: a thin layer that converts types, releases the GIL while the
//! solver runs, and maps errors to the `cleft` exception hierarchy. No physics lives here.

use pyo3::prelude::*;

mod cleft_test;
mod convert;
mod errors;
mod inflate;
mod materials;
mod observer;
mod procedures;
mod shear;

#[pymodule]
fn _cleft(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    materials::register(m)?;
    procedures::register(m)?;
    Ok(())
}
