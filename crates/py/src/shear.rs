//! `cleft._cleft.shear`: parse the arguments like `cleft shear`, run the core's shear test with
//! the GIL released and a [`PyProgress`] observer, hand the results to Python (summary dict +
//! numpy arrays). No physics here.

use std::path::{Path, PathBuf};

use cleft_core::CoreError;
use cleft_core::materials::sf420::Superposition;
use cleft_core::observer::{Observer, Observers};
use cleft_core::procedure::shear::{self as core_shear, ShearConfig, ShearMethod, ShearResult};
use cleft_core::record_observer::{RecordObserver, RecordOptions};
use cleft_core::summary::ShearCase;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{FilmArrays, flatten, json_to_py, matrix, vector};
use crate::errors;
use crate::observer::PyProgress;

/// Everything a shear run hands back, as plain data built while detached.
struct ShearOut {
    result: ShearResult,
    summary: serde_json::Value,
    files: Vec<String>,
    reference_positions: Vec<f64>,
    positions: Vec<f64>,
    triangles: Vec<u32>,
    film: FilmArrays,
    history: [Vec<f64>; 5],
}

/// Mesh size limits of `cleft shear --triangles` (4: one cell split twice is the smallest
/// rectangle; 5 000 000: beyond that a run does not fit this machine's memory comfortably).
const TRIANGLES: (i64, i64) = (4, 5_000_000);
/// Pseudoelastic increments per ramp that the SF420 law supports (PHYSICS.md §4.5).
const INCREMENTS: (i64, i64) = (1, 3);

fn in_range(py: Python<'_>, field: &str, v: i64, (lo, hi): (i64, i64)) -> PyResult<usize> {
    if (lo..=hi).contains(&v) {
        Ok(v as usize)
    } else {
        Err(errors::input(
            py,
            Some(field),
            None,
            format!("{v}: give a number between {lo} and {hi}"),
        ))
    }
}

fn method(py: Python<'_>, m: &str) -> PyResult<ShearMethod> {
    match m {
        "quasi-static" => Ok(ShearMethod::QuasiStatic),
        "explicit" => Ok(ShearMethod::Explicit),
        _ => Err(errors::input(
            py,
            Some("method"),
            None,
            format!("'{m}' is not a shear method; use 'quasi-static' or 'explicit'"),
        )),
    }
}

/// The shear configuration from the Python arguments, with the defaults of `cleft shear`
/// (test "b", 2 increments). `tests_file` is `sf420_shear_tests.csv` (found by the wrapper).
fn shear_config(
    py: Python<'_>,
    material: &str,
    test: Option<&str>,
    increments: i64,
    method_name: &str,
    triangles: i64,
    tests_file: Option<&str>,
    superposition: Superposition,
) -> PyResult<ShearConfig> {
    let m = method(py, method_name)?;
    let n = in_range(py, "triangles", triangles, TRIANGLES)?;
    let inc = in_range(py, "increments", increments, INCREMENTS)?;
    match material {
        "isotropic" => Ok(ShearConfig::isotropic(n, m)),
        "sf420" => {
            let path = tests_file.ok_or_else(|| {
                errors::input(
                    py,
                    Some("tests_file"),
                    None,
                    "data/sf420_shear_tests.csv was not found; set CLEFT_DATA to the data \
                     folder or pass tests_file="
                        .into(),
                )
            })?;
            let tests = core_shear::read_sf420_tests(std::path::Path::new(path))
                .map_err(|e| errors::core(py, e))?;
            let name = test.unwrap_or("b");
            let t = tests.iter().find(|t| t.test == name).ok_or_else(|| {
                let known: Vec<&str> = tests.iter().map(|t| t.test.as_str()).collect();
                errors::input(
                    py,
                    Some("test"),
                    Some(path),
                    format!("no SF420 test '{name}'; the file has {}", known.join(", ")),
                )
            })?;
            Ok(ShearConfig::sf420_with(t, inc, n, m, superposition))
        }
        _ => Err(errors::input(
            py,
            Some("material"),
            None,
            format!("'{material}' is not a shear material; use 'isotropic' or 'sf420'"),
        )),
    }
}

