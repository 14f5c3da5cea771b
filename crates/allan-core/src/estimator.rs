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

use crate::phase::{Phase, PhaseData};

/// Which variance of the Allan family.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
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
    /// Total variance, TOTVAR (SP 1065 §5.2.11): the second difference on the phase
    /// reflected at both ends, `N - 2` terms at every tau.
    Total,
    /// Modified total variance, MTOT (SP 1065 §5.2.12).
    ModifiedTotal,
    /// Hadamard total variance, HTOT (SP 1065 §5.2.13).
    HadamardTotal,
    /// Theo1 (SP 1065 §5.2.14): tau = 0.75 m dt, m even and at least 10.
    Theo1,
    /// Theo1 scaled by the bias ratio of `TheoBR` (Howe), an estimate of the Allan variance.
    TheoBr,
    /// `TheoH` (Howe): the overlapping Allan variance below tau = T/10 and `TheoBR` above.
    TheoH,
}

/// Which computation an estimator belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Differences of the plain phase (this file).
    Allan,
    /// Differences of the phase reflected at its ends (`crate::total`).
    Total,
    /// Theo1 and its bias-removed forms (`crate::theo`).
    Theo,
}

impl Estimator {
    /// Every estimator, in the order of the enum.
    pub const ALL: [Self; 11] = [
        Self::Overlapping,
        Self::NonOverlapping,
        Self::Modified,
        Self::OverlappingHadamard,
        Self::Hadamard,
        Self::Total,
        Self::ModifiedTotal,
        Self::HadamardTotal,
        Self::Theo1,
        Self::TheoBr,
        Self::TheoH,
    ];

