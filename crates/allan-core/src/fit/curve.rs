//! Fitting a variance curve: which points are used, the fit itself, its residuals and
//! objective.

use super::mpo;
use super::normalized::Normalized;
use super::types::{Fit, FitError, FitMethod, FitOptions};
use crate::analysis::AllanVariance;
use crate::model::{Coefficients, TermSet};

/// Which points of `curve` a fit with `options` uses: those within the bound and the tau
/// range with a positive variance, less the band-limited ones when `skip_band_limited`
/// (found by a first fit on the others).
pub fn fit_selection(curve: &AllanVariance, options: &FitOptions) -> Result<Vec<bool>, FitError> {
    options.validate()?;
    if !curve.points.is_empty() && curve.points.iter().all(|p| p.avar == 0.0) {
        return Err(FitError::Constant);
    }
    let used: Vec<bool> = curve
        .points
        .iter()
        .map(|p| {
            p.rel_error <= options.max_error
                && p.avar > 0.0
                && p.avar.is_finite()
                && options
                    .tau_range
                    .is_none_or(|(lo, hi)| p.tau_s >= lo && p.tau_s <= hi)
        })
        .collect();
    if !options.skip_band_limited {
        return Ok(used);
    }
    let first = fit_used(curve, options, used.clone())?;
    let limited = crate::readout::band_limited(curve, &first);
    Ok(used.iter().zip(&limited).map(|(&u, &l)| u && !l).collect())
}

/// The terms of `options` that the estimator of `curve` can estimate: those it responds to
/// at some used point (a Hadamard variance does not see a rate ramp).
pub fn estimable(curve: &AllanVariance, used: &[bool], terms: TermSet) -> TermSet {
    terms
        .iter()
        .filter(|t| {
            curve
                .points
                .iter()
                .zip(used)
                .any(|(p, &u)| u && p.response[t.index()] > 0.0)
        })
        .fold(TermSet::EMPTY, TermSet::with)
}

/// Fits the estimator's model of the polynomial ([`crate::response`]) to the points of
/// `curve` that `options` selects. Terms the estimator cannot see are left out and listed
/// in [`Fit::not_estimable`].
pub fn fit_curve(curve: &AllanVariance, options: &FitOptions) -> Result<Fit, FitError> {
    fit_used(curve, options, fit_selection(curve, options)?)
}

/// The points of `curve` that `used` marks.
pub(crate) fn points_used<'a>(
    curve: &'a AllanVariance,
    used: &[bool],
) -> Vec<&'a crate::analysis::AllanPoint> {
    curve
        .points
        .iter()
        .zip(used)
        .filter(|(_, u)| **u)
        .map(|(p, _)| p)
        .collect()
}

/// The fit of the points `used` of `curve`.
fn fit_used(curve: &AllanVariance, options: &FitOptions, used: Vec<bool>) -> Result<Fit, FitError> {
    let picked = points_used(curve, &used);
    if picked.is_empty() {
        return Err(FitError::NoPoints {
            total: curve.points.len(),
            max_error: options.max_error,
        });
    }
    let terms = estimable(curve, &used, options.terms);
    let not_estimable = options
        .terms
        .iter()
        .filter(|&t| !terms.contains(t))
        .fold(TermSet::EMPTY, TermSet::with);
    let tau: Vec<f64> = picked.iter().map(|p| p.tau_s).collect();
    let avar: Vec<f64> = picked.iter().map(|p| p.avar).collect();
    let response: Vec<[f64; 5]> = picked.iter().map(|p| p.response).collect();
    let (coefficients, objective) = fit_points_with(&tau, &avar, &response, options.method, terms)?;
    let residuals: Vec<Option<f64>> = curve
        .points
        .iter()
        .map(|p| log_residual(p.avar, coefficients.model_with(p.tau_s, &p.response)))
        .collect();
    let misfit = misfit(curve, &residuals, &used);
    Ok(Fit {
        method: options.method,
        terms,
        not_estimable,
        coefficients,
        objective,
        residuals,
        used,
        misfit,
    })
}

/// Relative model error a fit is allowed on top of a point's statistical one: the method's
/// own accuracy for flicker, red noise and trend (docs/method.md section 4: under 5 %). Without
/// it the points at short tau, known to 0.1 % from millions of terms, would call a real
/// sensor's small departures from the five terms a miss.
pub const MODEL_FLOOR: f64 = 0.05;

