//! The Allan-variance family of estimators (IEEE Std 952-1997 Annex C, IEEE Std 1554,
//! NIST SP 1065 §5.2), written on the cumulative output `p_k` of [`crate::phase`].
//!
//! With `L` intervals, `N = L + 1` values of `p`, `m` samples per interval and
//! `tau = m dt`, and the rate `y = to_rate * (p_{k+m} - p_k) / m`:
//!
//! | estimator | statistic | terms |
//! |---|---|---|
//! | overlapping Allan | `1/(2 tau^2 n) sum_k (theta_{k+2m} - 2 theta_{k+m} + theta_k)^2`, every k | `N - 2m` |
//! | non-overlapping Allan | the same with k stepping by m | `floor(L/m) - 1` |
//! | modified Allan | `1/(2 m^2 tau^2 n) sum_j (sum_{i=j}^{j+m-1} (theta_{i+2m} - 2 theta_{i+m} + theta_i))^2` | `N - 3m + 1` |
//! | overlapping Hadamard | `1/(6 tau^2 n) sum_k (theta_{k+3m} - 3 theta_{k+2m} + 3 theta_{k+m} - theta_k)^2` | `N - 3m` |
//! | Hadamard | the same with k stepping by m | `floor(L/m) - 2` |
//!
//! (`theta` in physical units, `theta = to_rate * dt * p`.) All are in (rate unit)^2.

use std::fmt;
use std::str::FromStr;

use crate::phase::Phase;

/// Which variance of the Allan family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Estimator {
    /// Overlapping Allan variance (the method's estimator, the default).
    #[default]
    Overlapping,
    /// Non-overlapping ("normal") Allan variance.
    NonOverlapping,
    /// Modified Allan variance.
    Modified,
    /// Overlapping Hadamard variance.
    OverlappingHadamard,
    /// Non-overlapping Hadamard variance.
    Hadamard,
}

impl Estimator {
    pub const ALL: [Estimator; 5] = [
        Self::Overlapping,
        Self::NonOverlapping,
        Self::Modified,
        Self::OverlappingHadamard,
        Self::Hadamard,
    ];

    /// Short name: `oavar`, `avar`, `mvar`, `ohvar`, `hvar`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Overlapping => "oavar",
            Self::NonOverlapping => "avar",
            Self::Modified => "mvar",
            Self::OverlappingHadamard => "ohvar",
            Self::Hadamard => "hvar",
        }
    }

    /// Order of the difference of `theta` (2 Allan family, 3 Hadamard).
    pub fn difference_order(self) -> usize {
        match self {
            Self::Overlapping | Self::NonOverlapping | Self::Modified => 2,
            Self::OverlappingHadamard | Self::Hadamard => 3,
        }
    }

    pub fn is_overlapping(self) -> bool {
        !matches!(self, Self::NonOverlapping | Self::Hadamard)
    }

    pub fn is_modified(self) -> bool {
        matches!(self, Self::Modified)
    }

    /// Number of terms of the estimator at averaging factor `m` on `intervals` intervals
    /// (0 when `m` is out of range).
    pub fn terms(self, intervals: usize, m: usize) -> usize {
        if m == 0 {
            return 0;
        }
        let n_phase = intervals + 1;
        let sub = |a: usize, b: usize| a.saturating_sub(b);
        match self {
            Self::Overlapping => sub(n_phase, 2 * m),
            Self::NonOverlapping => sub(intervals / m, 1),
            Self::Modified => sub(n_phase + 1, 3 * m),
            Self::OverlappingHadamard => sub(n_phase, 3 * m),
            Self::Hadamard => sub(intervals / m, 2),
        }
    }

    /// Largest averaging factor with at least one term.
    pub fn max_m(self, intervals: usize) -> usize {
        match self {
            Self::Overlapping | Self::NonOverlapping => intervals / 2,
            Self::Modified => (intervals + 1) / 3,
            Self::OverlappingHadamard | Self::Hadamard => intervals / 3,
        }
    }

    /// The variance at averaging factor `m` (caller checks `1 <= m <= max_m`), in
    /// (physical rate)^2, and its number of terms.
    pub(crate) fn variance(self, phase: &Phase, m: usize) -> (f64, usize) {
        let p = &phase.p;
        let n = self.terms(phase.intervals(), m);
        debug_assert!(n > 0);
        let mf = m as f64;
        let (sum, denominator) = match self {
            Self::Overlapping => (sum_sq_second(p, m, n), 2.0 * mf * mf),
            Self::NonOverlapping => (sum_sq_strided(p, m, n, 2), 2.0 * mf * mf),
            Self::Modified => (sum_sq_modified(p, m, n), 2.0 * mf.powi(4)),
            Self::OverlappingHadamard => (sum_sq_third(p, m, n), 6.0 * mf * mf),
            Self::Hadamard => (sum_sq_strided(p, m, n, 3), 6.0 * mf * mf),
        };
        (
            phase.to_rate * phase.to_rate * sum / (denominator * n as f64),
            n,
        )
    }
}