    /// Short name: `oavar`, `avar`, `mvar`, `ohvar`, `hvar`, `totvar`, `mtotvar`, `htotvar`,
    /// `theo1`, `theobr`, `theoh`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Overlapping => "oavar",
            Self::NonOverlapping => "avar",
            Self::Modified => "mvar",
            Self::OverlappingHadamard => "ohvar",
            Self::Hadamard => "hvar",
            Self::Total => "totvar",
            Self::ModifiedTotal => "mtotvar",
            Self::HadamardTotal => "htotvar",
            Self::Theo1 => "theo1",
            Self::TheoBr => "theobr",
            Self::TheoH => "theoh",
        }
    }

    /// Which computation the estimator belongs to.
    pub fn family(self) -> Family {
        match self {
            Self::Total | Self::ModifiedTotal | Self::HadamardTotal => Family::Total,
            Self::Theo1 | Self::TheoBr | Self::TheoH => Family::Theo,
            _ => Family::Allan,
        }
    }

    /// Order of the difference of `theta` (2 Allan family, 3 Hadamard).
    pub fn difference_order(self) -> usize {
        match self {
            Self::OverlappingHadamard | Self::Hadamard | Self::HadamardTotal => 3,
            _ => 2,
        }
    }

    /// Whether the estimator overlaps its averaging windows (all but AVAR and HVAR).
    pub fn is_overlapping(self) -> bool {
        !matches!(self, Self::NonOverlapping | Self::Hadamard)
    }

    /// Whether it is a modified variance (MVAR, MTOT), whose differences are of the phase
    /// averaged over m samples.
    pub fn is_modified(self) -> bool {
        matches!(self, Self::Modified | Self::ModifiedTotal)
    }

    /// `tau / (m dt)`: 0.75 for Theo1, `TheoBR` and `TheoH`'s Theo points (`TheoH`'s Allan points
    /// are computed as [`Estimator::Overlapping`], 1; see `crate::theo`), 1 otherwise.
    pub fn tau_ratio(self) -> f64 {
        match self {
            Self::Theo1 | Self::TheoBr | Self::TheoH => 0.75,
            _ => 1.0,
        }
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
            Self::Total => sub(n_phase, 2),
            Self::ModifiedTotal => sub(n_phase + 1, 3 * m),
            Self::HadamardTotal => sub(intervals + 1, 3 * m),
            Self::Theo1 | Self::TheoBr | Self::TheoH => {
                if m.is_multiple_of(2) && m <= intervals {
                    (n_phase - m) * (m / 2)
                } else {
                    0
                }
            }
        }
    }

    /// Largest averaging factor with at least one term.
    pub fn max_m(self, intervals: usize) -> usize {
        match self {
            Self::Overlapping | Self::NonOverlapping => intervals / 2,
            Self::Modified | Self::ModifiedTotal => (intervals + 1) / 3,
            Self::OverlappingHadamard | Self::Hadamard | Self::HadamardTotal => intervals / 3,
            Self::Total => intervals / 2,
            Self::Theo1 | Self::TheoBr | Self::TheoH => intervals,
        }
    }

    /// The variance of the Allan family (`Family::Allan`) at averaging factor `m` (caller
    /// checks `1 <= m <= max_m`), in (sample rate)^2 (times `phase.to_rate^2`: physical),
    /// and its number of terms.
    pub(crate) fn variance(self, phase: &Phase, m: usize) -> (f64, usize) {
        let n = self.terms(phase.intervals(), m);
        debug_assert!(n > 0);
        let mf = m as f64;
        let (sum, denominator) = match &phase.data {
            PhaseData::Small(p) => (self.sum_of_squares(p, m, n), self.denominator(mf)),
            PhaseData::Wide(p) => (self.sum_of_squares(p, m, n), self.denominator(mf)),
        };
        (sum / (denominator * n as f64), n)
    }

    /// `2 m^2` (Allan), `2 m^4` (modified), `6 m^2` (Hadamard).
    fn denominator(self, mf: f64) -> f64 {
        match self {
            Self::Overlapping | Self::NonOverlapping => 2.0 * mf * mf,
            Self::Modified => 2.0 * mf.powi(4),
            Self::OverlappingHadamard | Self::Hadamard => 6.0 * mf * mf,
            _ => unreachable!("{self} is not of the Allan family"),
        }
    }

    /// The sum of squared differences of the estimator, `n` terms.
    pub(crate) fn sum_of_squares<T: PhaseValue>(self, p: &[T], m: usize, n: usize) -> f64 {
        match self {
            Self::Overlapping => {
                diff_sum_sq([&p[..n], &p[m..m + n], &p[2 * m..2 * m + n]], [1, -2, 1])
            }
            Self::OverlappingHadamard => diff_sum_sq(
                [
                    &p[..n],
                    &p[m..m + n],
                    &p[2 * m..2 * m + n],
                    &p[3 * m..3 * m + n],
                ],
                [-1, 3, -3, 1],
            ),
            Self::NonOverlapping => blocked_sum_sq(n, |j| {
                let k = j * m;
                T::combine([p[k], p[k + m], p[k + 2 * m]], [1, -2, 1])
            }),
            Self::Hadamard => blocked_sum_sq(n, |j| {
                let k = j * m;
                T::combine([p[k], p[k + m], p[k + 2 * m], p[k + 3 * m]], [-1, 3, -3, 1])
            }),
            Self::Modified => sum_sq_modified(p, m, n),
            _ => unreachable!("{self} is not of the Allan family"),
        }
    }
}

impl fmt::Display for Estimator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Estimator {
    type Err = crate::ParseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        // The deviations' names (oadev, mdev, ...) are accepted too.
        crate::util::by_name(
            &Self::ALL,
            Self::as_str,
            &s.to_ascii_lowercase().replace("dev", "var"),
        )
        .ok_or_else(|| {
            crate::ParseError::new(
                crate::Parsed::Estimator,
                s,
                format!(
                    "unknown estimator '{s}' (expected oavar, avar, mvar, ohvar, hvar, totvar, mtotvar, htotvar, theo1, theobr or theoh)"
                ),
            )
        })
    }
}

/// A stored value of the cumulative output.
pub(crate) trait PhaseValue: Copy + Send + Sync {
    /// `sum_j w_j v_j`, exactly for integer storage.
    fn combine<const S: usize>(v: [Self; S], w: [i32; S]) -> f64;
}

