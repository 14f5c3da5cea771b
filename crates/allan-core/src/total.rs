//! The total variances (NIST SP 1065 §5.2.11-5.2.13; Howe and Greenhall 1997, Howe 1999):
//! the Allan family's differences taken on the data extended by reflection at its ends, so
//! that every tau has about as many terms as the record has points.
//!
//! On the cumulative output `x_0 .. x_{N-1}` (phase; `N = L + 1`):
//!
//! * **TOTVAR** `= 1/(2 m^2 (N-2)) sum_{i=1}^{N-2} (x*_{i-m} - 2 x*_i + x*_{i+m})^2` with
//!   `x*_{-j} = 2 x_0 - x_j` and `x*_{N-1+j} = 2 x_{N-1} - x_{N-1-j}` (inverted reflection).
//! * **MTOT**: for each of the `N - 3m + 1` runs of `3m` phase points, the half-average line
//!   (through the means of its first and second halves) is removed, the run is extended by
//!   uninverted even reflection to `9m` points, and the `6m` second differences of its
//!   m-point averages are squared and averaged; MTOT is the mean of those over the runs,
//!   divided by `2 tau^2`.
//! * **HTOT**: the same on the `L - 3m + 1` runs of `3m` rate values (line removed,
//!   reflected to `9m`), the second differences of the m-point rate averages (third
//!   differences of the phase), squared, averaged and divided by 6; at m = 1 it is the
//!   overlapping Hadamard variance (as in Stable32).
//!
//! Values are without bias correction (Stable32's "no bias" results; the published SP 1065
//! MTOT and HTOT rows divide by a noise-dependent factor). MTOT and HTOT cost `6m` terms per
//! run: above a quarter of [`crate::reduce::WORK`] terms (each costs about four of Theo1's
//! vectorised ones) they are computed on the rate pre-averaged over `b` samples (every
//! `b`-th phase point), which [`crate::reduce::stride`] chooses.

use crate::estimator::{Estimator, diff_sum_sq};
use crate::reduce::{decimate, stride};

/// Fewest samples per average that MTOT and HTOT keep when the rate is pre-averaged.
const MIN_AVERAGED: usize = 16;

/// A term of MTOT or HTOT (three running sums through the reflected run) costs about four
/// of Theo1's vectorised ones.
const COST_PER_TERM: f64 = 4.0;

/// TOTVAR at `m` on the phase `x` (sample units): `(sum, terms)`, the variance being
/// `to_rate^2 sum / (2 m^2 terms)`.
pub(crate) fn total_sum(x: &[f64], m: usize) -> (f64, usize) {
    let n = x.len();
    let (first, last) = (x[0], x[n - 1]);
    let at = |i: isize| -> f64 {
        if i < 0 {
            2.0 * first - x[(-i) as usize]
        } else if i as usize >= n {
            2.0 * last - x[2 * (n - 1) - i as usize]
        } else {
            x[i as usize]
        }
    };
    let term = |i: usize| {
        let i = i as isize;
        let d = at(i - m as isize) - 2.0 * at(i) + at(i + m as isize);
        d * d
    };
    let terms = n - 2;
    // Centres 1..=N-2; those in m..=N-1-m need no reflection and go through the vector sum.
    let lo = m.max(1);
    let hi = (n - m).max(lo);
    let mut sum: f64 = (1..lo).map(term).sum();
    if hi > lo {
        let k = hi - lo;
        sum += diff_sum_sq(
            [
                &x[lo - m..lo - m + k],
                &x[lo..lo + k],
                &x[lo + m..lo + m + k],
            ],
            [1, -2, 1],
        );
    }
    sum += (hi..n - 1).map(term).sum::<f64>();
    (sum, terms)
}

/// `sum over runs of mean_t (S1 - 2 S2 + S3)^2`, the runs being the `v.len() - 3m + 1`
/// windows of `3m` values, each with its half-average line removed and extended by even
/// reflection to `9m`; `S1..S3` are sums of `m` consecutive extended values, slid over the
/// `6m` positions. Returns the sum and the number of runs.
pub(crate) fn reflected_sum(v: &[f64], m: usize) -> (f64, usize) {
    let w = 3 * m;
    let runs = v.len() + 1 - w;
    let half = w / 2;
    let mut prefix = Vec::with_capacity(v.len() + 1);
    prefix.push(0.0);
    let mut acc = 0.0;
    for &a in v {
        acc += a;
        prefix.push(acc);
    }
    let mut total = 0.0;
    let mut ext = vec![0.0; w];
    for s in 0..runs {
        let mean1 = (prefix[s + half] - prefix[s]) / half as f64;
        let mean2 = (prefix[s + w] - prefix[s + w - half]) / half as f64;
        let mut run = 0.0;
        run_differences(&v[s..s + w], (mean1, mean2), m, &mut ext, |d| run += d * d);
        total += run / (2 * w) as f64;
    }
    (total, runs)
}

