//! `cleft._cleft.materials`: the film and tendon laws evaluated over numpy arrays of strains, and
//! the SF420 pseudoelastic report. Converts types and releases the GIL; no physics here.

use cleft_core::materials::{
    Cable, FilmLaw, LawInput, MembraneLaw, Orthotropic, StrainHistory, WrinklingCriterion,
    sf420_pseudoelastic,
};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `cleft.errors.InputError(msg)` (also a `ValueError`).
fn input_error(py: Python<'_>, msg: String) -> PyErr {
    match py
        .import("cleft.errors")
        .and_then(|m| m.getattr("InputError"))
        .and_then(|c| c.call1((msg.clone(),)))
    {
        Ok(e) => PyErr::from_value(e),
        Err(_) => pyo3::exceptions::PyValueError::new_err(msg),
    }
}

fn criterion(py: Python<'_>, name: &str) -> PyResult<WrinklingCriterion> {
    WrinklingCriterion::parse(name).ok_or_else(|| {
        input_error(
            py,
            format!("criterion: '{name}' is not one of 'stress', 'strain', 'mixed'"),
        )
    })
}

fn finite(py: Python<'_>, name: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(input_error(
            py,
            format!("{name}: {v} is not a finite number"),
        ))
    }
}

/// Copy an (n, 3) array of strains.
fn strains(py: Python<'_>, a: &PyReadonlyArray2<'_, f64>) -> PyResult<Vec<[f64; 3]>> {
    let v = a.as_array();
    if v.ncols() != 3 {
        return Err(input_error(
            py,
            format!(
                "strains: shape {:?}; expected (n, 3) rows (E11, E22, gamma12)",
                v.shape()
            ),
        ));
    }
    Ok(v.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect())
}

type Evaluated<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<i8>>,
    Bound<'py, PyArray1<f64>>,
);

/// Evaluate `law` for every strain at `time` (no history), GIL released.
fn evaluate<'py>(
    py: Python<'py>,
    law: FilmLaw,
    e: Vec<[f64; 3]>,
    time: f64,
) -> PyResult<Evaluated<'py>> {
    let n = e.len();
    let (stress, state, angle) = py.detach(move || {
        let h = StrainHistory::default();
        let mut stress = Vec::with_capacity(3 * n);
        let mut state = Vec::with_capacity(n);
        let mut angle = Vec::with_capacity(n);
        for s in &e {
            let r = law.respond(&LawInput {
                strain: *s,
                time,
                history: &h,
            });
            stress.extend_from_slice(&r.stress);
            state.push(r.state as u8 as i8);
            angle.push(r.wrinkle_angle);
        }
        (stress, state, angle)
    });
    let stress = Array2::from_shape_vec((n, 3), stress)
        .expect("n×3 stresses")
        .into_pyarray(py);
    Ok((stress, state.into_pyarray(py), angle.into_pyarray(py)))
}

/// Isotropic film (Pa), Miller–Hedgepeth when wrinkled.
#[pyfunction]
#[pyo3(signature = (strains, young, poisson, criterion = "mixed"))]
fn isotropic<'py>(
    py: Python<'py>,
    strains: PyReadonlyArray2<'py, f64>,
    young: f64,
    poisson: f64,
    criterion: &str,
) -> PyResult<Evaluated<'py>> {
    let (young, poisson) = (finite(py, "young", young)?, finite(py, "poisson", poisson)?);
    if !(young > 0.0 && poisson > -1.0 && poisson < 1.0) {
        return Err(input_error(
            py,
            format!("young = {young}, poisson = {poisson}: need young > 0 and -1 < poisson < 1"),
        ));
    }
    let law = FilmLaw::isotropic_with(young, poisson, self::criterion(py, criterion)?);
    let e = self::strains(py, &strains)?;
    evaluate(py, law, e, 0.0)
}

