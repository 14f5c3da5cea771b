//! One call from a series to its variance curve: the estimator on a tau grid, each point
//! with its term count, eq. (1) error, identified noise type, EDF and confidence interval.
//! One concern (the curve and its points); just over 400 lines with every field documented.

use crate::confidence::{ONE_SIGMA, chi2_interval, relative_error};
use crate::edf::point_edf;
use crate::estimator::{Estimator, Family};
use crate::grid::{GridError, TauGrid};
use crate::noise_id::identify;
use crate::phase::{Phase, into_phase, phase};
use crate::series::{SampleKind, Series, SeriesError};
use crate::theo::{self, is_theo1_factor};
use crate::total::total_variance;

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisOptions {
    /// The variance to compute (OAVAR, AVAR, MVAR, Hadamard, total, Theo1 ...).
    pub estimator: Estimator,
    /// The averaging factors m (tau = m dt) to evaluate.
    pub grid: TauGrid,
    /// Two-sided confidence level of the chi-squared intervals; `None` computes none.
    pub confidence: Option<f64>,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            estimator: Estimator::Overlapping,
            grid: TauGrid::Octave,
            confidence: Some(ONE_SIGMA),
        }
    }
}

/// Why an analysis failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The samples are not a valid series.
    #[error(transparent)]
    Series(#[from] SeriesError),
    /// The tau grid is not valid for this series.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// A confidence level outside (0, 1).
    #[error("the confidence level {0} must lie strictly between 0 and 1")]
    Level(f64),
    /// An estimator that cannot be pooled over segments (the total and Theo families) asked
    /// of a split run; holds its name.
    #[error(
        "the {0} estimator cannot be pooled over a run split (at its gaps or outliers): choose one of the Allan family (oavar, avar, mvar, ohvar, hvar), or fill the gaps and replace the outliers"
    )]
    Segments(&'static str),
    /// An estimator other than OAVAR asked of a recording being followed; holds its name.
    #[error(
        "a recording followed as it grows is analysed with the overlapping Allan variance (oavar), not {0}: analyse the finished file with {0}"
    )]
    Follow(&'static str),
    /// Theo1 asked at an averaging factor that is odd or below 10.
    #[error("Theo1 needs an even averaging factor of at least 10, not m = {0}")]
    Theo1Factor(usize),
    /// The physical variance at a point over- or underflows an `f64`.
    #[error(
        "the variance at tau = {tau_s} s is about 1e{exponent:.0} (unit/s)^2, beyond what a 64-bit float holds (1e-308 .. 1e308): give the samples in a unit nearer their size (the scale factor)"
    )]
    Range {
        /// The point's averaging time (s).
        tau_s: f64,
        /// Decimal exponent of the variance, in (physical unit/s)^2.
        exponent: f64,
    },
}

/// One point of the variance curve.
#[derive(Debug, Clone, PartialEq)]
pub struct AllanPoint {
    /// Averaging factor (samples per interval).
    pub m: usize,
    /// Averaging time (s): `m dt`, or `0.75 m dt` at a Theo point of Theo1, `TheoBR` or
    /// `TheoH` ([`Estimator::tau_ratio`]).
    pub tau_s: f64,
    /// The variance of the rate, (physical unit/s)^2.
    pub avar: f64,
    /// Number of terms in the estimator's sum.
    pub terms: usize,
    /// Relative standard error of the deviation: docs/method.md eq. (1) for the Allan family,
    /// `1 / sqrt(2 edf)` for the total and Theo estimators.
    pub rel_error: f64,
    /// Noise type used for the EDF (alpha of `S_y ~ f^alpha`); `None` when no confidence
    /// interval was asked for.
    pub alpha: Option<i32>,
    /// Whether `alpha` was identified at this point (lag-1 ACF needs about 30 averages);
    /// otherwise it is carried over from the nearest shorter tau that had one.
    pub alpha_identified: bool,
    /// Greenhall's equivalent degrees of freedom.
    pub edf: Option<f64>,
    /// Bounds of the variance at the requested confidence.
    pub ci: Option<(f64, f64)>,
    /// Samples the rate was pre-averaged over for this point (1: the full data; see
    /// `crate::reduce`).
    pub averaged: usize,
    /// The estimator's expectation of each noise term (Q N B K R) over the Allan
    /// polynomial's term at this tau ([`crate::response`]): 1 for OAVAR; 0 for a term the
    /// estimator cannot see (the ramp under a Hadamard variance). The fit's model of this
    /// point is `sum_n C_n tau^n response[n]`.
    pub response: [f64; 5],
}