/// Run with the observers, record into `out` (as `cleft shear --out` does: `shear.mcap`, the
/// VTU series, `force_history.csv`), extract the arrays. Runs detached from the interpreter.
fn run_detached(
    cfg: &ShearConfig,
    case: ShearCase<'_>,
    out: Option<&Path>,
    obs: &mut PyProgress,
) -> cleft_core::Result<ShearOut> {
    let mut rec = match out {
        Some(dir) => {
            let (model, _, _) = core_shear::rectangle_model(cfg)?;
            Some(RecordObserver::create(
                dir,
                "shear",
                &model,
                RecordOptions::default(),
            )?)
        }
        None => None,
    };
    let run = {
        let mut list: Vec<&mut dyn Observer> = vec![obs];
        if let Some(r) = rec.as_mut() {
            list.push(r);
        }
        core_shear::run_shear(cfg, &mut Observers(list))
    };
    let (sim, result) = match run {
        Ok(v) => v,
        Err(e) => {
            if let Some(r) = rec {
                let interrupted = matches!(e, CoreError::Interrupted { .. });
                let _ = r.finish(false, if interrupted { "interrupted" } else { "failed" });
            }
            return Err(e);
        }
    };
    let mut files = Vec::new();
    if let (Some(mut r), Some(dir)) = (rec, out) {
        r.summary("sigma1_mid_MPa", &format!("{}", result.sigma1_mid / 1e6));
        r.summary("shear_force_N", &format!("{}", result.shear_force));
        files.extend(r.finish(true, "")?);
        let csv = dir.join("force_history.csv");
        result.write_force_history(&csv)?;
        files.push(csv);
    }
    let h = &result.history;
    Ok(ShearOut {
        summary: result.summary(case, cfg.method),
        files: files.iter().map(|p| p.display().to_string()).collect(),
        reference_positions: flatten(&sim.model.x0),
        positions: flatten(&sim.state.x),
        triangles: flatten(&sim.model.triangles.nodes),
        film: FilmArrays::new(&sim),
        history: [
            h.iter().map(|s| s.time).collect(),
            h.iter().map(|s| s.displacement).collect(),
            h.iter().map(|s| s.shear_force).collect(),
            h.iter().map(|s| s.strain_energy).collect(),
            h.iter().map(|s| s.kinetic_energy).collect(),
        ],
        result,
    })
}

/// `_cleft.shear(...)` → dict with `summary`, the arrays, `history`, `segments`, `files`; see
/// `cleft.shear` for the arguments.
#[pyfunction]
#[pyo3(signature = (material, test, increments, method, triangles, out, progress, tests_file, superposition))]
fn shear<'py>(
    py: Python<'py>,
    material: &str,
    test: Option<&str>,
    increments: i64,
    method: &str,
    triangles: i64,
    out: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
    tests_file: Option<&str>,
    superposition: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let sup = match superposition {
        "separate" => Superposition::Separate,
        "coupled" => Superposition::Coupled,
        _ => {
            return Err(errors::input(
                py,
                Some("superposition"),
                None,
                format!("'{superposition}' is not a superposition; use 'separate' or 'coupled'"),
            ));
        }
    };
    let cfg = shear_config(
        py, material, test, increments, method, triangles, tests_file, sup,
    )?;
    let case = match material {
        "isotropic" => ShearCase::Isotropic,
        _ => ShearCase::Sf420 {
            test: test.unwrap_or("b"),
            increments: cfg.increments,
        },
    };
    let mut obs = PyProgress::new(progress);
    errors::out_dir(py, out.as_deref())?;
    let run = obs.detach_watching(py, |obs| run_detached(&cfg, case, out.as_deref(), obs));
    if let Some(e) = obs.take_error() {
        // the callback raised, or Ctrl-C (KeyboardInterrupt): the solver stopped and the files
        // were finalised as incomplete; raise that exception, not the core's Interrupted
        return Err(e);
    }
    let mut o = run.map_err(|e| errors::core(py, e))?;
    if material == "sf420" {
        // as `cleft shear --json` reports it
        o.summary["superposition"] = serde_json::json!(superposition);
    }
    let d = PyDict::new(py);
    d.set_item("summary", json_to_py(py, &o.summary)?)?;
    d.set_item("reference_positions", matrix(py, o.reference_positions, 3))?;
    d.set_item("positions", matrix(py, o.positions, 3))?;
    d.set_item("triangles", matrix(py, o.triangles, 3))?;
    o.film.into_dict(py, &d)?;
    let hist = PyDict::new(py);
    let names = [
        "time",
        "displacement",
        "shear_force",
        "strain_energy",
        "kinetic_energy",
    ];
    for (name, v) in names.into_iter().zip(o.history) {
        hist.set_item(name, vector(py, v))?;
    }
    d.set_item("history", hist)?;
    let seg = serde_json::json!({
        "strain_energy": o.result.segment_strain_energy,
        "shear_force": o.result.segment_shear_force,
    });
    d.set_item("segments", json_to_py(py, &seg)?)?;
    d.set_item(
        "corners",
        json_to_py(
            py,
            &serde_json::to_value(&o.result.corners).unwrap_or_default(),
        )?,
    )?;
    d.set_item("files", o.files)?;
    d.set_item("progress_calls", obs.calls)?;
    Ok(d)
}

/// Add `shear` to `_cleft`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(shear, m)?)?;
    Ok(())
}