/// Orthotropic film Ĉ = (c11, c12, c22, c66) (Pa), Kang–Im when wrinkled.
#[pyfunction]
#[pyo3(signature = (strains, c11, c12, c22, c66, criterion = "mixed"))]
fn kang_im<'py>(
    py: Python<'py>,
    strains: PyReadonlyArray2<'py, f64>,
    c11: f64,
    c12: f64,
    c22: f64,
    c66: f64,
    criterion: &str,
) -> PyResult<Evaluated<'py>> {
    for (n, v) in [("c11", c11), ("c12", c12), ("c22", c22), ("c66", c66)] {
        finite(py, n, v)?;
    }
    if !(c11 > 0.0 && c22 > 0.0 && c66 > 0.0 && c11 * c22 > c12 * c12) {
        return Err(input_error(py, "c11, c12, c22, c66: the stiffness must be positive definite (c11, c22, c66 > 0, c11·c22 > c12²)".into()));
    }
    let law = FilmLaw::kang_im(
        Orthotropic::new(c11, c12, c22, c66),
        self::criterion(py, criterion)?,
    );
    let e = self::strains(py, &strains)?;
    evaluate(py, law, e, 0.0)
}

/// StratoFilm 420 pseudoelastic (strain → Pa), each strain one increment from t = 0 seen at `time`.
#[pyfunction]
#[pyo3(signature = (strains, temperature, time, criterion = "mixed"))]
fn sf420<'py>(
    py: Python<'py>,
    strains: PyReadonlyArray2<'py, f64>,
    temperature: f64,
    time: f64,
    criterion: &str,
) -> PyResult<Evaluated<'py>> {
    check_sf420(py, temperature, time)?;
    let law = FilmLaw::sf420_with(temperature, self::criterion(py, criterion)?);
    let e = self::strains(py, &strains)?;
    evaluate(py, law, e, time)
}

/// Tendon axial force `EA·ε` in tension, 0 in compression, for a 1-D array of strains.
#[pyfunction]
fn cable<'py>(
    py: Python<'py>,
    strains: PyReadonlyArray1<'py, f64>,
    ea: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let c = Cable {
        ea: finite(py, "ea", ea)?,
    };
    Ok(strains
        .as_array()
        .iter()
        .map(|&e| c.axial_force(e))
        .collect::<Vec<_>>()
        .into_pyarray(py))
}

fn check_sf420(py: Python<'_>, temperature: f64, time: f64) -> PyResult<()> {
    if !(temperature.is_finite() && temperature > 0.0) {
        return Err(input_error(
            py,
            format!("temperature: {temperature} is not a temperature in K (must be > 0)"),
        ));
    }
    if !(time.is_finite() && time >= 0.0) {
        return Err(input_error(
            py,
            format!("time: {time} is not a time in s (must be >= 0)"),
        ));
    }
    Ok(())
}

/// SF420 at constant stress (MPa) for `time` s at `temperature` K: the CLI's JSON keys.
#[pyfunction]
fn sf420_pseudoelastic_report<'py>(
    py: Python<'py>,
    temperature: f64,
    stress: [f64; 3],
    time: f64,
) -> PyResult<Bound<'py, PyDict>> {
    check_sf420(py, temperature, time)?;
    for (n, v) in ["stress[0] (S11)", "stress[1] (S22)", "stress[2] (T12)"]
        .iter()
        .zip(stress)
    {
        finite(py, n, v)?;
    }
    let r = sf420_pseudoelastic(temperature, stress, time);
    let d = PyDict::new(py);
    d.set_item("sigma_eff_MPa", r.sigma_eff)?;
    d.set_item("sigma0_MPa", r.sigma0)?;
    d.set_item("a_T", r.a_t)?;
    d.set_item("a_sigma", r.a_sigma)?;
    d.set_item("g2", r.g2)?;
    d.set_item("psi_s", r.psi)?;
    d.set_item("delta_D_per_MPa", r.delta_d)?;
    d.set_item("D11_per_MPa", r.d11)?;
    d.set_item("E11p_MPa", r.e11p_mpa)?;
    d.set_item("E22p_MPa", r.e22p_mpa)?;
    d.set_item("S22", r.s22)?;
    d.set_item(
        "stiffness_MPa",
        r.stiffness_mpa
            .iter()
            .map(|row| row.to_vec())
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}

/// Add the submodule `materials` to `_cleft`.
pub fn register(parent: &Bound<'_, PyModule>) -> PyResult<()> {
    let m = PyModule::new(parent.py(), "materials")?;
    m.add_function(wrap_pyfunction!(isotropic, &m)?)?;
    m.add_function(wrap_pyfunction!(kang_im, &m)?)?;
    m.add_function(wrap_pyfunction!(sf420, &m)?)?;
    m.add_function(wrap_pyfunction!(cable, &m)?)?;
    m.add_function(wrap_pyfunction!(sf420_pseudoelastic_report, &m)?)?;
    parent.add_submodule(&m)
}
