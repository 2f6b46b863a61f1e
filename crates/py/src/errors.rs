//! Rust errors → the one Python exception hierarchy of `cleft/errors.py`.
//!
//! The classes are defined in Python (`cleft.errors`: `CleftError`, `InputError` (also a
//! `ValueError`), `DivergedError`, `InterruptedRun`) and imported here, so `cleft.InputError` is
//! the same class whether pure Python or the native layer raised it. The mapping:
//!
//! | core error                                                   | Python            |
//! | ------------------------------------------------------------ | ----------------- |
//! | `BadParameter`, `BadNode`, `BadReference`, `Degenerate*`,    | `InputError`      |
//! | `UnknownSet`, `ConflictingConstraint`, `MasslessNode`, `Input` | (field / path set) |
//! | `Diverged`, `NotConverged`                                   | `DivergedError`   |
//! | `Interrupted`                                                | `InterruptedRun`  |
//! | `Output`                                                     | `CleftError`      |
//! | geometry `DesignError`, `MeshError`                          | `InputError`      |

use cleft_core::CoreError;
use cleft_core::geometry::{DesignError, MeshError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Instantiate `cleft.errors.<class>(message, **kwargs)`. If the Python package cannot be
/// imported (the native module used on its own), fall back to a builtin exception so the
/// message is never lost.
fn make(py: Python<'_>, class: &str, message: String, kwargs: &[(&str, Option<String>)]) -> PyErr {
    let build = || -> PyResult<PyErr> {
        let cls = py.import("cleft.errors")?.getattr(class)?;
        let kw = PyDict::new(py);
        for (k, v) in kwargs {
            kw.set_item(*k, v.as_deref())?;
        }
        let obj = cls.call((message.clone(),), Some(&kw))?;
        Ok(PyErr::from_value(obj))
    };
    build().unwrap_or_else(|_| match class {
        "InputError" => pyo3::exceptions::PyValueError::new_err(message),
        _ => pyo3::exceptions::PyRuntimeError::new_err(message),
    })
}

/// `cleft.InputError(message, field=..., path=...)`: the message names the field itself (the
/// Python class prefixes `path: field `name`: `).
pub fn input(py: Python<'_>, field: Option<&str>, path: Option<&str>, message: String) -> PyErr {
    make(
        py,
        "InputError",
        message,
        &[
            ("field", field.map(str::to_owned)),
            ("path", path.map(str::to_owned)),
        ],
    )
}

/// `cleft.InputError(message)` for a message that already names its file and field (the core's
/// and the design loader's): `path` and `field` are set as attributes without repeating them in
/// the text.
pub fn input_named(
    py: Python<'_>,
    field: Option<&str>,
    path: Option<&str>,
    message: String,
) -> PyErr {
    let e = make(py, "InputError", message, &[]);
    let v = e.value(py);
    // the fallback ValueError has no such attributes to keep: ignore failures
    let _ = v.setattr("field", field);
    let _ = v.setattr("path", path);
    e
}

/// The `out` folder made before a run starts (core `create_out_dir`), so one that cannot be
/// made is an `InputError` naming `out` and the folder (as the CLI exits 2 naming `--out`), not
/// a `CleftError` from the recorder after the model was built.
pub fn out_dir(py: Python<'_>, out: Option<&std::path::Path>) -> PyResult<()> {
    match out.map(cleft_core::record_observer::create_out_dir) {
        Some(Err(CoreError::Input { file, message })) => {
            Err(input(py, Some("out"), Some(&file), message))
        }
        Some(Err(e)) => Err(core(py, e)),
        _ => Ok(()),
    }
}

/// `cleft.DivergedError(message)`.
pub fn diverged(py: Python<'_>, message: String) -> PyErr {
    make(py, "DivergedError", message, &[])
}

/// `cleft.InterruptedRun(message, path=...)`.
pub fn interrupted(py: Python<'_>, message: String, path: Option<&str>) -> PyErr {
    make(
        py,
        "InterruptedRun",
        message,
        &[("path", path.map(str::to_owned))],
    )
}

/// `cleft.CleftError(message)`.
pub fn other(py: Python<'_>, message: String) -> PyErr {
    make(py, "CleftError", message, &[])
}

/// Map a core error. Input errors keep the core's message (it names the index or field and says
/// how to fix it); `field` is set where the variant carries one.
pub fn core(py: Python<'_>, err: CoreError) -> PyErr {
    let msg = err.to_string();
    match &err {
        CoreError::BadParameter { field, .. } => input_named(py, Some(field), None, msg),
        // the Display form starts with the file; pass it as `path` without repeating it
        CoreError::Input { file, message } => input(py, None, Some(file), message.clone()),
        CoreError::DegenerateTriangle { .. }
        | CoreError::DegenerateBar { .. }
        | CoreError::BadNode { .. }
        | CoreError::BadReference { .. }
        | CoreError::UnknownSet { .. }
        | CoreError::ConflictingConstraint { .. }
        | CoreError::MasslessNode { .. } => input_named(py, None, None, msg),
        CoreError::Diverged { .. } | CoreError::NotConverged { .. } => diverged(py, msg),
        CoreError::Interrupted { .. } => interrupted(py, msg, None),
        CoreError::Output(_) => other(py, msg),
    }
}

/// Map a design-file error: `InputError` with `path` = the file (or `<design dict>`) and
/// `field` = the dotted key where the loader names one.
pub fn design(py: Python<'_>, err: DesignError) -> PyErr {
    let msg = err.to_string();
    match &err {
        DesignError::Field { file, field, .. } => input_named(py, Some(field), Some(file), msg),
        DesignError::Io { file, .. }
        | DesignError::Parse { file, .. }
        | DesignError::UnknownAlternative { file, .. } => input_named(py, None, Some(file), msg),
    }
}

/// Map a mesh-resolution error: `InputError` naming the argument `field`.
pub fn mesh(py: Python<'_>, field: &str, err: MeshError) -> PyErr {
    input(py, Some(field), None, err.to_string())
}
