//! The variance of a run split at the gaps of its time column ("gap-resistant"): each
//! segment's sum of squared differences and count of terms, pooled, so that no difference
//! spans a gap.
//!
//! For an estimator of the Allan family the variance at averaging factor `m` is a mean
//! over its terms, `sigma^2(m) = S(m) / (c(m) N(m))` with `S` the sum of the squared
//! differences, `N` their count and `c` a factor of `m` and `dt` alone. The segments'
//! terms are pooled as one mean:
//! `sigma^2(m) = sum_s S_s(m) / (c(m) sum_s N_s(m)) = sum_s N_s sigma_s^2 / sum_s N_s`,
//! a segment too short for `m` adding nothing. The segments are independent records, so
//! their equivalent degrees of freedom add (Greenhall's EDF of each), and so do the
//! inverse squares of eq. (1)'s relative errors (`2 (L_s / m - 1)` each).
//!
//! The total and Theo estimators extend each record by reflection at its ends; pooled
//! over segments they would not be the statistic their EDF describes, so they are refused.

use crate::analysis::{AllanPoint, AllanVariance, AnalysisError, AnalysisOptions, analyze_samples};
use crate::confidence::chi2_interval;
use crate::estimator::Family;
use crate::grid::TauGrid;
use crate::preprocess::Segments;
use crate::series::SampleKind;

/// The variance curve of `rate` (physical unit/s, interval `dt_s`) split into `segments`,
/// their terms pooled (module documentation). One segment: [`analyze_samples`].
pub fn analyze_segments(
    rate: Vec<f64>,
    segments: &Segments,
    dt_s: f64,
    options: &AnalysisOptions,
) -> Result<AllanVariance, AnalysisError> {
    let bounds: Vec<(usize, usize)> = segments
        .starts
        .iter()
        .enumerate()
        .map(|(s, &a)| (a, segments.starts.get(s + 1).copied().unwrap_or(rate.len())))
        .filter(|(a, b)| b > a)
        .collect();
    if bounds.len() <= 1 {
        return analyze_samples(rate, dt_s, SampleKind::Rate, 1.0, options);
    }
    let est = options.estimator;
    if est.family() != Family::Allan {
        return Err(AnalysisError::Segments(est.as_str()));
    }
    crate::analysis::check_level(options)?;
    let longest = bounds.iter().map(|(a, b)| b - a).max().unwrap_or(0);
    let grid = options.grid.factors(est.max_m(longest), longest)?;
    let mut curves = Vec::new();
    for &(a, b) in &bounds {
        let max_m = est.max_m(b - a);
        let ms: Vec<usize> = grid.iter().copied().filter(|&m| m <= max_m).collect();
        if ms.is_empty() {
            continue;
        }
        let seg = AnalysisOptions {
            grid: TauGrid::List(ms),
            ..options.clone()
        };
        curves.push(analyze_samples(
            rate[a..b].to_vec(),
            dt_s,
            SampleKind::Rate,
            1.0,
            &seg,
        )?);
    }
    let points = grid
        .iter()
        .filter_map(|&m| {
            let at: Vec<&AllanPoint> = curves
                .iter()
                .filter_map(|c| c.points.iter().find(|p| p.m == m))
                .collect();
            pooled(&at, options.confidence)
        })
        .collect();
    Ok(AllanVariance {
        estimator: est,
        dt_s,
        intervals: bounds.iter().map(|(a, b)| b - a).sum(),
        kind: SampleKind::Rate,
        confidence: options.confidence,
        points,
        preprocess: None,
    })
}

/// One averaging factor's points of the segments, pooled (`None` for none).
fn pooled(at: &[&AllanPoint], confidence: Option<f64>) -> Option<AllanPoint> {
    let main = *at.iter().max_by_key(|p| p.terms)?;
    let terms: usize = at.iter().map(|p| p.terms).sum();
    let weight = |p: &AllanPoint| p.terms as f64 / terms as f64;
    let avar = at.iter().map(|p| weight(p) * p.avar).sum();
    let mut response = [0.0; 5];
    for p in at {
        for (r, q) in response.iter_mut().zip(p.response) {
            *r += weight(p) * q;
        }
    }
    // The segments whose EDF is known (a short one may have none).
    let edf = Some(at.iter().filter_map(|p| p.edf).sum::<f64>())
        .filter(|&e| e > 0.0 && confidence.is_some());
    let inverse: f64 = at.iter().map(|p| p.rel_error.powi(-2)).sum();
    Some(AllanPoint {
        m: main.m,
        tau_s: main.tau_s,
        avar,
        terms,
        rel_error: inverse.powf(-0.5),
        alpha: main.alpha,
        alpha_identified: main.alpha_identified,
        edf,
        ci: edf
            .zip(confidence)
            .and_then(|(e, l)| chi2_interval(avar, e, l)),
        averaged: 1,
        response,
    })
}
