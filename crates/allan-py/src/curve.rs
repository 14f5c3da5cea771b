//! `allan_variance(x, dt, ...)`: the variance curve of samples in memory, and `fit(curve)`:
//! its noise polynomial, with the readings the CLI's JSON gives beside it.

use allan_cli::result::ChannelResult;
use allan_core::confidence::ONE_SIGMA;
use allan_core::units::RateUnit;
use allan_core::{
    AllanVariance, AnalysisOptions, Estimator, FitMethod, FitOptions, SampleKind, TauGrid, TermSet,
    analyze_samples, fit_curve,
};
use numpy::{AllowTypeChange, PyArray1, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyString};

use crate::errors::{parse, value_error};

/// A variance curve: one point per averaging time, with the settings it was made with.
#[pyclass(frozen, module = "allan_studio")]
pub struct AllanCurve {
    pub curve: AllanVariance,
    /// Samples given (the curve has `intervals` of them, one fewer for an angle).
    pub samples: usize,
    /// The grid as asked for (`octave`, `decade`, `all`, a number per decade, a list).
    pub taus: String,
    pub unit: Option<RateUnit>,
}

/// One value per point as a new NumPy array (the curve keeps its own).
fn column<'py, T: numpy::Element>(
    py: Python<'py>,
    c: &AllanCurve,
    f: impl Fn(&allan_core::AllanPoint) -> T,
) -> Bound<'py, PyArray1<T>> {
    PyArray1::from_vec(py, c.curve.points.iter().map(f).collect())
}

#[pymethods]
impl AllanCurve {
    /// Averaging times (s): tau = m dt (0.75 m dt for Theo1 and TheoBR, as SP 1065
    /// defines them, and for TheoH's Theo part).
    #[getter]
    fn tau<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, self, |p| p.tau_s)
    }
    /// Averaging factors m (samples per interval).
    #[getter]
    fn m<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        column(py, self, |p| p.m as u64)
    }
    /// The variance sigma^2(tau) in (rate unit)^2.
    #[getter]
    fn avar<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, self, |p| p.avar)
    }
    /// The deviation sigma(tau) = sqrt(avar), in the rate unit.
    #[getter]
    fn adev<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, self, allan_core::AllanPoint::adev)
    }
    /// Lower end of the chi-squared interval of avar at `confidence` (NaN: none).
    #[getter]
    fn ci_low<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, self, |p| p.ci.map_or(f64::NAN, |c| c.0))
    }
    /// Upper end of the chi-squared interval of avar (NaN: none).
    #[getter]
    fn ci_high<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, self, |p| p.ci.map_or(f64::NAN, |c| c.1))
    }
    /// Equivalent degrees of freedom (SP 1065 §5.3; NaN where the noise type is unknown).
    #[getter]
    fn edf<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, self, |p| p.edf.unwrap_or(f64::NAN))
    }
    /// Relative error of the deviation: eq. (1), 1/sqrt(2 (L/m - 1)), for the Allan
    /// family; 1/sqrt(2 EDF) for the total and Theo estimators.
    #[getter]
    fn rel_error<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, self, |p| p.rel_error)
    }
    /// Terms summed at each point.
    #[getter]
    fn terms_count<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        column(py, self, |p| p.terms as u64)
    }
    /// Noise type alpha (S_y ~ f^alpha) identified at each point (NaN: none).
    #[getter]
    fn alpha<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        column(py, self, |p| p.alpha.map_or(f64::NAN, f64::from))
    }
    /// Sample interval (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.curve.dt_s
    }
    /// What a sample was: `rate`, `increments` or `angle`.
    #[getter]
    fn input(&self) -> &'static str {
        self.curve.kind.as_str()
    }
    #[getter]
    fn estimator(&self) -> &'static str {
        self.curve.estimator.as_str()
    }
    /// Confidence level of the intervals (None: no intervals).
    #[getter]
    fn confidence(&self) -> Option<f64> {
        self.curve.confidence
    }
    #[getter]
    fn taus(&self) -> &str {
        &self.taus
    }
    /// Rate unit of the samples (after `scale`), when one was given.
    #[getter]
    fn unit(&self) -> Option<&str> {
        self.unit.as_ref().map(|u| u.label.as_str())
    }
    #[getter]
    fn samples(&self) -> usize {
        self.samples
    }
    /// Number of intervals L of the series.
    #[getter]
    fn intervals(&self) -> usize {
        self.curve.intervals
    }
    fn __len__(&self) -> usize {
        self.curve.points.len()
    }
    /// The fitted model at `tau` (s; None: the curve's taus) as this curve's estimator
    /// sees it: each term times the estimator's response at tau (1 for the Allan variance;
    /// MVAR, TOTVAR, Theo1 ... differ), interpolated between the curve's points. `fit`:
    /// the dict fit() returns, or a dict of coefficients. terms=True: each term's part.
    #[pyo3(signature = (fit, tau = None, terms = false))]
    fn model<'py>(
        &self,
        py: Python<'py>,
        fit: &Bound<'py, PyAny>,
        tau: Option<&Bound<'py, PyAny>>,
        terms: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        crate::notebook::curve_model(py, &self.curve, fit, tau, terms)
    }
    /// The points as a pandas DataFrame: tau_s, m, avar, adev, ci_low, ci_high, edf,
    /// rel_error, alpha, terms (needs pandas).
    fn to_pandas<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        crate::notebook::helpers(slf.py())?.call_method1("table", (slf,))
    }
    /// Draws the curve on log-log axes `ax` (a new figure when None; needs matplotlib):
    /// the points with their intervals, and with `fit` the model and (terms=True) each
    /// term. deviation=True draws sigma instead of sigma^2. Returns the axes.
    #[pyo3(signature = (ax = None, fit = None, deviation = false, terms = true))]
    fn plot<'py>(
        slf: &Bound<'py, Self>,
        ax: Option<&Bound<'py, PyAny>>,
        fit: Option<&Bound<'py, PyAny>>,
        deviation: bool,
        terms: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        crate::notebook::helpers(slf.py())?.call_method1("plot", (slf, ax, fit, deviation, terms))
    }
    /// The settings and the points as HTML (Jupyter shows it).
    fn _repr_html_<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyAny>> {
        crate::notebook::helpers(slf.py())?.call_method1("summary_html", (slf,))
    }
    fn __repr__(&self) -> String {
        format!(
            "AllanCurve({} points, estimator={}, input={}, dt={} s, samples={}, taus={})",
            self.curve.points.len(),
            self.curve.estimator.as_str(),
            self.curve.kind.as_str(),
            self.curve.dt_s,
            self.samples,
            self.taus
        )
    }
}

