//! `cleft._cleft.cleft_test`: the constraint-shift clefting test (PROCEDURES.md §3) of a design
//! given as a path or a dict, run with the GIL released, like `cleft cleft-test`: the summary is
//! the core's `CleftTestSummary` serialised (the CLI's `--json`), the arrays the hull's symmetric
//! and final states and the fields of the core's `CleftFields`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use cleft_core::CoreError;
use cleft_core::cleft_test::figures::write_figures;
use cleft_core::cleft_test::{
    CleftFields, CleftMethod, CleftTestConfig, MCAP_SUMMARY_KEYS, TopFitting, cleft_from_symmetric,
    symmetric_start,
};
use cleft_core::geometry::{Design, Resolution};
use cleft_core::observer::{Observer, Observers};
use cleft_core::record_observer::{RecordObserver, RecordOptions};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::convert::{self, FilmArrays, flatten, json_to_py, matrix, vector};
use crate::errors;
use crate::inflate::{LoadField, load_override, relaxation, symmetry};
use crate::observer::PyProgress;

/// Plain data built while detached.
struct CleftOut {
    summary: serde_json::Value,
    converged: bool,
    files: Vec<String>,
    triangles: Vec<u32>,
    bars: Vec<u32>,
    film: FilmArrays,
    fields: CleftFields,
}

fn method(py: Python<'_>, m: &str) -> PyResult<CleftMethod> {
    match m {
        "quasi-static" => Ok(CleftMethod::QuasiStatic),
        "explicit" => Ok(CleftMethod::Explicit),
        _ => Err(errors::input(
            py,
            Some("method"),
            None,
            format!("'{m}' is not a method; use 'quasi-static' or 'explicit'"),
        )),
    }
}

/// The symmetric start with the progress observer only (it may be a sector model), then the
/// test on the hull with the recorder attached, then the files of `cleft cleft-test --out`:
/// `cleft-test.mcap`, the VTU series, the PNG figures and `summary.json`.
fn run_detached(
    design: &Design,
    cfg: &CleftTestConfig,
    out: Option<&Path>,
    obs: &mut PyProgress,
) -> cleft_core::Result<CleftOut> {
    let t0 = Instant::now();
    let start = symmetric_start(design, cfg, obs)?;
    let mut rec = match out {
        Some(dir) => Some(RecordObserver::create(
            dir,
            "cleft-test",
            &start.balloon.model,
            RecordOptions::default(),
        )?),
        None => None,
    };
    let run = {
        let mut list: Vec<&mut dyn Observer> = vec![obs];
        if let Some(r) = rec.as_mut() {
            list.push(r);
        }
        cleft_from_symmetric(design, cfg, start, &mut Observers(list))
    };
    let mut test = match run {
        Ok(t) => t,
        Err(e) => {
            if let Some(r) = rec {
                let interrupted = matches!(e, CoreError::Interrupted { .. });
                let _ = r.finish(false, if interrupted { "interrupted" } else { "failed" });
            }
            return Err(e);
        }
    };
    // the whole test's wall time (cleft_from_symmetric counts from the symmetric state)
    test.summary.wall_s = t0.elapsed().as_secs_f64();
    let s = &test.summary;
    let summary = serde_json::to_value(s)
        .map_err(|e| CoreError::Output(format!("clefting-test summary: {e}")))?;
    let mut files = Vec::new();
    if let (Some(mut r), Some(dir)) = (rec, out) {
        for key in MCAP_SUMMARY_KEYS {
            r.summary(key, &summary[key].to_string());
        }
        let reason = if s.converged { "" } else { "not converged" };
        files.extend(r.finish(s.converged, reason)?);
        files.extend(write_figures(&test, dir)?);
        let path = dir.join("summary.json");
        let tmp = dir.join("summary.json.partial");
        let text = serde_json::to_string_pretty(&summary)
            .map_err(|e| CoreError::Output(format!("summary.json: {e}")))?;
        std::fs::write(&tmp, text)
            .and_then(|_| std::fs::rename(&tmp, &path))
            .map_err(|e| CoreError::Output(format!("{}: {e}", path.display())))?;
        files.push(path);
    }
    Ok(CleftOut {
        summary,
        converged: s.converged,
        files: files.iter().map(|p| p.display().to_string()).collect(),
        triangles: flatten(&test.sim.model.triangles.nodes),
        bars: flatten(&test.sim.model.bars.nodes),
        film: FilmArrays::new(&test.sim),
        fields: test.fields,
    })
}

fn tendon_list<'py>(py: Python<'py>, per_seam: Vec<Vec<f64>>) -> PyResult<Bound<'py, PyList>> {
    let l = PyList::empty(py);
    for f in per_seam {
        l.append(vector(py, f))?;
    }
    Ok(l)
}