impl AllanPoint {
    /// The deviation, sqrt of the variance.
    pub fn adev(&self) -> f64 {
        self.avar.sqrt()
    }
}

/// A variance curve of one series.
#[derive(Debug, Clone, PartialEq)]
pub struct AllanVariance {
    /// The estimator that made the curve.
    pub estimator: Estimator,
    /// The sample interval of the series analysed (s); after averaging, the averaged one.
    pub dt_s: f64,
    /// Number of intervals `L`.
    pub intervals: usize,
    /// What the samples were (increments, rate, angle) before they became a rate.
    pub kind: SampleKind,
    /// The two-sided confidence level of each point's `ci`; `None` when none were computed.
    pub confidence: Option<f64>,
    /// The points, in increasing tau.
    pub points: Vec<AllanPoint>,
    /// What was done to the samples before (none: the run as read).
    pub preprocess: Option<crate::preprocess::PreprocessLog>,
}

/// The variance curve of raw `samples` (as loaded) with interval `dt_s`, kind and scale
/// factor: the series validated, then [`analyze`]d.
pub fn analyze_samples(
    samples: Vec<f64>,
    dt_s: f64,
    kind: SampleKind,
    scale: f64,
    options: &AnalysisOptions,
) -> Result<AllanVariance, AnalysisError> {
    let series = Series::new(samples, dt_s, kind)?.with_scale(scale)?;
    check_level(options)?;
    let kind = series.kind();
    // The samples become their cumulative sum: a long run is held once.
    from_phase(&into_phase(series)?, kind, dt_s, options)
}

/// The variance curve of `series`.
pub fn analyze(series: &Series, options: &AnalysisOptions) -> Result<AllanVariance, AnalysisError> {
    check_level(options)?;
    from_phase(&phase(series)?, series.kind(), series.dt_s(), options)
}

pub(crate) fn check_level(options: &AnalysisOptions) -> Result<(), AnalysisError> {
    match options.confidence {
        Some(level) if !(level > 0.0 && level < 1.0) => Err(AnalysisError::Level(level)),
        _ => Ok(()),
    }
}

/// The variance curve from the cumulative output of a series of `kind` and interval `dt_s`.
pub(crate) fn from_phase(
    ph: &Phase,
    kind: SampleKind,
    dt_s: f64,
    options: &AnalysisOptions,
) -> Result<AllanVariance, AnalysisError> {
    let intervals = ph.intervals();
    let est = options.estimator;
    let grid = options.grid.factors(est.max_m(intervals), intervals)?;
    let is_phase = kind == SampleKind::Angle;
    // Each point's averaging factor and the estimator that computes it (TheoH joins two).
    let planned: Vec<(usize, Estimator)> = match est.family() {
        Family::Theo => theo_plan(est, &options.grid, &grid, intervals)?,
        _ => grid.iter().map(|&m| (m, est)).collect(),
    };
    let values = LongTau::new(ph, est);
    // The EDF gives the reliability of the total and Theo points, so their noise type is
    // identified even when no interval is asked for.
    let identify_noise = options.confidence.is_some() || est.family() != Family::Allan;

    let points: Vec<Result<AllanPoint, AnalysisError>> =
        crate::util::par_map(&planned, |&(m, at)| {
            let (v, terms, averaged) = values.variance(ph, at, m);
            let tau_s = at.tau_ratio() * m as f64 * dt_s;
            let avar = physical(ph.to_rate, v, tau_s)?;
            let tau_m = ((tau_s / dt_s).round() as usize).max(1);
            let ratio = values.ratio_of(at);
            let response = crate::response::response(at, m / averaged, intervals / averaged + 1)
                .map(|r| ratio * r);
            let id = identify_noise
                .then(|| noise_at(ph, tau_m, is_phase, at))
                .flatten();
            Ok(AllanPoint {
                m,
                tau_s,
                avar,
                terms,
                rel_error: relative_error(intervals, m),
                alpha: id,
                alpha_identified: id.is_some(),
                edf: None,
                ci: None,
                averaged,
                response,
            })
        });
    let mut points = points.into_iter().collect::<Result<Vec<_>, _>>()?;
    let computed_by: Vec<Estimator> = planned.iter().map(|&(_, at)| at).collect();
    complete_points(
        &mut points,
        &computed_by,
        est,
        intervals,
        identify_noise,
        options,
        |pt, edf, level| chi2_interval(pt.avar, edf, level),
    );
    Ok(AllanVariance {
        estimator: est,
        dt_s,
        intervals,
        kind,
        confidence: options.confidence,
        points,
        preprocess: None,
    })
}

