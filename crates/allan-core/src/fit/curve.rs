//! Fitting a variance curve: which points are used, the fit itself, its residuals and
//! objective.

use super::mpo;
use super::normalized::Normalized;
use super::types::{Fit, FitError, FitMethod, FitOptions};
use crate::analysis::AllanVariance;
use crate::model::{Coefficients, TermSet};

/// Which points of `curve` a fit with `options` uses.
pub fn fit_selection(curve: &AllanVariance, options: &FitOptions) -> Result<Vec<bool>, FitError> {
    options.validate()?;
    if !curve.points.is_empty() && curve.points.iter().all(|p| p.avar == 0.0) {
        return Err(FitError::Constant);
    }
    Ok(curve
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
        .collect())
}

/// Fits the polynomial to the points of `curve` that `options` selects.
pub fn fit_curve(curve: &AllanVariance, options: &FitOptions) -> Result<Fit, FitError> {
    let used = fit_selection(curve, options)?;
    let (tau, avar): (Vec<f64>, Vec<f64>) = curve
        .points
        .iter()
        .zip(&used)
        .filter(|(_, u)| **u)
        .map(|(p, _)| (p.tau_s, p.avar))
        .unzip();
    if tau.is_empty() {
        return Err(FitError::NoPoints {
            total: curve.points.len(),
            max_error: options.max_error,
        });
    }
    let (coefficients, objective) = fit_points(&tau, &avar, options.method, options.terms)?;
    let residuals = curve
        .points
        .iter()
        .map(|p| log_residual(p.avar, coefficients.model(p.tau_s)))
        .collect();
    Ok(Fit {
        method: options.method,
        terms: options.terms,
        coefficients,
        objective,
        residuals,
        used,
    })
}

/// `ln sigma^2 - ln p^2`, when both are positive.
pub fn log_residual(avar: f64, model: f64) -> Option<f64> {
    (avar > 0.0 && model > 0.0 && avar.is_finite() && model.is_finite())
        .then(|| avar.ln() - model.ln())
}

/// Fits the polynomial with `terms` to the points `(tau_k, avar_k)` (all positive).
/// Returns the coefficients and the objective value.
pub fn fit_points(
    tau_s: &[f64],
    avar: &[f64],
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
    let prob = Normalized::new(tau_s, avar, terms);
    let d = match method {
        FitMethod::Mpo => mpo::solve(&prob),
        FitMethod::Ls => prob.nnls(false),
        FitMethod::Wls => prob.nnls(true),
    };
    let coefficients = prob.coefficients(&d);
    let objective = objective(method, tau_s, avar, &coefficients);
    // Never a result with a number that is not one: the fit in normalised variables is
    // sound, but its coefficients or objective in the data's units may leave f64.
    if !objective.is_finite() || coefficients.0.iter().flatten().any(|c| !c.is_finite()) {
        return Err(FitError::Range);
    }
    Ok((coefficients, objective))
}

/// The objective of `method` for `coefficients` on the points.
pub fn objective(
    method: FitMethod,
    tau_s: &[f64],
    avar: &[f64],
    coefficients: &Coefficients,
) -> f64 {
    let pts = tau_s.iter().zip(avar);
    match method {
        FitMethod::Mpo => pts
            .map(|(&t, &v)| log_residual(v, coefficients.model(t)).map_or(f64::INFINITY, f64::abs))
            .sum(),
        FitMethod::Ls => {
            // Summed relative to the largest variance, so that the squares of variances
            // near 1e200 do not overflow on the way.
            let scale = avar.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let scale = if scale > 0.0 { scale } else { 1.0 };
            let sum: f64 = pts
                .map(|(&t, &v)| ((v - coefficients.model(t)) / scale).powi(2))
                .sum();
            sum * scale * scale
        }
        FitMethod::Wls => pts
            .map(|(&t, &v)| (1.0 - coefficients.model(t) / v).powi(2))
            .sum(),
    }
}