impl fmt::Display for Estimator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Estimator {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let s = s.trim().to_ascii_lowercase();
        let s = s.replace("dev", "var");
        Self::ALL
            .into_iter()
            .find(|e| e.as_str() == s)
            .ok_or_else(|| {
                format!("unknown estimator '{s}' (expected oavar, avar, mvar, ohvar or hvar)")
            })
    }
}

/// Elements summed per block before the block's sum joins the total: the rounding of a sum
/// of `n` squares then grows like `BLOCK + n / BLOCK` ulps instead of `n`.
const BLOCK: usize = 4096;
const LANES: usize = 8;

/// `sum f(k)^2` over `k < n`, in blocks of independent lanes (vectorisable).
#[inline(always)]
fn blocked_sum_sq(n: usize, f: impl Fn(usize) -> f64) -> f64 {
    let mut total = 0.0;
    let mut start = 0;
    while start < n {
        let end = (start + BLOCK).min(n);
        let mut lanes = [0.0f64; LANES];
        let mut k = start;
        while k + LANES <= end {
            for (j, lane) in lanes.iter_mut().enumerate() {
                let d = f(k + j);
                *lane += d * d;
            }
            k += LANES;
        }
        let mut block: f64 = lanes.iter().sum();
        for i in k..end {
            let d = f(i);
            block += d * d;
        }
        total += block;
        start = end;
    }
    total
}

/// `sum_{k<n} (p_{k+2m} - 2 p_{k+m} + p_k)^2`.
fn sum_sq_second(p: &[f64], m: usize, n: usize) -> f64 {
    let (a, b, c) = (&p[..n], &p[m..m + n], &p[2 * m..2 * m + n]);
    blocked_sum_sq(n, |k| c[k] - 2.0 * b[k] + a[k])
}

/// `sum_{k<n} (p_{k+3m} - 3 p_{k+2m} + 3 p_{k+m} - p_k)^2`.
fn sum_sq_third(p: &[f64], m: usize, n: usize) -> f64 {
    let (a, b, c, d) = (
        &p[..n],
        &p[m..m + n],
        &p[2 * m..2 * m + n],
        &p[3 * m..3 * m + n],
    );
    blocked_sum_sq(n, |k| d[k] - 3.0 * c[k] + 3.0 * b[k] - a[k])
}

/// Non-overlapping second (`order` 2) or third (`order` 3) differences at stride `m`.
fn sum_sq_strided(p: &[f64], m: usize, n: usize, order: usize) -> f64 {
    blocked_sum_sq(n, |j| {
        let k = j * m;
        if order == 2 {
            p[k + 2 * m] - 2.0 * p[k + m] + p[k]
        } else {
            p[k + 3 * m] - 3.0 * p[k + 2 * m] + 3.0 * p[k + m] - p[k]
        }
    })
}

/// `sum_{j<n} (sum_{i=j}^{j+m-1} d_i)^2` with `d_i = p_{i+2m} - 2 p_{i+m} + p_i`, the inner
/// sum slid along `j` (exact for integer codes, whose `p` and `d` are exact integers).
fn sum_sq_modified(p: &[f64], m: usize, n: usize) -> f64 {
    let d = |i: usize| p[i + 2 * m] - 2.0 * p[i + m] + p[i];
    let mut inner: f64 = (0..m).map(d).sum();
    let mut total = 0.0;
    let mut block = 0.0;
    for j in 0..n {
        block += inner * inner;
        if j % BLOCK == BLOCK - 1 {
            total += block;
            block = 0.0;
        }
        if j + 1 < n {
            inner += d(j + m) - d(j);
        }
    }
    total + block
}