/// `_cleft.cleft_test(...)` → dict with `summary`, the arrays, `files`; see `cleft.cleft_test`
/// for the arguments.
#[pyfunction]
#[pyo3(signature = (design, resolution, method, dp_bottom, gradient, gravity, start, pattern, raise_to, contact, top_fitting, relaxation, out, progress, seed_max_iterations=None, continue_unconverged_seed=false, contact_rule="ownership", rigid_mode_interval=0))]
fn cleft_test<'py>(
    py: Python<'py>,
    design: &Bound<'py, PyAny>,
    resolution: &str,
    method: &str,
    dp_bottom: Option<f64>,
    gradient: Option<f64>,
    gravity: Option<f64>,
    start: &str,
    pattern: Option<&str>,
    raise_to: Option<f64>,
    contact: bool,
    top_fitting: &str,
    relaxation: &str,
    out: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
    seed_max_iterations: Option<i64>,
    continue_unconverged_seed: bool,
    contact_rule: &str,
    rigid_mode_interval: i64,
) -> PyResult<Bound<'py, PyDict>> {
    let mut d = convert::design(py, design)?;
    if let Some(p) = pattern {
        d = d.with_alternative(p).map_err(|e| errors::design(py, e))?;
    }
    let res: Resolution = resolution
        .parse()
        .map_err(|e| errors::mesh(py, "resolution", e))?;
    let mut cfg = CleftTestConfig::for_design(&d, res);
    cfg.method = self::method(py, method)?;
    cfg.relax.algorithm = self::relaxation(py, "relaxation", relaxation)?;
    cfg.symmetry = symmetry(py, "start", start)?;
    if let Some(v) = load_override(py, "dp_bottom", LoadField::DpBottom, dp_bottom)? {
        cfg.dp_bottom = v;
    }
    if let Some(v) = load_override(py, "gradient", LoadField::Gradient, gradient)? {
        cfg.gradient = v;
    }
    if let Some(v) = load_override(py, "gravity", LoadField::Gravity, gravity)? {
        cfg.gravity = v;
    }
    // the follow-up pressure has the range of the test load's Δp_D
    cfg.raise_dp_bottom = load_override(py, "raise_to", LoadField::DpBottom, raise_to)?;
    cfg.contact = contact;
    cfg.top_fitting = match top_fitting {
        "held" => TopFitting::Held,
        "free-vertical" => TopFitting::FreeVertical,
        _ => {
            return Err(errors::input(
                py,
                Some("top_fitting"),
                None,
                format!("'{top_fitting}' is not a top-fitting hold; use 'held' or 'free-vertical'"),
            ));
        }
    };
    // Taken as a signed int, so a negative cap is this InputError rather than pyo3's
    // OverflowError from the conversion to an unsigned one.
    cfg.seed_max_iterations = match seed_max_iterations {
        None => None,
        Some(n) if n >= 1 => Some(n as u64),
        Some(n) => {
            return Err(errors::input(
                py,
                Some("seed_max_iterations"),
                None,
                format!("{n} is not an iteration cap; give at least 1 (or None for the default)"),
            ));
        }
    };
    cfg.continue_unconverged_seed = continue_unconverged_seed;
    // signed for the same reason as the seed's cap
    cfg.rigid_mode_interval = u64::try_from(rigid_mode_interval).map_err(|_| {
        errors::input(
            py,
            Some("rigid_mode_interval"),
            None,
            format!(
                "{rigid_mode_interval} is not an interval; give 0 (off) or a count of iterations"
            ),
        )
    })?;
    cfg.contact_vertex_rule =
        cleft_core::contact::VertexRule::from_name(contact_rule).ok_or_else(|| {
            errors::input(
                py,
                Some("contact_rule"),
                None,
                format!(
                    "'{contact_rule}' is not a contact rule; use 'ownership' or 'inclusion-exclusion'"
                ),
            )
        })?;
    let mut obs = PyProgress::new(progress);
    errors::out_dir(py, out.as_deref())?;
    let run = obs.detach_watching(py, |obs| run_detached(&d, &cfg, out.as_deref(), obs));
    if let Some(e) = obs.take_error() {
        return Err(e);
    }
    let o = run.map_err(|e| errors::core(py, e))?;
    let f = o.fields;
    let r = PyDict::new(py);
    r.set_item("summary", json_to_py(py, &o.summary)?)?;
    r.set_item("converged", o.converged)?;
    r.set_item("symmetric_positions", matrix(py, flatten(&f.x_sym), 3))?;
    r.set_item("positions", matrix(py, flatten(&f.x_cleft), 3))?;
    r.set_item("symmetric_cylindrical", matrix(py, flatten(&f.cyl_sym), 3))?;
    r.set_item("dz", vector(py, f.displacement.dz))?;
    r.set_item("dr", vector(py, f.displacement.dr))?;
    r.set_item("dtheta", vector(py, f.displacement.dtheta))?;
    r.set_item("triangles", matrix(py, o.triangles, 3))?;
    r.set_item("bars", matrix(py, o.bars, 2))?;
    o.film.into_dict(py, &r)?;
    r.set_item("stress_true", matrix(py, flatten(&f.stress_cleft), 2))?;
    r.set_item(
        "symmetric_stress_true",
        matrix(py, flatten(&f.stress_sym), 2),
    )?;
    r.set_item("tendon_forces", tendon_list(py, f.tendon_force_cleft)?)?;
    r.set_item(
        "symmetric_tendon_forces",
        tendon_list(py, f.tendon_force_sym)?,
    )?;
    r.set_item("tendon_stations", tendon_list(py, f.tendon_station_m)?)?;
    r.set_item("cleft_seam", f.cleft_seam)?;
    r.set_item("away_seam", f.away_seam)?;
    let h: Vec<[f64; 3]> = f
        .energy_history
        .iter()
        .map(|&(i, a, b)| [i as f64, a, b])
        .collect();
    r.set_item("energy_history", matrix(py, flatten(&h), 3))?;
    r.set_item("energy_steps", f.energy_steps)?;
    r.set_item("files", o.files)?;
    r.set_item("progress_calls", obs.calls)?;
    Ok(r)
}

/// Add `cleft_test` to `_cleft`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(cleft_test, m)?)?;
    Ok(())
}
