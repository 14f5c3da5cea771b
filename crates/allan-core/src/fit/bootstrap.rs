//! Uncertainty of the fitted coefficients by a parametric bootstrap: each used point is
//! redrawn from its chi-squared distribution, `sigma^2* = sigma^2 chi2_nu / nu` with the
//! point's equivalent degrees of freedom `nu` (Greenhall's EDF, or `2 / sigma_e^2` from
//! eq. (1) where no EDF was computed), and the polynomial is fitted again; the standard
//! deviation of the refitted coefficients is their standard uncertainty. The points are
//! drawn independently, which ignores the positive correlation between overlapping
//! estimates at neighbouring taus.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{ChiSquared, Distribution};

use super::curve::{estimable, fit_points_with, fit_selection};
use super::types::{FitError, FitOptions};
use crate::analysis::AllanVariance;
use crate::model::Term;

/// Standard uncertainty of each coefficient (`None` for terms off), from `replicates`
/// refits drawn with `seed`.
pub fn coefficient_uncertainty(
    curve: &AllanVariance,
    options: &FitOptions,
    replicates: usize,
    seed: u64,
) -> Result<[Option<f64>; 5], FitError> {
    let samples = refits(curve, options, replicates, seed)?;
    let n = samples.len() as f64;
    Ok(Term::ALL.map(|t| {
        fitted(&samples, options, t).then(|| {
            let mean = samples.iter().map(|s| s[t.index()]).sum::<f64>() / n;
            (samples
                .iter()
                .map(|s| (s[t.index()] - mean).powi(2))
                .sum::<f64>()
                / (n - 1.0).max(1.0))
            .sqrt()
        })
    }))
}

/// The `quantile` (e.g. 0.95) of each coefficient over `replicates` refits drawn with
/// `seed` (`None` for terms off): an upper bound for a term the fit of the measured curve
/// set to zero (the empirical quantile, the smallest refit value at or above it).
pub fn coefficient_quantile(
    curve: &AllanVariance,
    options: &FitOptions,
    replicates: usize,
    seed: u64,
    quantile: f64,
) -> Result<[Option<f64>; 5], FitError> {
    let samples = refits(curve, options, replicates, seed)?;
    Ok(Term::ALL.map(|t| {
        fitted(&samples, options, t).then(|| {
            let mut v: Vec<f64> = samples.iter().map(|s| s[t.index()]).collect();
            v.sort_by(f64::total_cmp);
            let k = ((quantile * v.len() as f64).ceil() as usize).clamp(1, v.len().max(1)) - 1;
            v.get(k).copied().unwrap_or(f64::NAN)
        })
    }))
}

/// Whether term `t` was asked for and fitted (not left out as not estimable).
fn fitted(samples: &[[f64; 5]], options: &FitOptions, t: Term) -> bool {
    options.terms.contains(t) && samples.first().is_some_and(|s| !s[t.index()].is_nan())
}

/// The coefficients of `replicates` refits of `curve`, each point redrawn from its
/// chi-squared distribution.
fn refits(
    curve: &AllanVariance,
    options: &FitOptions,
    replicates: usize,
    seed: u64,
) -> Result<Vec<[f64; 5]>, FitError> {
    let used = fit_selection(curve, options)?;
    let pts: Vec<(f64, f64, f64, [f64; 5])> = curve
        .points
        .iter()
        .zip(&used)
        .filter(|(_, u)| **u)
        .map(|(p, _)| {
            (
                p.tau_s,
                p.avar,
                p.edf.unwrap_or(2.0 / (p.rel_error * p.rel_error)),
                p.response,
            )
        })
        .collect();
    if pts.is_empty() {
        return Err(FitError::NoPoints {
            total: curve.points.len(),
            max_error: options.max_error,
        });
    }
    let tau: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let response: Vec<[f64; 5]> = pts.iter().map(|p| p.3).collect();
    let terms = estimable(curve, &used, options.terms);
    let draws: Vec<Option<ChiSquared<f64>>> =
        pts.iter().map(|p| ChiSquared::new(p.2).ok()).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut samples: Vec<[f64; 5]> = Vec::with_capacity(replicates);
    for _ in 0..replicates {
        let avar: Vec<f64> = pts
            .iter()
            .zip(&draws)
            .map(|(p, d)| d.as_ref().map_or(p.1, |d| p.1 * d.sample(&mut rng) / p.2))
            .collect();
        let (c, _) = fit_points_with(&tau, &avar, &response, options.method, terms)?;
        samples.push(Term::ALL.map(|t| c.get(t).unwrap_or(f64::NAN)));
    }
    Ok(samples)
}
