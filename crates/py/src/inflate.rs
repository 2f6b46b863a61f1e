//! `cleft._cleft.inflate`: the symmetric inflation (PROCEDURES.md §2) of a design given as a path
//! or a dict, run with the GIL released, like `cleft inflate`: the summary is the core's
//! `Inflation::summary_json` (the CLI's `--json`), the arrays the full hull at the end.

use std::path::{Path, PathBuf};

use cleft_core::geometry::design::message_number;
use cleft_core::geometry::{Design, Resolution};
use cleft_core::measure::{strain_energy, tendon_forces};
use cleft_core::observer::{Frame, Observer, Observers};
use cleft_core::procedure::inflate::{self as core_inflate, InflateConfig, Symmetry};
use cleft_core::record_observer::{RecordObserver, RecordOptions};
use cleft_core::{CoreError, Relaxation};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{self, FilmArrays, flatten, json_to_py, matrix, vector};
use crate::errors;
use crate::observer::PyProgress;

/// Plain data built while detached (the arrays are those of the full hull: for a sector run,
/// replicated and evaluated once as a hull model, as `cleft inflate` does for `hull.mcap`).
struct InflateOut {
    summary: serde_json::Value,
    converged: bool,
    files: Vec<String>,
    initial_positions: Vec<f64>,
    positions: Vec<f64>,
    triangles: Vec<u32>,
    bars: Vec<u32>,
    film: FilmArrays,
    tendon_forces: Vec<Vec<f64>>,
}

/// `"sector"` | `"hull"` for the argument `field`.
pub(crate) fn symmetry(py: Python<'_>, field: &str, s: &str) -> PyResult<Symmetry> {
    match s {
        "sector" => Ok(Symmetry::HalfLobeSector),
        "hull" => Ok(Symmetry::FullHull),
        _ => Err(errors::input(
            py,
            Some(field),
            None,
            format!(
                "'{s}' is not a symmetry; use 'sector' (half a lobe between mirror planes, \
                 replicated) or 'hull' (every lobe)"
            ),
        )),
    }
}

/// `"kinetic-damping"` | `"fire"` | `"lbfgs"` (the core's [`Relaxation::name`]s) for the argument `field`.
pub(crate) fn relaxation(py: Python<'_>, field: &str, s: &str) -> PyResult<Relaxation> {
    Relaxation::from_name(s).ok_or_else(|| {
        let names: Vec<String> = Relaxation::ALL
            .iter()
            .map(|r| format!("'{}'", r.name()))
            .collect();
        errors::input(
            py,
            Some(field),
            None,
            format!(
                "'{s}' is not a relaxation algorithm; use {}",
                names.join(" or ")
            ),
        )
    })
}

/// Which field of the design's `[test_load]` an argument overrides.
#[derive(Clone, Copy, Debug)]
pub(crate) enum LoadField {
    /// `dp_bottom_pa`.
    DpBottom,
    /// `gradient_pa_per_m`.
    Gradient,
    /// `gravity_m_s2`.
    Gravity,
}

