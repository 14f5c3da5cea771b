//! Readings of a curve beside its fit, as IEEE Std 952, Kalibr-style tools and datasheets
//! take them: the tangents of the characteristic slopes (IEEE 952 Annex C: the line of a
//! term's slope touching the curve from below bounds that term's coefficient), the -1/2
//! line at 1 s (N) and the +1/2 line at 3 s (K), and the deviation's minimum ("in-run bias
//! stability") with `B = min / sqrt(2 ln 2 / pi)` (`min / 0.664`).
//!
//! Each reading is taken where it means what it says: a tangent or a line only through
//! points where its term carries at least half (a line: 80 %) of the fitted model, within the
//! reliability bound, and not band-limited ([`band_limited`]). Where no point qualifies
//! there is no reading. Readings follow the estimator's model ([`crate::response`]): a
//! point's estimate of term `n` is `sqrt(sigma^2 / (w_n tau^n r_n))`.

use crate::analysis::{AllanPoint, AllanVariance};
use crate::fit::Fit;
use crate::model::Term;

/// Least share of the fitted model a term must carry at a point for a tangent through it.
pub const DOMINANT_SHARE: f64 = 0.5;

/// Least share for the points of a line reading (N at 1 s, K at 3 s): a line averages its
/// points, so each must be mostly its term (at a share of 0.5 a point reads `sqrt(2)` times
/// the coefficient).
pub const LINE_SHARE: f64 = 0.8;

/// A tangent: the term's model line through the point that bounds it lowest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangent {
    /// The term whose line the tangent is.
    pub term: Term,
    /// Tau of the point it touches (s).
    pub tau_s: f64,
    /// The coefficient read off, in the curve's rate unit (Q u, N u/sqrt(s), ...): an upper
    /// bound of the term's coefficient.
    pub coefficient: f64,
}

/// The classic readings, in the curve's rate unit (`None` where undefined).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Readouts {
    /// The -1/2 line of the deviation through the points where N dominates, at tau = 1 s.
    pub n_at_1s: Option<f64>,
    /// The +1/2 line through the points where K dominates, at tau = 3 s.
    pub k_at_3s: Option<f64>,
    /// The smallest deviation among the points within the bound (not band-limited), as the
    /// Allan deviation reads it (the estimator's value over its response to flicker), and
    /// its tau.
    pub adev_min: Option<f64>,
    /// Tau of `adev_min` (s).
    pub tau_adev_min_s: Option<f64>,
    /// `adev_min / sqrt(2 ln 2 / pi)`, `adev_min / 0.664`.
    pub b_from_min: Option<f64>,
}

/// The standard error of `ln sigma^2` at a point: `sqrt(2 / edf)`, else `2 sigma_e`.
pub fn log_standard_error(p: &AllanPoint) -> f64 {
    p.edf.map_or(2.0 * p.rel_error, |edf| (2.0 / edf).sqrt())
}

/// The points at the short-tau end that lie below the fit by more than their standard
/// error and the model's 5 % accuracy ([`crate::fit::MODEL_FLOOR`]; a sensor's low-pass
/// filter pulls them down): the leading run of such points, shortest tau first. They are
/// left out of tangents and readings.
pub fn band_limited(curve: &AllanVariance, fit: &Fit) -> Vec<bool> {
    let mut order: Vec<usize> = (0..curve.points.len()).collect();
    order.sort_by(|&a, &b| curve.points[a].tau_s.total_cmp(&curve.points[b].tau_s));
    let mut out = vec![false; curve.points.len()];
    for i in order {
        let p = &curve.points[i];
        // Below by more than the point's standard error and the model's own accuracy.
        let margin = log_standard_error(p).hypot(crate::fit::MODEL_FLOOR);
        match fit.residuals.get(i).copied().flatten() {
            Some(r) if r < -margin => out[i] = true,
            _ => break,
        }
    }
    out
}

