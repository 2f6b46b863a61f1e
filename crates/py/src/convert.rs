//! Type conversions between the core's plain data and Python objects: `serde_json::Value` → dict /
//! list / float, fixed-size row vectors → 2-D numpy arrays handed over without a copy.

use cleft_core::Simulation;
use cleft_core::geometry::Design;
use numpy::ndarray::{Array1, Array2};
use numpy::{Element, IntoPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors;

/// A JSON value as the Python object `json.loads` would give (null → None, numbers → int or
/// float, objects → dict with keys in the value's order).
pub fn json_to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(json_to_py(py, x)?)?;
            }
            l.into_any()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// Rows of `N` numbers flattened into one buffer (done once, with the GIL released, by the
/// procedure that extracts its results).
pub fn flatten<T: Copy, const N: usize>(rows: &[[T; N]]) -> Vec<T> {
    rows.iter().flatten().copied().collect()
}

/// A flattened `(len/ncols, ncols)` buffer as a 2-D array; the buffer is moved into numpy (no
/// copy).
pub fn matrix<T: Element>(py: Python<'_>, flat: Vec<T>, ncols: usize) -> Bound<'_, PyAny> {
    let nrows = flat.len() / ncols;
    Array2::from_shape_vec((nrows, ncols), flat)
        .expect("a whole number of rows")
        .into_pyarray(py)
        .into_any()
}

/// A vector as a 1-D array (the buffer is moved into numpy, no copy).
pub fn vector<'py, T: Element>(py: Python<'py>, v: Vec<T>) -> Bound<'py, PyAny> {
    Array1::from_vec(v).into_pyarray(py).into_any()
}

/// The name a design given as a dict has in messages (there is no file).
pub const DESIGN_DICT: &str = "<design dict>";

/// A design from a path (str or `os.PathLike`: read by the core's loader) or a dict (the same
/// layout as the TOML file: serialised to TOML and handed to the same loader, so the checks and
/// the messages are those of a file; the "file" is named `<design dict>`).
pub fn design(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Design> {
    if let Ok(path) = obj.extract::<std::path::PathBuf>() {
        return Design::load(&path).map_err(|e| errors::design(py, e));
    }
    if obj.cast::<PyDict>().is_err() {
        let ty = obj.get_type().name()?;
        return Err(errors::input(
            py,
            Some("design"),
            None,
            format!("is a {ty}; give the path of a design TOML file or a dict of its fields"),
        ));
    }
    // dict → JSON (the json module knows every Python number and container) → TOML text
    let text: String = py
        .import("json")?
        .call_method1("dumps", (obj,))
        .map_err(|e| errors::input(py, Some("design"), None, format!("not serialisable: {e}")))?
        .extract()?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| errors::input(py, Some("design"), None, format!("not serialisable: {e}")))?;
    let toml_text = toml::to_string(&value).map_err(|e| {
        errors::input(
            py,
            Some("design"),
            None,
            format!("cannot be written as TOML ({e}); use numbers, strings, lists and dicts"),
        )
    })?;
    Design::from_toml_str(&toml_text, DESIGN_DICT).map_err(|e| errors::design(py, e))
}

/// Per-triangle stress results of a simulation's last force evaluation, flattened while
/// detached, handed to numpy without copies.
pub struct FilmArrays {
    pk2: Vec<f64>,
    pk2_principal: Vec<f64>,
    cauchy_local: Vec<f64>,
    state: Vec<u8>,
    angle: Vec<f64>,
    energy_density: Vec<f64>,
}

impl FilmArrays {
    /// From [`Simulation::element_stresses`].
    pub fn new(sim: &Simulation) -> Self {
        let st = sim.element_stresses();
        FilmArrays {
            pk2: st.iter().flat_map(|s| s.pk2).collect(),
            pk2_principal: st.iter().flat_map(|s| s.pk2_principal).collect(),
            cauchy_local: st.iter().flat_map(|s| s.cauchy_local).collect(),
            state: st.iter().map(|s| s.state as u8).collect(),
            angle: st.iter().map(|s| s.angle).collect(),
            energy_density: cleft_core::measure::strain_energy_density(sim),
        }
    }

    /// Put `stress_pk2` (m, 3), `principal_pk2` (m, 2), `stress_cauchy_local` (m, 3), `state`
    /// (m,) uint8, `angle` (m,) and `strain_energy_density` (m,) J/m² into `d`.
    pub fn into_dict(self, py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<()> {
        d.set_item("stress_pk2", matrix(py, self.pk2, 3))?;
        d.set_item("principal_pk2", matrix(py, self.pk2_principal, 2))?;
        d.set_item("stress_cauchy_local", matrix(py, self.cauchy_local, 3))?;
        d.set_item("state", vector(py, self.state))?;
        d.set_item("angle", vector(py, self.angle))?;
        d.set_item("strain_energy_density", vector(py, self.energy_density))?;
        Ok(())
    }
}