/// The grid of `taus`: a name or `N`-per-decade text, a number per decade, or a list of
/// averaging factors m.
fn grid_of(taus: Option<&Bound<'_, PyAny>>) -> PyResult<(TauGrid, String)> {
    let Some(t) = taus else {
        return Ok((TauGrid::Octave, "octave".to_owned()));
    };
    if let Some(ms) = crate::args::factor_list("taus", t)? {
        let text = ms
            .iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(",");
        return Ok((TauGrid::List(ms), text));
    }
    let text = if let Ok(s) = t.cast::<PyString>() {
        s.to_cow()?.into_owned()
    } else if !t.is_instance_of::<PyBool>()
        && let Ok(n) = t.extract::<i64>()
    {
        n.to_string()
    } else {
        return Err(value_error(
            "taus: 'octave', 'decade', 'all', a number of points per decade, or a list of averaging factors m",
        ));
    };
    Ok((parse("taus", &text)?, text))
}

/// `x` as a NumPy array of real numbers (a float64 array as it is; complex, object and
/// text arrays refused rather than cast).
fn real_array<'py>(x: &Bound<'py, PyAny>) -> PyResult<PyArrayLike1<'py, f64, AllowTypeChange>> {
    let array = x.py().import("numpy")?.call_method1("asarray", (x,))?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    if kind.is_empty() || !"biuf".contains(kind.as_str()) {
        return Err(value_error(format!(
            "x: real numbers, not an array of dtype {}",
            array.getattr("dtype")?
        )));
    }
    let shape = array.getattr("shape")?;
    array.extract().map_err(|_| {
        value_error(format!(
            "x: a one-dimensional array of samples, not one of shape {shape} (one channel at a time: x[:, k])"
        ))
    })
}

