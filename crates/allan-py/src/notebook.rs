//! What a notebook user of AllanTools expects beside the numbers: a fitted model evaluated
//! at any taus (`model`, `AllanCurve.model`), the curve as a pandas table, drawn with
//! matplotlib, and shown as HTML. The drawing and the tables are Python (`notebook.py`,
//! loaded once), the model is the engine's.

use allan_core::{Coefficients, Term};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyModule};

use crate::errors::value_error;

/// The module of `notebook.py`, loaded on first use.
pub fn helpers(py: Python<'_>) -> PyResult<&Bound<'_, PyModule>> {
    static MODULE: PyOnceLock<Py<PyModule>> = PyOnceLock::new();
    MODULE
        .get_or_try_init(py, || {
            let code = std::ffi::CString::new(include_str!("notebook.py"))
                .map_err(|e| value_error(format!("notebook.py: {e}")))?;
            Ok::<_, PyErr>(
                PyModule::from_code(
                    py,
                    &code,
                    c"allan_studio/notebook.py",
                    c"allan_studio._notebook",
                )?
                .unbind(),
            )
        })
        .map(|m| m.bind(py))
}

/// The coefficients of `fit`: the dict `fit()` returns (its `coefficients`), or a dict of
/// letters Q N B K R to values in the curve's units (None or absent: the term is off).
fn coefficients(fit: &Bound<'_, PyAny>) -> PyResult<Coefficients> {
    let bad = || {
        value_error(
            "fit: the dict fit() returns, or a dict of coefficients {'N': ..., 'K': ...} (Q in u, N in u/sqrt(s), B in u/s, K in u/s^1.5, R in u/s^2)",
        )
    };
    let dict = fit.cast::<PyDict>().map_err(|_| bad())?;
    let dict = match dict.get_item("coefficients")? {
        Some(inner) => inner.cast_into::<PyDict>().map_err(|_| bad())?,
        None => dict.clone(),
    };
    let mut c = Coefficients::default();
    for (k, v) in dict.iter() {
        let key: String = k.extract().map_err(|_| bad())?;
        let term = Term::ALL
            .into_iter()
            .find(|t| t.letter().to_string() == key)
            .ok_or_else(|| {
                value_error(format!("fit: no term '{key}' (the terms are Q N B K R)"))
            })?;
        if v.is_none() {
            continue;
        }
        let value: f64 = v
            .extract()
            .map_err(|_| value_error(format!("fit: {key} must be a number or None")))?;
        if !value.is_finite() {
            return Err(value_error(format!("fit: {key} = {value} is not finite")));
        }
        c.set(term, Some(value));
    }
    Ok(c)
}

/// Positive finite taus (s) from a number, a list or an array.
fn taus(tau: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let array = tau.py().import("numpy")?.call_method1("asarray", (tau,))?;
    let array = array
        .call_method1("astype", ("float64",))?
        .call_method0("ravel")?;
    let values: Vec<f64> = array
        .cast_into::<PyArray1<f64>>()
        .map_err(|_| value_error("tau: averaging times in s (a number, a list or an array)"))?
        .to_vec()?;
    if let Some(bad) = values.iter().find(|t| !(t.is_finite() && **t > 0.0)) {
        return Err(value_error(format!(
            "tau: {bad} is not a positive time in s"
        )));
    }
    Ok(values)
}

/// The model at `tau` for an estimator whose response to each term at tau is
/// `response(tau)`: the sum (an array), or each term's part (a dict of arrays).
fn evaluate<'py>(
    py: Python<'py>,
    c: &Coefficients,
    tau: &[f64],
    response: impl Fn(f64) -> [f64; 5],
    terms: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let responses: Vec<[f64; 5]> = tau.iter().map(|&t| response(t)).collect();
    if !terms {
        let total = tau
            .iter()
            .zip(&responses)
            .map(|(&t, r)| c.model_with(t, r))
            .collect();
        return Ok(PyArray1::from_vec(py, total).into_any());
    }
    let parts = PyDict::new(py);
    for term in Term::ALL {
        if let Some(v) = c.get(term) {
            let part = tau
                .iter()
                .zip(&responses)
                .map(|(&t, r)| term.value(v, t) * r[term.index()])
                .collect();
            parts.set_item(term.letter().to_string(), PyArray1::from_vec(py, part))?;
        }
    }
    Ok(parts.into_any())
}

/// The noise polynomial of `fit` at `tau` (s), as the overlapping Allan variance sees it:
///
///     sigma^2(tau) = 3 Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2
///
/// in (u/s)^2. `fit`: the dict fit() returns, or a dict of coefficients. With
/// terms=True, each term's part instead (a dict of arrays by letter). Raises ValueError.
#[pyfunction]
#[pyo3(signature = (fit, tau, terms = false))]
pub fn model<'py>(
    py: Python<'py>,
    fit: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    terms: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let c = coefficients(fit)?;
    evaluate(py, &c, &taus(tau)?, |_| [1.0; 5], terms)
}

/// `AllanCurve.model`: the fit at `tau` (the curve's taus when None) with the curve's
/// estimator response.
pub fn curve_model<'py>(
    py: Python<'py>,
    curve: &allan_core::AllanVariance,
    fit: &Bound<'py, PyAny>,
    tau: Option<&Bound<'py, PyAny>>,
    terms: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let c = coefficients(fit)?;
    let tau = match tau {
        Some(t) => taus(t)?,
        None => curve.points.iter().map(|p| p.tau_s).collect(),
    };
    evaluate(py, &c, &tau, |t| curve.response_at(t), terms)
}
