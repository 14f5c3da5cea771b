//! A channel's variance curve averaged over its runs, with an interval that holds both the
//! runs' own statistical spread and the scatter between them.

use crate::analysis::{AllanPoint, AllanVariance};
use crate::confidence::{ONE_SIGMA, chi2_interval};

/// Why the runs of a channel have no mean curve.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeanCurveError {
    /// Fewer than two runs; holds how many were given.
    #[error("a mean curve needs two runs or more, got {0}")]
    TooFewRuns(usize),
    /// A run whose sample interval differs from the first run's by more than [`SAME`].
    #[error("run {run} is sampled every {dt_s} s, run 1 every {first_s} s")]
    OtherInterval {
        /// 1-based number of the run.
        run: usize,
        /// Its sample interval (s).
        dt_s: f64,
        /// The first run's sample interval (s).
        first_s: f64,
    },
    /// A run computed with another estimator than the first run.
    #[error("run {run} was computed with {other}, run 1 with {first}")]
    OtherEstimator {
        /// 1-based number of the run.
        run: usize,
        /// Its estimator's name.
        other: &'static str,
        /// The first run's estimator's name.
        first: &'static str,
    },
    /// No tau is common to every run.
    #[error("the runs share no averaging time")]
    NoCommonTau,
}

/// Relative difference within which two runs' sample intervals, or taus, are the same.
pub const SAME: f64 = 1e-3;

/// The mean of the runs' curves at every tau they all have (the same averaging factor `m`
/// and tau within [`SAME`] relative: intervals read from time stamps differ a little from
/// run to run). A tau where any run's value is not a positive number is left out.
///
/// The value is the arithmetic mean `(1/R) sum sigma_r^2(tau)`. Its interval at the runs'
/// confidence level (68.27 % when they carry none) is the wider, bound by bound, of:
/// - the chi-squared interval of that mean with Satterthwaite's equivalent degrees of
///   freedom `R^2 / sum(1 / nu_r)` (the sum of the runs' `nu_r` when they are equally long;
///   each `nu_r` the point's Greenhall EDF, or `1 / (2 e^2)` from its relative error `e` of
///   the deviation where it has none) — what the runs' own noise allows;
/// - Student's t on the runs' scatter of `ln sigma^2`, used as a relative half-width about
///   the mean so that the interval stays positive on a log axis: the mean times
///   `exp(+-t_{R-1} s_ln / sqrt R)` — what real differences between the runs add.
///
/// The point's `edf` is the Satterthwaite EDF and its relative error `1 / sqrt(2 edf)` (the
/// runs' own noise only); `terms` and `intervals` are the runs' sums.
pub fn mean_curve(runs: &[&AllanVariance]) -> Result<AllanVariance, MeanCurveError> {
    let (first, rest) = match runs {
        [first, rest @ ..] if !rest.is_empty() => (*first, rest),
        _ => return Err(MeanCurveError::TooFewRuns(runs.len())),
    };
    for (i, r) in rest.iter().enumerate() {
        if (r.dt_s - first.dt_s).abs() > SAME * first.dt_s {
            return Err(MeanCurveError::OtherInterval {
                run: i + 2,
                dt_s: r.dt_s,
                first_s: first.dt_s,
            });
        }
        if r.estimator != first.estimator {
            return Err(MeanCurveError::OtherEstimator {
                run: i + 2,
                other: r.estimator.as_str(),
                first: first.estimator.as_str(),
            });
        }
    }
    let level = first.confidence.unwrap_or(ONE_SIGMA);
    let t = crate::mean::coverage_factor_at(runs.len() as f64 - 1.0, level);
    let points: Vec<AllanPoint> = first
        .points
        .iter()
        .filter_map(|p| {
            let same: Vec<&AllanPoint> = runs
                .iter()
                .map(|r| {
                    r.points
                        .iter()
                        .find(|q| q.m == p.m && (q.tau_s - p.tau_s).abs() <= SAME * p.tau_s)
                })
                .collect::<Option<_>>()?;
            mean_point(&same, level, t)
        })
        .collect();
    if points.is_empty() {
        return Err(MeanCurveError::NoCommonTau);
    }
    Ok(AllanVariance {
        estimator: first.estimator,
        dt_s: first.dt_s,
        intervals: runs.iter().map(|r| r.intervals).sum(),
        kind: first.kind,
        confidence: Some(level),
        points,
        preprocess: None,
    })
}

/// The mean of one averaging factor's points (`None` where a value is not usable).
fn mean_point(points: &[&AllanPoint], level: f64, t: f64) -> Option<AllanPoint> {
    if points.iter().any(|p| !(p.avar > 0.0 && p.avar.is_finite())) {
        return None;
    }
    let n = points.len() as f64;
    let avar = points.iter().map(|p| p.avar).sum::<f64>() / n;
    // Satterthwaite: Var(mean) = (1/R^2) sum 2 sigma^4 / nu_r = 2 sigma^4 / nu.
    let inverse_edf: f64 = points
        .iter()
        .map(|p| 1.0 / p.edf.unwrap_or(1.0 / (2.0 * p.rel_error * p.rel_error)))
        .sum();
    let edf = n * n / inverse_edf;
    let logs: Vec<f64> = points.iter().map(|p| p.avar.ln()).collect();
    let half_ln = t * crate::mean::spread(&logs) / n.sqrt();
    let (scatter_lo, scatter_hi) = (avar * (-half_ln).exp(), avar * half_ln.exp());
    let ci = match chi2_interval(avar, edf, level) {
        Some((lo, hi)) => (lo.min(scatter_lo), hi.max(scatter_hi)),
        None => (scatter_lo, scatter_hi),
    };
    let p0 = points[0];
    Some(AllanPoint {
        m: p0.m,
        tau_s: p0.tau_s,
        avar,
        terms: points.iter().map(|p| p.terms).sum(),
        rel_error: 1.0 / (2.0 * edf).sqrt(),
        alpha: p0.alpha,
        alpha_identified: false,
        edf: Some(edf),
        ci: Some(ci),
        averaged: points.iter().map(|p| p.averaged).max().unwrap_or(1),
        response: p0.response,
    })
}