/// The largest `|ln sigma^2 - ln p^2|` of the used points over `sqrt(se^2 + MODEL_FLOOR^2)`,
/// `se` the standard error of `ln sigma^2` ([`crate::readout::log_standard_error`]).
fn misfit(curve: &AllanVariance, residuals: &[Option<f64>], used: &[bool]) -> f64 {
    curve
        .points
        .iter()
        .zip(residuals)
        .zip(used)
        .filter(|(_, u)| **u)
        .filter_map(|((p, r), _)| {
            let se = crate::readout::log_standard_error(p);
            r.map(|r| r.abs() / se.hypot(MODEL_FLOOR))
        })
        .fold(0.0, f64::max)
}

/// The points `options` selects fitted with the overlapping Allan variance's polynomial
/// whatever the curve's estimator: what every estimator was fitted with before its own model
/// ([`crate::response`]), kept to compare against.
pub fn fit_as_allan(curve: &AllanVariance, options: &FitOptions) -> Result<Coefficients, FitError> {
    let used = fit_selection(curve, options)?;
    let (tau, avar): (Vec<f64>, Vec<f64>) = curve
        .points
        .iter()
        .zip(&used)
        .filter(|(_, u)| **u)
        .map(|(p, _)| (p.tau_s, p.avar))
        .unzip();
    Ok(fit_points(&tau, &avar, options.method, options.terms)?.0)
}

/// `ln sigma^2 - ln p^2`, when both are positive.
pub fn log_residual(avar: f64, model: f64) -> Option<f64> {
    (avar > 0.0 && model > 0.0 && avar.is_finite() && model.is_finite())
        .then(|| avar.ln() - model.ln())
}

/// Fits the polynomial with `terms` to the points `(tau_k, avar_k)` (all positive) of an
/// estimator that responds like the overlapping Allan variance. Returns the coefficients and
/// the objective value.
pub fn fit_points(
    tau_s: &[f64],
    avar: &[f64],
    method: FitMethod,
    terms: TermSet,
) -> Result<(Coefficients, f64), FitError> {
    fit_points_with(tau_s, avar, &vec![[1.0; 5]; tau_s.len()], method, terms)
}

/// Fits the model `sum_n C_n tau^n response_kn` with `terms` to the points `(tau_k, avar_k)`
/// (all positive). Returns the coefficients and the objective value.
pub fn fit_points_with(
    tau_s: &[f64],
    avar: &[f64],
    response: &[[f64; 5]],
    method: FitMethod,
    terms: TermSet,
) -> Result<(Coefficients, f64), FitError> {
    if terms.is_empty() {
        return Err(FitError::NoTerms);
    }
    if tau_s.is_empty() {
        return Err(FitError::NoPoints {
            total: 0,
            max_error: f64::NAN,
        });
    }
    let prob = Normalized::new(tau_s, avar, response, terms);
    let d = match method {
        FitMethod::Mpo => mpo::solve(&prob),
        FitMethod::Ls => prob.nnls(false),
        FitMethod::Wls => prob.nnls(true),
    };
    let coefficients = prob.coefficients(&d);
    let model: Vec<f64> = tau_s
        .iter()
        .zip(response)
        .map(|(&t, r)| coefficients.model_with(t, r))
        .collect();
    let objective = objective_of_models(method, avar, &model);
    // Never a result with a number that is not one: the fit in normalised variables is
    // sound, but its coefficients or objective in the data's units may leave f64.
    if !objective.is_finite() || coefficients.0.iter().flatten().any(|c| !c.is_finite()) {
        return Err(FitError::Range);
    }
    Ok((coefficients, objective))
}

/// The objective of `method` for the model values `model_k` at the points `avar_k`.
fn objective_of_models(method: FitMethod, avar: &[f64], model: &[f64]) -> f64 {
    let pts = avar.iter().zip(model);
    match method {
        FitMethod::Mpo => pts
            .map(|(&v, &m)| log_residual(v, m).map_or(f64::INFINITY, f64::abs))
            .sum(),
        FitMethod::Ls => {
            // Summed relative to the largest variance, so that the squares of variances
            // near 1e200 do not overflow on the way.
            let scale = avar.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let scale = if scale > 0.0 { scale } else { 1.0 };
            let sum: f64 = pts.map(|(&v, &m)| ((v - m) / scale).powi(2)).sum();
            sum * scale * scale
        }
        FitMethod::Wls => pts.map(|(&v, &m)| (1.0 - m / v).powi(2)).sum(),
    }
}
