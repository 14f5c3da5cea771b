//! Is a run stationary? The dynamic Allan deviation (the deviation over a window sliding
//! along the run, as a time x tau map: a warm-up or a change of regime shows as windows
//! that differ from the rest) and a check of the run's two halves against each other.
//!
//! The sliding-window form follows L. Galleani, P. Tavella, "The dynamic Allan variance",
//! IEEE Trans. UFFC 56(3), 450-464 (2009); each window is analysed as a run of its own.

use crate::analysis::{AllanVariance, AnalysisError, AnalysisOptions, analyze_samples};
use crate::preprocess::Segments;
use crate::segments::analyze_segments;
use crate::series::SampleKind;

/// One window of the map: where it starts and its curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Window {
    /// Start of the window from the start of the run (s).
    pub start_s: f64,
    /// The window's variance curve (its samples analysed as a rate, scale 1).
    pub curve: AllanVariance,
}

/// Why a map or a check cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicError {
    /// The window is longer than the run.
    #[error("a window of {window} samples does not fit in a run of {samples}")]
    WindowTooLong {
        /// Samples per window.
        window: usize,
        /// Samples in the run.
        samples: usize,
    },
    /// A window of fewer than 2 samples or a step of 0 (window, step).
    #[error("the window ({0} samples) and its step ({1}) must hold at least 2 and 1 samples")]
    Empty(usize, usize),
    /// A window's or a half's analysis failed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

/// The default window and step for a run of `samples`: an eighth of the run, moved by a
/// quarter of that (29 windows, each overlapping the next by three quarters).
pub fn default_window(samples: usize) -> (usize, usize) {
    let window = (samples / 8).max(2);
    (window, (window / 4).max(1))
}

/// The dynamic Allan variance of `rate` (unit/s at `dt_s`): the curve of each window of
/// `window` samples starting every `step` samples, in order; every window has the same
/// taus. Windows are analysed in parallel.
pub fn dynamic(
    rate: &[f64],
    dt_s: f64,
    window: usize,
    step: usize,
    options: &AnalysisOptions,
) -> Result<Vec<Window>, DynamicError> {
    if window < 2 || step == 0 {
        return Err(DynamicError::Empty(window, step));
    }
    if window > rate.len() {
        return Err(DynamicError::WindowTooLong {
            window,
            samples: rate.len(),
        });
    }
    let starts: Vec<usize> = (0..=rate.len() - window).step_by(step).collect();
    crate::util::par_map(&starts, |&s| {
        let slice = rate[s..s + window].to_vec();
        analyze_samples(slice, dt_s, SampleKind::Rate, 1.0, options).map(|curve| Window {
            start_s: s as f64 * dt_s,
            curve,
        })
    })
    .into_iter()
    .map(|w| w.map_err(DynamicError::from))
    .collect()
}

/// Where the run's two halves disagree at one tau.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalvesPoint {
    /// Averaging time (s), common to both halves.
    pub tau_s: f64,
    /// sigma^2 of the first half over that of the second.
    pub ratio: f64,
    /// `ln ratio` in standard errors: `ln ratio / sqrt(2/EDF_1 + 2/EDF_2)` (the variance of
    /// ln sigma^2 is 2 / EDF for a chi-squared estimate).
    pub z: f64,
}

/// The two halves of a run compared point by point.
#[derive(Debug, Clone, PartialEq)]
pub struct Halves {
    /// Every tau both halves have, with an EDF.
    pub points: Vec<HalvesPoint>,
    /// The |z| above which a point counts as different.
    pub limit: f64,
}

impl Halves {
    /// The standard errors beyond which the halves differ at a point: 3 (about 4 % of
    /// false alarms over 15 independent points of agreeing halves).
    pub const LIMIT: f64 = 3.0;

    /// The taus where the halves differ beyond [`Halves::LIMIT`].
    pub fn differing(&self) -> impl Iterator<Item = &HalvesPoint> {
        self.points.iter().filter(|p| p.z.abs() > self.limit)
    }

    /// What an engineer should read: whether the halves agree, and if not where and
    /// which half is the noisier.
    pub fn verdict(&self) -> String {
        let d: Vec<&HalvesPoint> = self.differing().collect();
        let (Some(lo), Some(hi)) = (d.first(), d.last()) else {
            return format!(
                "the two halves agree at every tau (within {} standard errors)",
                self.limit
            );
        };
        let first_noisier = d.iter().filter(|p| p.ratio > 1.0).count() * 2 > d.len();
        let span = if d.len() == 1 {
            format!("tau = {} s", three_digits(lo.tau_s))
        } else {
            format!("{} to {} s", three_digits(lo.tau_s), three_digits(hi.tau_s))
        };
        format!(
            "the two halves differ at {} of {} taus, {span} ({} half noisier): {}",
            d.len(),
            self.points.len(),
            if first_noisier {
                "the first"
            } else {
                "the second"
            },
            if first_noisier {
                "a warm-up? trim the start"
            } else {
                "a change late in the run?"
            }
        )
    }
}

/// The first and second halves of `rate` (unit/s at `dt_s`) analysed apart and compared
/// at every tau they share.
pub fn halves(rate: &[f64], dt_s: f64, options: &AnalysisOptions) -> Result<Halves, DynamicError> {
    halves_of_segments(rate, &Segments::whole(), dt_s, options)
}

/// As [`halves`], for a rate split into `segments` (at gaps or outliers): each half keeps
/// the boundaries that fall in it and is analysed gap-resistant
/// ([`crate::segments::analyze_segments`]).
pub fn halves_of_segments(
    rate: &[f64],
    segments: &Segments,
    dt_s: f64,
    options: &AnalysisOptions,
) -> Result<Halves, DynamicError> {
    let half = rate.len() / 2;
    let opts = AnalysisOptions {
        confidence: options.confidence.or(Some(crate::confidence::ONE_SIGMA)),
        ..options.clone()
    };
    let (a, b) = crate::util::par_join(
        || analyze_segments(rate[..half].to_vec(), &segments.slice(0, half), dt_s, &opts),
        || {
            let second = segments.slice(half, 2 * half);
            analyze_segments(rate[half..2 * half].to_vec(), &second, dt_s, &opts)
        },
    );
    let (a, b) = (a?, b?);
    let points = a
        .points
        .iter()
        .filter_map(|p| {
            let q = b.points.iter().find(|q| q.m == p.m)?;
            let (ea, eb) = (p.edf?, q.edf?);
            let ratio = p.avar / q.avar;
            (ratio.is_finite() && ratio > 0.0).then(|| HalvesPoint {
                tau_s: p.tau_s,
                ratio,
                z: ratio.ln() / (2.0 / ea + 2.0 / eb).sqrt(),
            })
        })
        .collect();
    Ok(Halves {
        points,
        limit: Halves::LIMIT,
    })
}

/// `x` to three significant digits, in plain notation (a tau in a sentence).
fn three_digits(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    // The decade of x as rounded (0.0099999 is 0.0100, not 0.01000).
    let rounded: f64 = format!("{x:.2e}").parse().unwrap_or(x);
    let decimals = (2 - rounded.abs().log10().floor() as i32).max(0) as usize;
    format!("{rounded:.decimals$}")
}