/// The variance curve of samples `x` taken every `dt` seconds: the overlapping Allan
/// variance by default, on the cumulative output x_k (L intervals), at tau = m dt:
///
///     sigma^2(tau) = sum_k (x[k+2m] - 2 x[k+m] + x[k])^2 / (2 tau^2 (L - 2m + 1))
///
/// in (u/s)^2 for samples in u/s after `scale`. Each point carries its terms, eq. (1)
/// relative error 1/sqrt(2 (L/m - 1)), noise type, EDF and chi-squared interval.
///
/// input: 'increments' (u per sample; the default of the CLI, unit files and here: an
///     AnalysisWarning says so when it is not given), 'rate' (u/s) or 'angle'
///     (cumulative u).
/// estimator: oavar, avar, mvar, ohvar, hvar, totvar, mtotvar, htotvar, theo1, theobr,
///     theoh.
/// taus: None or 'octave' (m = 1, 2, 4, ...), 'decade', 'all', points per decade (int),
///     or a list of averaging factors m.
/// confidence: level of the intervals (None: none). scale: physical units per sample
///     unit. unit: the rate unit after scale (deg/s, rad/s, m/s^2, g, ...), for the
///     fit's report units.
///
/// A contiguous float64 array is taken without a NumPy copy (other arrays and lists are
/// converted first); the engine makes its one working copy, the cumulative sum, from it.
/// Raises ValueError.
#[pyfunction]
#[pyo3(signature = (x, dt, input = None, estimator = "oavar", taus = None, confidence = Some(ONE_SIGMA), scale = 1.0, unit = None))]
#[pyo3(
    text_signature = "(x, dt, input=None, estimator='oavar', taus=None, confidence=0.6826894921370859, scale=1.0, unit=None)"
)]
#[allow(clippy::too_many_arguments)] // the keywords of a Python function
pub fn allan_variance(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    dt: f64,
    input: Option<&str>,
    estimator: &str,
    taus: Option<&Bound<'_, PyAny>>,
    confidence: Option<f64>,
    scale: f64,
    unit: Option<&str>,
) -> PyResult<AllanCurve> {
    let x = real_array(x)?;
    let kind: SampleKind = input.map_or(Ok(SampleKind::default()), |i| parse("input", i))?;
    let estimator: Estimator = parse("estimator", estimator)?;
    let unit: Option<RateUnit> = unit.map(|u| parse("unit", u)).transpose()?;
    let (grid, taus) = grid_of(taus)?;
    let options = AnalysisOptions {
        estimator,
        grid,
        confidence,
    };
    // A contiguous float64 array is read where it is; the engine's one working buffer (the
    // cumulative sum the estimators difference) is made from it.
    let samples = match x.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => x.as_array().to_vec(),
    };
    let n = samples.len();
    let curve = py
        .detach(|| analyze_samples(samples, dt, kind, scale, &options))
        .map_err(value_error)?;
    if input.is_none() {
        crate::errors::emit_notes(py, vec![crate::errors::default_input_note()])?;
    }
    Ok(AllanCurve {
        curve,
        samples: n,
        taus,
        unit,
    })
}

/// The noise polynomial fitted to the points of `curve` with rel_error <= max_error (and
/// tau_min <= tau <= tau_max, s):
///
///     sigma^2(tau) = 3 Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2
///
/// method: 'mpo' (log-domain multi-parameter optimisation), 'ls' (IEEE 952 least
/// squares) or 'wls'. Returns a dict with the fields of `fit` in `analyze --format json`
/// (coefficients Q in u, N in u/sqrt(s), B in u/s, K in u/s^1.5, R in u/s^2, None where
/// off or not estimable; `report` in report units when the curve has a unit; residuals,
/// misfit) and the channel's `fit_used`, `band_limited`, `readouts` and `tangents`. Raises ValueError.
#[pyfunction]
#[pyo3(signature = (curve, method = "mpo", terms = "QNBKR", max_error = 0.1, tau_min = None, tau_max = None, skip_band_limited = true))]
#[allow(clippy::too_many_arguments, clippy::fn_params_excessive_bools)]
pub fn fit<'py>(
    py: Python<'py>,
    curve: &AllanCurve,
    method: &str,
    terms: &str,
    max_error: f64,
    tau_min: Option<f64>,
    tau_max: Option<f64>,
    skip_band_limited: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let method: FitMethod = parse("method", method)?;
    let terms: TermSet = parse("terms", terms)?;
    if max_error.is_nan() || max_error <= 0.0 {
        return Err(value_error(format!(
            "max_error={max_error}: the relative-error bound of the points fitted must be > 0"
        )));
    }
    let tau_range = match (tau_min, tau_max) {
        (None, None) => None,
        (lo, hi) => Some((lo.unwrap_or(0.0), hi.unwrap_or(f64::INFINITY))),
    };
    let options = FitOptions {
        method,
        terms,
        max_error,
        tau_range,
        skip_band_limited,
    };
    let done = py.detach(
        || -> Result<(serde_json::Value, Vec<allan_cli::notes::Note>), Box<dyn std::error::Error + Send + Sync>> {
            let fit = fit_curve(&curve.curve, &options)?;
            let notes = allan_cli::notes::fit_notes("fit()", &curve.curve, &fit);
            let text = allan_cli::analyze_json::fit_json(&ChannelResult {
                model: None,
                file: String::new(),
                topic: None,
                name: String::new(),
                samples: curve.samples,
                curve: curve.curve.clone(),
                fit,
                unit: curve.unit.clone(),
                fit_options: options,
                rate: None,
                preprocess: None,
            })?;
            Ok((text, notes))
        },
    );
    let (value, notes) = done.map_err(value_error)?;
    crate::errors::emit_notes(py, notes)?;
    crate::errors::to_python(py, &value)
}
