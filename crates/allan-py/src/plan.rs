//! `plan(dt, ...)`: how long to record for target uncertainties of the coefficients, and
//! the uncertainty a record of a given length gives (`allan-studio plan`).

use allan_core::plan::{PlanOptions, parse_targets, predicted_uncertainty, required_samples};
use allan_core::{Estimator, FitMethod, Term};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::errors::{parse, value_error};

/// The targets of `targets`: a dict {"B": 0.1, ...} or the CLI's text "B=10%,K=0.2".
fn targets_of(targets: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<(Term, f64)>> {
    let Some(t) = targets else {
        return Ok(Vec::new());
    };
    let text = if let Ok(s) = t.cast::<PyString>() {
        s.to_cow()?.into_owned()
    } else if let Ok(d) = t.cast::<PyDict>() {
        let mut parts = Vec::new();
        for (k, v) in d.iter() {
            let term: String = k
                .extract()
                .map_err(|_| value_error("targets: term letters as keys"))?;
            let u: f64 = v
                .extract()
                .map_err(|_| value_error("targets: uncertainties as numbers"))?;
            parts.push(format!("{term}={u}"));
        }
        parts.join(",")
    } else {
        return Err(value_error(
            "targets: a dict {'B': 0.1} or text 'B=10%,K=20%'",
        ));
    };
    parse_targets(&text).map_err(|e| value_error(format!("targets: {e}")))
}

/// One predicted uncertainty per resolved term, as a dict letter -> relative uncertainty.
fn uncertainty<'py>(py: Python<'py>, u: &[Option<f64>; 5]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for t in Term::ALL {
        if let Some(v) = u[t.index()] {
            d.set_item(t.letter().to_string(), v)?;
        }
    }
    Ok(d)
}

/// How long to record at interval `dt` (s) so that each target term's relative standard
/// uncertainty, predicted from the EDF of the points the fit uses, is within its target;
/// and the uncertainties a record of `samples` gives.
///
/// q, n, b, k, r: the expected levels in the coefficient units of the rate unit u/s (Q in
/// u, N in u/sqrt(s), B in u/s, K in u/s^1.5, R in u/s^2), e.g. the `coefficients` of fit();
/// not report units: N = 0.15 deg/sqrt(h) is n = 0.15 / 60 = 0.0025 deg/sqrt(s), B =
/// 3 deg/h is b = 3 / 3600 deg/s. 0 leaves a term out.
/// targets: {'B': 0.1, 'K': 0.2} or the CLI's text 'B=10%,K=20%'.
/// Returns dt; with targets samples_needed, seconds_needed and uncertainty (per term at
/// that length); with samples, uncertainty_at_samples. Raises ValueError.
#[pyfunction]
#[pyo3(signature = (dt, *, q = 0.0, n = 0.0, b = 0.0, k = 0.0, r = 0.0, targets = None, samples = None, estimator = "oavar", method = "mpo", max_error = 0.1))]
#[allow(clippy::too_many_arguments, clippy::many_single_char_names)]
pub fn plan<'py>(
    py: Python<'py>,
    dt: f64,
    q: f64,
    n: f64,
    b: f64,
    k: f64,
    r: f64,
    targets: Option<&Bound<'py, PyAny>>,
    samples: Option<i64>,
    estimator: &str,
    method: &str,
    max_error: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let targets = targets_of(targets)?;
    if targets.is_empty() && samples.is_none() {
        return Err(value_error(
            "plan(): give targets (e.g. {'B': 0.1, 'K': 0.2}) and/or samples",
        ));
    }
    let levels = allan_core::plan::levels([q, n, b, k, r]).map_err(value_error)?;
    let options = PlanOptions {
        dt_s: dt,
        estimator: parse::<Estimator>("estimator", estimator)?,
        max_error,
        method: parse::<FitMethod>("method", method)?,
    };
    allan_core::plan::check(&options).map_err(value_error)?;
    let samples = samples
        .map(|s| {
            usize::try_from(s)
                .ok()
                .filter(|&s| s >= 2)
                .ok_or_else(|| value_error(format!("samples={s}: a record of at least 2 samples")))
        })
        .transpose()?;
    let out = PyDict::new(py);
    out.set_item("dt", dt)?;
    if !targets.is_empty() {
        let needed = py
            .detach(|| required_samples(&levels, &targets, &options))
            .map_err(value_error)?;
        out.set_item("samples_needed", needed)?;
        out.set_item("seconds_needed", needed as f64 * dt)?;
        let u = py.detach(|| predicted_uncertainty(&levels, needed, &options));
        out.set_item("uncertainty", uncertainty(py, &u)?)?;
    }
    if let Some(s) = samples {
        let u = py.detach(|| predicted_uncertainty(&levels, s, &options));
        out.set_item("samples", s)?;
        out.set_item("uncertainty_at_samples", uncertainty(py, &u)?)?;
    }
    Ok(out)
}