/// For every point whose reading of `term` qualifies (within `max_error`, not band-limited,
/// and the term carrying at least `share` of the fit there), the point and its estimate of
/// the coefficient.
fn estimates<'a>(
    curve: &'a AllanVariance,
    fit: &Fit,
    term: Term,
    max_error: f64,
    share: f64,
) -> Vec<(&'a AllanPoint, f64)> {
    let c = fit.coefficients.get(term).unwrap_or(0.0);
    if share > 0.0 && c <= 0.0 {
        return Vec::new();
    }
    let limited = band_limited(curve, fit);
    curve
        .points
        .iter()
        .zip(&limited)
        .filter(|(p, limited)| {
            let r = p.response[term.index()];
            let model = fit.coefficients.model_with(p.tau_s, &p.response);
            !**limited
                && p.avar > 0.0
                && p.avar.is_finite()
                && p.rel_error <= max_error
                && r > 0.0
                && term.value(c, p.tau_s) * r >= share * model
        })
        .map(|(p, _)| {
            let unit = term.value(1.0, p.tau_s) * p.response[term.index()];
            (p, (p.avar / unit).sqrt())
        })
        .collect()
}

/// The tangent of `term` ([`Tangent`]), `None` where no point qualifies.
pub fn tangent(curve: &AllanVariance, fit: &Fit, term: Term, max_error: f64) -> Option<Tangent> {
    lowest(estimates(curve, fit, term, max_error, DOMINANT_SHARE), term)
}

/// An upper bound of `term` whatever the fit made of it (a term it did not resolve): the
/// lowest of its readings over every point within `max_error` that is not band-limited
/// (each point's variance holds at least the term's share).
pub fn upper_bound(
    curve: &AllanVariance,
    fit: &Fit,
    term: Term,
    max_error: f64,
) -> Option<Tangent> {
    lowest(estimates(curve, fit, term, max_error, 0.0), term)
}

fn lowest(estimates: Vec<(&AllanPoint, f64)>, term: Term) -> Option<Tangent> {
    estimates
        .into_iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(p, coefficient)| Tangent {
            term,
            tau_s: p.tau_s,
            coefficient,
        })
}

/// The line of `term`'s slope fitted (least squares in log) through the points where the
/// term carries [`LINE_SHARE`] of the fit: the geometric mean of their estimates.
fn line(curve: &AllanVariance, fit: &Fit, term: Term, max_error: f64) -> Option<f64> {
    let est = estimates(curve, fit, term, max_error, LINE_SHARE);
    (!est.is_empty()).then(|| (est.iter().map(|e| e.1.ln()).sum::<f64>() / est.len() as f64).exp())
}

/// The classic readings of `curve` beside `fit` ([`Readouts`]).
pub fn readouts(curve: &AllanVariance, fit: &Fit, max_error: f64) -> Readouts {
    // The deviation's minimum as the Allan deviation would read it: each point's variance
    // over the estimator's response to flicker (1 for OAVAR; MDEV reads flicker 0.82 times
    // lower), band-limited points left out.
    let limited = band_limited(curve, fit);
    let allan_var = |p: &AllanPoint| p.avar / p.response[Term::B.index()];
    let min = curve
        .points
        .iter()
        .zip(&limited)
        .filter(|(p, l)| {
            !**l && p.avar > 0.0
                && p.avar.is_finite()
                && p.rel_error <= max_error
                && p.response[Term::B.index()] > 0.0
        })
        .map(|(p, _)| p)
        .min_by(|a, b| allan_var(a).total_cmp(&allan_var(b)));
    // sigma(1 s) on the -1/2 line is N; sigma(3 s) on the +1/2 line is K sqrt(3 / 3) = K.
    Readouts {
        n_at_1s: line(curve, fit, Term::N, max_error),
        k_at_3s: line(curve, fit, Term::K, max_error),
        adev_min: min.map(|p| allan_var(p).sqrt()),
        tau_adev_min_s: min.map(|p| p.tau_s),
        b_from_min: min.map(|p| (allan_var(p) / Term::B.weight()).sqrt()),
    }
}

#[cfg(test)]
#[path = "readout_tests.rs"]
mod tests;