/// Check an override of the design's test load against the design loader's own range for that
/// field (geometry `Design::from_file`: finite, `-1e6 < Δp_D < 1e6`, `0 ≤ b < 1e6`,
/// `0 ≤ g < 1e3`).
pub(crate) fn load_override(
    py: Python<'_>,
    field: &str,
    kind: LoadField,
    v: Option<f64>,
) -> PyResult<Option<f64>> {
    let (in_range, what): (fn(f64) -> bool, &str) = match kind {
        LoadField::DpBottom => (
            |x| x > -1e6 && x < 1e6,
            "give the differential pressure at the bottom fitting in Pa, e.g. 10",
        ),
        LoadField::Gradient => (
            |x| (0.0..1e6).contains(&x),
            "give the specific buoyancy b >= 0 in Pa/m, e.g. 0.162 (0 for uniform pressure)",
        ),
        LoadField::Gravity => (
            |x| (0.0..1e3).contains(&x),
            "give gravity >= 0 in m/s^2, e.g. 9.81 (0 switches it off)",
        ),
    };
    match v {
        Some(x) if !(x.is_finite() && in_range(x)) => Err(errors::input(
            py,
            Some(field),
            None,
            format!("{}: {what}", message_number(x)),
        )),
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
    let s = &inf.summary;
    let (hull, hull_sim) = inf.hull_state(design, cfg.options)?;
    let hull_energy = strain_energy(&hull, &hull_sim);
    let mut files = Vec::new();
    if let (Some(mut r), Some(dir)) = (rec, out) {
        // the same files and summary records as `cleft inflate --out`
        r.summary("volume_m3", &s.shape.volume_m3.to_string());
        r.summary("strain_energy_J", &s.strain.total_j.to_string());
        r.summary("converged", &s.converged.to_string());
        let reason = if s.converged { "" } else { "not converged" };
        files.extend(r.finish(s.converged, reason)?);
        if cfg.symmetry == Symmetry::HalfLobeSector {
            let mut h = RecordObserver::create(dir, "hull", &hull.model, RecordOptions::default())?;
            let e = hull_sim.energies;
            h.on_frame(&Frame {
                step_index: 0,
                step_name: "replicated hull",
                iteration: 0,
                time: hull_sim.state.time,
                progress: 1.0,
                model: &hull.model,
                state: &hull_sim.state,
                fields: &hull_sim.fields,
                energies: &e,
                residual: None,
                contact_force: None,
            });
            files.extend(h.finish(true, "")?);
        }
    }
    Ok(InflateOut {
        summary: inf.summary_json(cfg, &hull_energy),
        converged: s.converged,
        files: files.iter().map(|p| p.display().to_string()).collect(),
        initial_positions: flatten(&hull_sim.model.x0),
        positions: flatten(&hull_sim.state.x),
        triangles: flatten(&hull_sim.model.triangles.nodes),
        bars: flatten(&hull_sim.model.bars.nodes),
        film: FilmArrays::new(&hull_sim),
        tendon_forces: tendon_forces(&hull, &hull_sim),
    })
}

/// `_cleft.inflate(...)` → dict with `summary`, the arrays, `tendon_forces`, `files`; see
/// `cleft.inflate` for the arguments.
#[pyfunction]
#[pyo3(signature = (design, resolution, symmetry, dp_bottom, gradient, gravity, hold, pattern, relaxation, contact, out, progress))]
fn inflate<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyAny>,
    resolution: &str,
    symmetry: &str,
    dp_bottom: Option<f64>,
    gradient: Option<f64>,
    gravity: Option<f64>,
    hold: i64,
    pattern: Option<&str>,
    relaxation: &str,
    contact: bool,
    out: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut d = convert::design(py, design)?;
    if let Some(p) = pattern {
        d = d.with_alternative(p).map_err(|e| errors::design(py, e))?;
    }
    let res: Resolution = resolution
        .parse()
        .map_err(|e| errors::mesh(py, "resolution", e))?;
    let sym = self::symmetry(py, "symmetry", symmetry)?;
    let mut cfg = InflateConfig::for_design(&d, res, sym);
    cfg.relax.algorithm = self::relaxation(py, "relaxation", relaxation)?;
    cfg.contact = contact;
    if let Some(v) = load_override(py, "dp_bottom", LoadField::DpBottom, dp_bottom)? {
        cfg.dp_bottom = v;
    }
    if let Some(v) = load_override(py, "gradient", LoadField::Gradient, gradient)? {
        cfg.gradient = v;
    }
    if let Some(v) = load_override(py, "gravity", LoadField::Gravity, gravity)? {
        cfg.gravity = v;
    }
    cfg.hold_steps = usize::try_from(hold).map_err(|_| {
        errors::input(
            py,
            Some("hold"),
            None,
            format!("{hold}: give 0 or more constant-load restarts"),
        )
    })?;
    let mut obs = PyProgress::new(progress);
    errors::out_dir(py, out.as_deref())?;
    let run = obs.detach_watching(py, |obs| run_detached(&d, &cfg, out.as_deref(), obs));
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
    let tf = PyList::empty(py);
    for f in o.tendon_forces {
        tf.append(vector(py, f))?;
    }
    r.set_item("tendon_forces", tf)?;
    r.set_item("files", o.files)?;
    r.set_item("progress_calls", obs.calls)?;
    r.set_item("converged", o.converged)?;
    Ok(r)
}

/// Add `inflate` to `_cleft`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(inflate, m)?)?;
    Ok(())
}