/// The EDF, the generalised eq. (1) error and the confidence interval of `points` (each
/// computed by `computed_by[i]`, for the curve of `est` on `intervals`), their noise types
/// carried over first where `identify_noise`; `interval(point, edf, level)` gives the
/// confidence interval ([`chi2_interval`], or one that reuses earlier quantiles).
pub(crate) fn complete_points(
    points: &mut [AllanPoint],
    computed_by: &[Estimator],
    est: Estimator,
    intervals: usize,
    identify_noise: bool,
    options: &AnalysisOptions,
    mut interval: impl FnMut(&AllanPoint, f64, f64) -> Option<(f64, f64)>,
) {
    if identify_noise {
        carry_noise_types(points, est);
        for (pt, &at) in points.iter_mut().zip(computed_by) {
            pt.edf = pt
                .alpha
                .and_then(|alpha| point_edf(at, alpha, pt.m, intervals, pt.averaged));
            if at.family() != Family::Allan {
                // Eq. (1) generalised: the relative standard error of the deviation,
                // 1 / sqrt(2 edf) (eq. (1) is this with edf = L/m - 1).
                pt.rel_error = pt.edf.map_or(f64::INFINITY, |edf| 1.0 / (2.0 * edf).sqrt());
            }
        }
    }
    if let Some(level) = options.confidence {
        for pt in points.iter_mut() {
            pt.ci = pt.edf.and_then(|edf| interval(pt, edf, level));
        }
    } else {
        for pt in points.iter_mut() {
            pt.edf = None;
        }
    }
}

/// A variance `v` in (sample rate)^2 times `to_rate^2`, or why it cannot be held in an
/// `f64` (the samples were normalised, so only the physical result can leave the range).
pub(crate) fn physical(to_rate: f64, v: f64, tau_s: f64) -> Result<f64, AnalysisError> {
    if !v.is_finite() {
        // The samples' own sums left the range (magnitudes near 1e308).
        return Err(AnalysisError::Range {
            tau_s,
            exponent: f64::INFINITY,
        });
    }
    let k2 = to_rate * to_rate;
    let avar = if k2.is_finite() && k2 >= f64::MIN_POSITIVE {
        k2 * v
    } else {
        let a = to_rate.abs() * v.sqrt();
        a * a
    };
    if v > 0.0 && !(avar.is_finite() && avar >= f64::MIN_POSITIVE) {
        let exponent = 2.0 * to_rate.abs().log10() + v.log10();
        return Err(AnalysisError::Range { tau_s, exponent });
    }
    Ok(avar)
}

/// The Theo points of the grid: an explicit list is taken as Theo1's own `m` (even, at least
/// 10) for Theo1 and `TheoBR`; every other grid goes through [`crate::theo::factors`].
fn theo_plan(
    est: Estimator,
    grid: &TauGrid,
    factors: &[usize],
    intervals: usize,
) -> Result<Vec<(usize, Estimator)>, AnalysisError> {
    if let (TauGrid::List(list), true) = (grid, est != Estimator::TheoH) {
        if let Some(&m) = list.iter().find(|&&m| !is_theo1_factor(m)) {
            return Err(AnalysisError::Theo1Factor(m));
        }
        return Ok(list.iter().map(|&m| (m, est)).collect());
    }
    let plan: Vec<(usize, Estimator)> = theo::factors(est, factors, intervals)
        .into_iter()
        .map(|(m, theo)| (m, if theo { est } else { Estimator::Overlapping }))
        .collect();
    if plan.is_empty() {
        return Err(GridError::TooShort { intervals }.into());
    }
    Ok(plan)
}