/// The `6m` second differences of `m`-sums of one run of `w = 3m` values whose half
/// averages (of its first and last `floor(w/2)` values) are `means`: the run less its
/// half-average line, extended by even reflection to `9m` values (reflected, the run,
/// reflected), each difference passed to `each`. `ext` is scratch of `w` values. A linear
/// map of the run, which [`crate::response`] applies to unit vectors.
pub(crate) fn run_differences(
    run: &[f64],
    (mean1, mean2): (f64, f64),
    m: usize,
    ext: &mut [f64],
    mut each: impl FnMut(f64),
) {
    let w = run.len();
    let half = w / 2;
    // Distance between the centres of the two half averages (floor(w/2) points each; the
    // middle point of an odd run belongs to neither).
    let gap = w.div_ceil(2) as f64;
    let slope = (mean2 - mean1) / gap;
    // The line through the first half's mean (its centre is at (half - 1) / 2).
    let base = mean1 - slope * (half as f64 - 1.0) / 2.0;
    for (j, e) in ext.iter_mut().enumerate() {
        *e = run[j] - (base + slope * j as f64);
    }
    // Index k of the 9m extended run: reflected, the run, reflected.
    let at = |k: usize| -> f64 {
        if k < w {
            ext[w - 1 - k]
        } else if k < 2 * w {
            ext[k - w]
        } else {
            ext[3 * w - 1 - k]
        }
    };
    let mut s1: f64 = (0..m).map(at).sum();
    let mut s2: f64 = (m..2 * m).map(at).sum();
    let mut s3: f64 = (2 * m..3 * m).map(at).sum();
    for t in 0..2 * w {
        each(s1 - 2.0 * s2 + s3);
        if t + 1 < 2 * w {
            s1 += at(t + m) - at(t);
            s2 += at(t + 2 * m) - at(t + m);
            s3 += at(t + 3 * m) - at(t + 2 * m);
        }
    }
}

/// A total variance at `m` on the phase `x` (sample units): the variance in (sample
/// rate)^2, its number of terms (on the data it was computed on) and the pre-averaging `b`
/// (1: the full data).
pub(crate) fn total_variance(est: Estimator, x: &[f64], m: usize) -> (f64, usize, usize) {
    let b = match est {
        Estimator::Total => 1,
        Estimator::HadamardTotal if m == 1 => 1,
        _ => stride(
            x.len(),
            m,
            |mb| mb >= MIN_AVERAGED,
            |n, mb| (n + 1).saturating_sub(3 * mb) as f64 * 6.0 * mb as f64 * COST_PER_TERM,
        ),
    };
    let (v, terms) = total_at(est, x, m, b);
    (v, terms, b)
}

/// A total variance at `m` in (sample rate)^2 on the rate pre-averaged over `b` samples
/// (`b` divides `m`), and its number of terms.
pub(crate) fn total_at(est: Estimator, x: &[f64], m: usize, b: usize) -> (f64, usize) {
    let mf = m as f64;
    let xb = decimate(x, b);
    let mb = m / b;
    let mbf = mb as f64;
    match est {
        Estimator::Total => {
            let (sum, terms) = total_sum(&xb, mb);
            (sum / (2.0 * mbf * mbf * terms as f64), terms)
        }
        Estimator::ModifiedTotal => {
            let (sum, runs) = reflected_sum(&xb, mb);
            (sum / (mbf * mbf * 2.0 * mf * mf * runs as f64), runs)
        }
        Estimator::HadamardTotal if m == 1 => {
            let n = x.len() - 3;
            let sum = diff_sum_sq(
                [&x[..n], &x[1..n + 1], &x[2..n + 2], &x[3..n + 3]],
                [-1, 3, -3, 1],
            );
            (sum / (6.0 * n as f64), n)
        }
        Estimator::HadamardTotal => {
            let bf = b as f64;
            let rate: Vec<f64> = xb.windows(2).map(|w| (w[1] - w[0]) / bf).collect();
            let (sum, runs) = reflected_sum(&rate, mb);
            (sum / (mbf * mbf * 6.0 * runs as f64), runs)
        }
        _ => unreachable!("{est} is not a total variance"),
    }
}
