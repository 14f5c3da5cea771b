//! One call from a series to its variance curve: the estimator on a tau grid, each point
//! with its term count, eq. (1) error, identified noise type, EDF and confidence interval.

use crate::confidence::{ONE_SIGMA, chi2_interval, relative_error};
use crate::edf::estimator_edf;
use crate::estimator::Estimator;
use crate::grid::{GridError, TauGrid};
use crate::noise_id::identify;
use crate::phase::{Phase, into_phase, phase};
use crate::series::{SampleKind, Series, SeriesError};

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisOptions {
    pub estimator: Estimator,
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
    #[error(transparent)]
    Series(#[from] SeriesError),
    #[error(transparent)]
    Grid(#[from] GridError),
    #[error("the confidence level {0} must lie strictly between 0 and 1")]
    Level(f64),
}

/// One point of the variance curve.
#[derive(Debug, Clone, PartialEq)]
pub struct AllanPoint {
    /// Averaging factor (samples per interval).
    pub m: usize,
    pub tau_s: f64,
    /// The variance of the rate, (physical unit/s)^2.
    pub avar: f64,
    /// Number of terms in the estimator's sum.
    pub terms: usize,
    /// Relative standard error, METHOD.md eq. (1).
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
    pub estimator: Estimator,
    pub dt_s: f64,
    /// Number of intervals `L`.
    pub intervals: usize,
    pub kind: SampleKind,
    pub confidence: Option<f64>,
    pub points: Vec<AllanPoint>,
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
    from_phase(into_phase(series)?, kind, dt_s, options)
}

/// The variance curve of `series`.
pub fn analyze(series: &Series, options: &AnalysisOptions) -> Result<AllanVariance, AnalysisError> {
    check_level(options)?;
    from_phase(phase(series)?, series.kind(), series.dt_s(), options)
}

fn check_level(options: &AnalysisOptions) -> Result<(), AnalysisError> {
    match options.confidence {
        Some(level) if !(level > 0.0 && level < 1.0) => Err(AnalysisError::Level(level)),
        _ => Ok(()),
    }
}

/// The variance curve from the cumulative output of a series of `kind` and interval `dt_s`.
fn from_phase(
    ph: Phase,
    kind: SampleKind,
    dt_s: f64,
    options: &AnalysisOptions,
) -> Result<AllanVariance, AnalysisError> {
    let intervals = ph.intervals();
    let est = options.estimator;
    let factors = options.grid.factors(est.max_m(intervals), intervals)?;
    let is_phase = kind == SampleKind::Angle;

    let mut points: Vec<AllanPoint> = crate::util::par_map(&factors, |&m| {
        let (avar, terms) = est.variance(&ph, m);
        let id = options
            .confidence
            .and_then(|_| noise_at(&ph, m, is_phase, est));
        AllanPoint {
            m,
            tau_s: m as f64 * dt_s,
            avar,
            terms,
            rel_error: relative_error(intervals, m),
            alpha: id,
            alpha_identified: id.is_some(),
            edf: None,
            ci: None,
        }
    });

    if let Some(level) = options.confidence {
        carry_noise_types(&mut points, est);
        for pt in &mut points {
            pt.edf = pt
                .alpha
                .and_then(|alpha| estimator_edf(est, alpha, pt.m, intervals));
            pt.ci = pt.edf.and_then(|edf| chi2_interval(pt.avar, edf, level));
        }
    }
    Ok(AllanVariance {
        estimator: est,
        dt_s,
        intervals,
        kind,
        confidence: options.confidence,
        points,
    })
}

/// Most values the noise identification looks at: the first `ID_MAX_VALUES` averages (a
/// contiguous stretch, so the averaging factor is unchanged). The lag-1 autocorrelation of
/// 2^18 values is known to about 0.002, far finer than the 0.25 steps that separate noise
/// types, and a 3-hour run at 250 Hz would otherwise spend most of its analysis here.
const ID_MAX_VALUES: usize = 1 << 18;

/// Lag-1 ACF noise type at averaging factor `m`, clamped to what the estimator converges
/// for (alpha + 2d > 1, alpha <= 2).
fn noise_at(ph: &Phase, m: usize, is_phase: bool, est: Estimator) -> Option<i32> {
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
