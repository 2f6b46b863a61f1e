//! `cleft._cleft.inflate`: the symmetric inflation (PROCEDURES.md §2) of a design given as a path
//! or a dict, run with the GIL released; the summary is the core's `InflateSummary` serialised,
//! the arrays the solved model's final state and the full hull replicated from it.

use std::path::{Path, PathBuf};

use cleft_core::CoreError;
use cleft_core::geometry::{Design, Resolution};
use cleft_core::measure::tendon_forces;
use cleft_core::observer::{Observer, Observers};
use cleft_core::procedure::inflate::{self as core_inflate, InflateConfig, Symmetry};
use cleft_core::record_observer::{RecordObserver, RecordOptions};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{self, FilmArrays, flatten, json_to_py, matrix, vector};
use crate::errors;
use crate::observer::PyProgress;

/// Plain data built while detached.
struct InflateOut {
    summary: serde_json::Value,
    files: Vec<String>,
    initial_positions: Vec<f64>,
    positions: Vec<f64>,
    triangles: Vec<u32>,
    bars: Vec<u32>,
    film: FilmArrays,
    hull_positions: Vec<f64>,
    hull_triangles: Vec<u32>,
    tendon_forces: Vec<Vec<f64>>,
}

fn symmetry(py: Python<'_>, s: &str) -> PyResult<Symmetry> {
    match s {
        "sector" => Ok(Symmetry::HalfLobeSector),
        "hull" => Ok(Symmetry::FullHull),
        _ => Err(errors::input(
            py,
            Some("symmetry"),
            None,
            format!(
                "'{s}' is not a symmetry; use 'sector' (half a lobe between mirror planes, \
                 replicated) or 'hull' (every lobe)"
            ),
        )),
    }
}

/// Check an override of the design's test load against the design loader's own range for that
/// field (geometry `Design::from_file`): `lo < v < hi`.
fn load_override(
    py: Python<'_>,
    field: &str,
    v: Option<f64>,
    (lo, hi): (f64, f64),
    what: &str,
) -> PyResult<Option<f64>> {
    match v {
        Some(x) if !(x.is_finite() && x > lo && x < hi) => {
            Err(errors::input(py, Some(field), None, format!("{x}: {what}")))
        }
        _ => Ok(v),
    }
}

fn run_detached(
    design: &Design,
    cfg: &InflateConfig,
    out: Option<&Path>,
    obs: &mut PyProgress,
) -> cleft_core::Result<InflateOut> {
    let mut rec = match out {
        Some(dir) => {
            // the model that will be solved (sector or hull), for the file's topology
            let (balloon, _, _) = core_inflate::prepare(design, cfg)?;
            Some(RecordObserver::create(
                dir,
                "inflate",
                &balloon.model,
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
        core_inflate::inflate(design, cfg, &mut Observers(list))
    };
    let inf = match run {
        Ok(v) => v,
        Err(e) => {
            if let Some(r) = rec {
                let interrupted = matches!(e, CoreError::Interrupted { .. });
                let _ = r.finish(false, if interrupted { "interrupted" } else { "failed" });
            }
            return Err(e);
        }
    };
    let summary = serde_json::to_value(&inf.summary)
        .map_err(|e| CoreError::Output(format!("inflation summary: {e}")))?;
    let mut files = Vec::new();
    if let Some(mut r) = rec {
        let s = &inf.summary;
        r.summary("volume_m3", &format!("{}", s.shape.volume_m3));
        r.summary("converged", &format!("{}", s.converged));
        let complete = s.converged;
        files.extend(r.finish(complete, if complete { "" } else { "not converged" })?);
    }
    let hull_triangles = match &inf.sector {
        Some(s) => flatten(&s.hull.triangles),
        None => flatten(&inf.balloon.mesh.triangles),
    };
    Ok(InflateOut {
        summary,
        files: files.iter().map(|p| p.display().to_string()).collect(),
        initial_positions: flatten(&inf.sim.model.x0),
        positions: flatten(&inf.sim.state.x),
        triangles: flatten(&inf.sim.model.triangles.nodes),
        bars: flatten(&inf.sim.model.bars.nodes),
        film: FilmArrays::new(&inf.sim),
        hull_positions: flatten(&inf.hull_positions()),
        hull_triangles,
        tendon_forces: tendon_forces(&inf.balloon, &inf.sim),
    })
}

/// `_cleft.inflate(...)` → dict with `summary`, the arrays, `tendon_forces`, `files`; see
/// `cleft.inflate` for the arguments.
#[pyfunction]
#[pyo3(signature = (design, resolution, symmetry, dp_bottom, gradient, gravity, hold_steps, out, progress))]
fn inflate<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyAny>,
    resolution: &str,
    symmetry: &str,
    dp_bottom: Option<f64>,
    gradient: Option<f64>,
    gravity: Option<f64>,
    hold_steps: i64,
    out: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = convert::design(py, design)?;
    let res: Resolution = resolution
        .parse()
        .map_err(|e| errors::mesh(py, "resolution", e))?;
    let sym = self::symmetry(py, symmetry)?;
    let mut cfg = InflateConfig::for_design(&d, res, sym);
    // the design loader's ranges for the same fields of [test_load]
    if let Some(v) = load_override(
        py,
        "dp_bottom",
        dp_bottom,
        (-1e6, 1e6),
        "give the differential pressure at the bottom fitting in Pa, e.g. 10",
    )? {
        cfg.dp_bottom = v;
    }
    if let Some(v) = load_override(
        py,
        "gradient",
        gradient,
        (-1e-300, 1e6),
        "give the specific buoyancy b >= 0 in Pa/m, e.g. 0.162 (0 for uniform pressure)",
    )? {
        cfg.gradient = v;
    }
    if let Some(v) = load_override(
        py,
        "gravity",
        gravity,
        (-1e-300, 1e3),
        "give gravity >= 0 in m/s^2, e.g. 9.81 (0 switches it off)",
    )? {
        cfg.gravity = v;
    }
    cfg.hold_steps = usize::try_from(hold_steps).map_err(|_| {
        errors::input(
            py,
            Some("hold_steps"),
            None,
            format!("{hold_steps}: give 0 or more constant-load restarts"),
        )
    })?;
    let mut obs = PyProgress::new(progress);
    let run = py.detach(|| run_detached(&d, &cfg, out.as_deref(), &mut obs));
    if let Some(e) = obs.take_error() {
        return Err(e);
    }
    let o = run.map_err(|e| errors::core(py, e))?;
    let r = PyDict::new(py);
    r.set_item("summary", json_to_py(py, &o.summary)?)?;
    r.set_item("initial_positions", matrix(py, o.initial_positions, 3))?;
    r.set_item("positions", matrix(py, o.positions, 3))?;
    r.set_item("triangles", matrix(py, o.triangles, 3))?;
    r.set_item("bars", matrix(py, o.bars, 2))?;
    o.film.into_dict(py, &r)?;
    r.set_item("hull_positions", matrix(py, o.hull_positions, 3))?;
    r.set_item("hull_triangles", matrix(py, o.hull_triangles, 3))?;
    let tf = PyList::empty(py);
    for f in o.tendon_forces {
        tf.append(vector(py, f))?;
    }
    r.set_item("tendon_forces", tf)?;
    r.set_item("files", o.files)?;
    r.set_item("progress_calls", obs.calls)?;
    Ok(r)
}

/// Add `inflate` to `_cleft`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(inflate, m)?)?;
    Ok(())
}