impl PhaseValue for f64 {
    #[inline(always)]
    fn combine<const S: usize>(v: [Self; S], w: [i32; S]) -> f64 {
        let mut d = 0.0;
        for j in 0..S {
            d += w[j] as Self * v[j];
        }
        d
    }
}

impl PhaseValue for i32 {
    /// Exact: the values are below 2^27 (see `phase::SMALL_LIMIT`), so a difference with
    /// weights summing to at most 8 in magnitude fits in `i32`.
    #[inline(always)]
    fn combine<const S: usize>(v: [Self; S], w: [i32; S]) -> f64 {
        let mut d = 0i32;
        for j in 0..S {
            d += w[j] * v[j];
        }
        d as f64
    }
}

/// Elements summed per block before the block's sum joins the total: the rounding of a sum
/// of `n` squares then grows like `BLOCK + n / BLOCK` ulps instead of `n`.
const BLOCK: usize = 4096;
const LANES: usize = 8;

/// `sum_k (sum_j w_j s_j[k])^2` over equal-length slices `s_j` (the difference of order
/// `S - 1` with binomial weights `w`), in blocks of independent lanes so that it vectorises.
#[inline(always)]
fn diff_sum_sq_body<T: PhaseValue, const S: usize>(s: [&[T]; S], w: [i32; S]) -> f64 {
    let n = s[0].len();
    let mut total = 0.0;
    let mut start = 0;
    while start < n {
        let end = (start + BLOCK).min(n);
        let blk: [&[T]; S] = std::array::from_fn(|j| &s[j][start..end]);
        let len = end - start;
        let mut lanes = [0.0f64; LANES];
        let whole = len / LANES * LANES;
        let mut k = 0;
        while k < whole {
            let chunk: [&[T; LANES]; S] =
                std::array::from_fn(|j| blk[j][k..k + LANES].try_into().unwrap());
            for (i, lane) in lanes.iter_mut().enumerate() {
                let d = T::combine(std::array::from_fn(|j| chunk[j][i]), w);
                *lane += d * d;
            }
            k += LANES;
        }
        let mut block: f64 = lanes.iter().sum();
        for i in whole..len {
            let d = T::combine(blk.map(|col| col[i]), w);
            block += d * d;
        }
        total += block;
        start = end;
    }
    total
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn diff_sum_sq_avx2<T: PhaseValue, const S: usize>(s: [&[T]; S], w: [i32; S]) -> f64 {
    diff_sum_sq_body(s, w)
}

/// [`diff_sum_sq_body`], with AVX2 and FMA where the processor has them.
#[allow(
    unsafe_code,
    reason = "a target-feature call after the feature test, see SAFETY"
)]
pub(crate) fn diff_sum_sq<T: PhaseValue, const S: usize>(s: [&[T]; S], w: [i32; S]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the processor supports the features the function was compiled for.
        return unsafe { diff_sum_sq_avx2(s, w) };
    }
    diff_sum_sq_body(s, w)
}

/// Sum of squares of `f(j)`, `j < n`, blocked like [`diff_sum_sq_body`] (strided access
/// does not vectorise; these estimators have `L / m` terms only).
fn blocked_sum_sq(n: usize, f: impl Fn(usize) -> f64) -> f64 {
    let mut total = 0.0;
    let mut block = 0.0;
    for j in 0..n {
        let d = f(j);
        block += d * d;
        if j % BLOCK == BLOCK - 1 {
            total += block;
            block = 0.0;
        }
    }
    total + block
}

/// `sum_{j<n} (sum_{i=j}^{j+m-1} d_i)^2` with `d_i = p_{i+2m} - 2 p_{i+m} + p_i`, the inner
/// sum slid along `j` (exact for integer codes, whose `p` and `d` are exact integers).
fn sum_sq_modified<T: PhaseValue>(p: &[T], m: usize, n: usize) -> f64 {
    let d = |i: usize| T::combine([p[i], p[i + m], p[i + 2 * m]], [1, -2, 1]);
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