/// What the total and Theo estimators need beyond the phase: the phase as `f64`, and
/// `TheoBR`'s bias ratio.
struct LongTau<'a> {
    x: Option<std::borrow::Cow<'a, [f64]>>,
    ratio: f64,
}

impl<'a> LongTau<'a> {
    fn new(ph: &'a Phase, est: Estimator) -> Self {
        if est.family() == Family::Allan {
            return Self {
                x: None,
                ratio: 1.0,
            };
        }
        let x = ph.as_f64();
        let ratio = match est {
            Estimator::TheoBr | Estimator::TheoH => theo::bias_ratio(&x).unwrap_or(1.0),
            _ => 1.0,
        };
        Self { x: Some(x), ratio }
    }

    /// The factor of a point computed by `est`: `TheoBR`'s bias ratio for `TheoBR` and `TheoH`'s
    /// Theo points, 1 for the others.
    fn ratio_of(&self, est: Estimator) -> f64 {
        match est {
            Estimator::TheoBr | Estimator::TheoH => self.ratio,
            _ => 1.0,
        }
    }

    /// `(variance in (sample rate)^2, terms, pre-averaging)` of `est` at `m`.
    fn variance(&self, ph: &Phase, est: Estimator, m: usize) -> (f64, usize, usize) {
        match (est.family(), &self.x) {
            (Family::Total, Some(x)) => total_variance(est, x, m),
            (Family::Theo, Some(x)) => {
                let (v, terms, b) = theo::theo1(x, m);
                (self.ratio_of(est) * v, terms, b)
            }
            _ => {
                let (v, terms) = est.variance(ph, m);
                (v, terms, 1)
            }
        }
    }
}

/// Most values the noise identification looks at: the first `ID_MAX_VALUES` averages (a
/// contiguous stretch, so the averaging factor is unchanged). The lag-1 autocorrelation of
/// 2^18 values is known to about 0.002, far finer than the 0.25 steps that separate noise
/// types, and a 3-hour run at 250 Hz would otherwise spend most of its analysis here.
pub(crate) const ID_MAX_VALUES: usize = 1 << 18;

/// Lag-1 ACF noise type at averaging factor `m`, clamped to what the estimator converges
/// for (alpha + 2d > 1, alpha <= 2).
pub(crate) fn noise_at(ph: &Phase, m: usize, is_phase: bool, est: Estimator) -> Option<i32> {
    let d = est.difference_order();
    let count = (ph.intervals() / m).min(ID_MAX_VALUES);
    let x: Vec<f64> = if is_phase {
        (0..=count).map(|j| ph.at(j * m)).collect()
    } else {
        (0..count)
            .map(|j| ph.at((j + 1) * m) - ph.at(j * m))
            .collect()
    };
    let id = identify(&x, is_phase, d)?;
    Some(id.alpha.clamp(2 - 2 * d as i32, 2))
}

/// Points whose noise could not be identified take the type of the nearest point that had
/// one, or white FM (alpha = 0) when none had.
fn carry_noise_types(points: &mut [AllanPoint], est: Estimator) {
    let order: Vec<usize> = {
        let mut idx: Vec<usize> = (0..points.len()).collect();
        idx.sort_by_key(|&i| points[i].m);
        idx
    };
    let fallback = 0.max(2 - 2 * est.difference_order() as i32);
    let mut last = order
        .iter()
        .find(|&&i| points[i].alpha_identified)
        .and_then(|&i| points[i].alpha);
    for &i in &order {
        if points[i].alpha_identified {
            last = points[i].alpha;
        } else {
            points[i].alpha = Some(last.unwrap_or(fallback));
        }
    }
}
