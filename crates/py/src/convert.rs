//! Type conversions between the core's plain data and Python objects: `serde_json::Value` → dict /
//! list / float, fixed-size row vectors → 2-D numpy arrays handed over without a copy.

use numpy::ndarray::{Array1, Array2};
use numpy::{Element, IntoPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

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
