//! Reliability of a variance point: the method's relative error, eq. (1), and chi-squared
//! confidence intervals (NIST SP 1065 §5.3, eq. (45)).

use statrs::distribution::{ChiSquared, ContinuousCDF};

/// The one-sigma confidence level, erf(1/sqrt 2) = 0.6827 ("68.3 %").
pub const ONE_SIGMA: f64 = 0.682_689_492_137_085_9;

/// Relative standard error of the variance estimate at `m` samples per interval on a run
/// of `intervals` samples, docs/method.md eq. (1): `sigma_e = 1 / sqrt(2 (L/m - 1))`.
/// Infinite when `m >= L`.
pub fn relative_error(intervals: usize, m: usize) -> f64 {
    let ratio = intervals as f64 / m as f64 - 1.0;
    if ratio > 0.0 {
        1.0 / (2.0 * ratio).sqrt()
    } else {
        f64::INFINITY
    }
}

/// Chi-squared interval of a variance estimate `var` with `edf` equivalent degrees of
/// freedom at two-sided confidence `level`:
/// `[edf var / chi2_{(1+level)/2}(edf), edf var / chi2_{(1-level)/2}(edf)]`.
/// `None` when `edf` or `level` is unusable.
pub fn chi2_interval(var: f64, edf: f64, level: f64) -> Option<(f64, f64)> {
    if !(edf.is_finite() && edf > 0.0 && level > 0.0 && level < 1.0 && var.is_finite()) {
        return None;
    }
    let (lo_q, hi_q) = chi2_quantiles(edf, level)?;
    interval_of(var, edf, (lo_q, hi_q))
}

/// The quantiles `(chi2_{(1+level)/2}(edf), chi2_{(1-level)/2}(edf))` of
/// [`chi2_interval`]; `None` when `edf` or `level` is unusable.
pub(crate) fn chi2_quantiles(edf: f64, level: f64) -> Option<(f64, f64)> {
    if !(edf.is_finite() && edf > 0.0 && level > 0.0 && level < 1.0) {
        return None;
    }
    let chi = ChiSquared::new(edf).ok()?;
    let lo_q = chi.inverse_cdf(0.5 * (1.0 + level));
    let hi_q = chi.inverse_cdf(0.5 * (1.0 - level));
    (lo_q > 0.0 && hi_q > 0.0).then_some((lo_q, hi_q))
}

/// The least EDF whose quantiles `carry_quantile` carries (below it they are cheap).
pub const CARRY_MIN_EDF: f64 = 1e4;

/// A quantile `q` of the chi-squared distribution with `k` degrees of freedom carried to
/// `k_new`, a little larger, by its standardised offset `w = (q - k) / sqrt(2 k)`: the
/// Cornish-Fisher expansion `q = k + z sqrt(2 k) + (2/3)(z^2 - 1) + O(k^-1/2)` keeps `w`
/// up to terms in `1/k`, so the relative error is about `c(z) (k_new / k - 1) / k`, with
/// `c` about 0.01 at one sigma and 1 at 95 %: below 1e-7 from [`CARRY_MIN_EDF`] on, for
/// `k_new` within 1/1000 of `k` (measured in the test below).
pub(crate) fn carry_quantile(q: f64, k: f64, k_new: f64) -> f64 {
    let w = (q - k) / (2.0 * k).sqrt();
    k_new + w * (2.0 * k_new).sqrt()
}

/// The interval `[edf var / q_lo, edf var / q_hi]` of quantiles `q` (see
/// [`chi2_interval`]).
pub(crate) fn interval_of(var: f64, edf: f64, q: (f64, f64)) -> Option<(f64, f64)> {
    let (lo_q, hi_q) = q;
    if !var.is_finite() {
        return None;
    }
    // (edf / q first: edf x var overflows for variances near the top of f64.) An upper bound
    // beyond f64 gives no interval.
    let (lo, hi) = (var * (edf / lo_q), var * (edf / hi_q));
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq1_bound() {
        // sigma_e <= 0.1 holds up to L/m = 51, docs/method.md §2.
        assert!((relative_error(5100, 100) - 0.1).abs() < 1e-15);
        assert!(relative_error(5100, 101) > 0.1);
        assert_eq!(relative_error(10, 10), f64::INFINITY);
    }

    #[test]
    fn chi2_quantiles() {
        // The bounds put the tail probabilities (1 -+ level)/2 beyond chi2 = edf var / bound.
        let (lo, hi) = chi2_interval(1.0, 10.0, ONE_SIGMA).unwrap();
        let chi = ChiSquared::new(10.0).unwrap();
        assert!((chi.cdf(10.0 / lo) - 0.841_344_746).abs() < 1e-9);
        assert!((chi.cdf(10.0 / hi) - 0.158_655_254).abs() < 1e-9);
        assert!(lo < 1.0 && hi > 1.0);
        // Large edf: the interval tends to var (1 -+ sqrt(2/edf)).
        let (lo, hi) = chi2_interval(1.0, 2.0e6, ONE_SIGMA).unwrap();
        assert!((1.0 - lo - 1e-3).abs() < 2e-5, "{lo}");
        assert!((hi - 1.0 - 1e-3).abs() < 2e-5, "{hi}");
    }
}
#[cfg(test)]
mod carry_tests {
    use super::*;

    #[test]
    fn a_carried_quantile_is_the_quantile_of_the_new_edf() {
        // EDFs from CARRY_MIN_EDF to 1e7, carried by 1/1000, at one sigma and at 95 %
        // (the error measured: 5e-8 at 2e4 and 95 %, 2e-10 at one sigma).
        for level in [ONE_SIGMA, 0.95] {
            for k in [CARRY_MIN_EDF, 2.0e4, 3.1e5, 1.0e6, 1.0e7] {
                let (lo, hi) = chi2_quantiles(k, level).unwrap();
                let k_new = k * 1.001;
                let want = chi2_quantiles(k_new, level).unwrap();
                for (q, w) in [(lo, want.0), (hi, want.1)] {
                    let got = carry_quantile(q, k, k_new);
                    let err = (got / w - 1.0).abs();
                    assert!(err < 1e-7, "edf {k}, level {level}: {got} vs {w}");
                }
            }
        }
    }
}
