//! Preprocessing of a run's rate before its variance is computed: the steps an expert
//! applies to a real static recording (a warm-up to cut, spikes, a drift with the room's
//! temperature, a rate that is oversampled), each optional, explicit, applied in a fixed
//! order and logged, on a copy of the samples (the input file is never touched).
//!
//! Order (as Stable32's Part, Remove Outliers, Remove Drift, Average):
//!
//! 1. **Trim** the start and/or the end, by time or by samples.
//! 2. **Outliers**: a median-absolute-deviation test in windows of `window` samples side by
//!    side: a sample is an outlier when `|x - median| > factor * 1.4826 * MAD` (1.4826 MAD
//!    estimates the standard deviation of normal noise; Hampel's identifier, as in
//!    Pearson, "Outliers in process modeling and identification", IEEE TCST 10 (2002));
//!    each is replaced by its window's median.
//! 3. **Drift**: the least-squares line or parabola of the rate against time is removed;
//!    its coefficients are reported. A removed linear drift is what the R term (rate ramp)
//!    would have shown: a fit of R after it reads only what is left.
//! 4. **Average**: consecutive groups of `factor` samples become their mean; the sample
//!    interval becomes `factor * dt` (a last partial group is dropped and counted).
//!
//! Every step works on the rate (physical unit/s, as [`crate::Series::rate`] gives it),
//! which is then analysed as [`crate::SampleKind::Rate`]: the Allan variance of the
//! increments or the cumulative angle it came from is the same curve.

mod steps;
#[cfg(test)]
mod tests;

use std::str::FromStr;

pub use steps::{average, detrend, outliers, trim};

/// How much of a run to cut at one end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Span {
    /// A duration (s).
    Seconds(f64),
    /// A number of samples.
    Samples(usize),
}

impl Span {
    /// The number of samples at interval `dt_s` (a duration rounds to the nearest sample).
    pub fn samples(self, dt_s: f64) -> usize {
        match self {
            Self::Seconds(s) => (s / dt_s).round() as usize,
            Self::Samples(n) => n,
        }
    }
}

impl FromStr for Span {
    type Err = PreprocessError;

    /// `600s`, `10min`, `1.5h` or `5000samples` (a bare number has no unit and is refused:
    /// seconds and samples are both plausible).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let t = s.trim();
        let bad = || PreprocessError::Span(s.to_owned());
        let split = t
            .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E'))
            .ok_or_else(bad)?;
        let (number, unit) = t.split_at(split);
        let unit = unit.trim();
        if unit == "samples" || unit == "sample" {
            return number
                .parse::<usize>()
                .map(Self::Samples)
                .map_err(|_| bad());
        }
        let seconds_per = match unit {
            "s" | "sec" => 1.0,
            "min" => 60.0,
            "h" => 3600.0,
            _ => return Err(bad()),
        };
        let v: f64 = number.parse().map_err(|_| bad())?;
        if !(v.is_finite() && v >= 0.0) {
            return Err(bad());
        }
        Ok(Self::Seconds(v * seconds_per))
    }
}

/// The outlier test's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outliers {
    /// How many robust standard deviations (1.4826 MAD) from the median make an outlier.
    pub factor: f64,
    /// Samples per window (the median and MAD are of each window).
    pub window: usize,
}

impl Outliers {
    /// The default window: 1000 samples (a few seconds at IMU rates).
    pub const WINDOW: usize = 1000;

    /// Checked settings: `factor > 0`, `window >= 3`.
    pub fn new(factor: f64, window: usize) -> Result<Self, PreprocessError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(PreprocessError::Factor(factor));
        }
        if window < 3 {
            return Err(PreprocessError::Window(window));
        }
        Ok(Self { factor, window })
    }
}

impl FromStr for Outliers {
    type Err = PreprocessError;

    /// `mad:FACTOR` or `mad:FACTOR:WINDOW` (samples), e.g. `mad:6` or `mad:6:2000`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || PreprocessError::OutlierSpec(s.to_owned());
        let mut parts = s.trim().split(':');
        if parts.next() != Some("mad") {
            return Err(bad());
        }
        let factor: f64 = parts.next().ok_or_else(bad)?.parse().map_err(|_| bad())?;
        let window = match parts.next() {
            Some(w) => w.parse().map_err(|_| bad())?,
            None => Self::WINDOW,
        };
        if parts.next().is_some() {
            return Err(bad());
        }
        Self::new(factor, window)
    }
}

/// The polynomial of time a drift removal fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Detrend {
    Linear,
    Quadratic,
}

impl FromStr for Detrend {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "linear" => Ok(Self::Linear),
            "quadratic" => Ok(Self::Quadratic),
            _ => Err(format!("'{s}' is not a drift: give linear or quadratic")),
        }
    }
}

impl std::fmt::Display for Detrend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Linear => "linear",
            Self::Quadratic => "quadratic",
        })
    }
}

impl Detrend {
    /// The polynomial's degree.
    pub fn degree(self) -> usize {
        match self {
            Self::Linear => 1,
            Self::Quadratic => 2,
        }
    }
}

/// The steps asked for (none: the run as it was read).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Preprocess {
    pub trim_start: Option<Span>,
    pub trim_end: Option<Span>,
    pub outliers: Option<Outliers>,
    pub detrend: Option<Detrend>,
    /// Averaging factor (>= 1; 1 changes nothing).
    pub average: Option<usize>,
}

impl Preprocess {
    /// Whether any step is asked for.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }
}

/// What the outlier step found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutlierLog {
    pub count: usize,
    /// The first [`OutlierLog::LISTED`] outliers, as sample indices of the run as read
    /// (0-based, before trimming).
    pub positions: Vec<usize>,
}

impl OutlierLog {
    pub const LISTED: usize = 100;
}

/// What the drift step removed: `c[0] + c[1] t + c[2] t^2`, t in s from the first sample
/// kept, in the rate's unit (per s, per s^2).
#[derive(Debug, Clone, PartialEq)]
pub struct DetrendLog {
    pub kind: Detrend,
    pub coefficients: Vec<f64>,
}

/// What the average step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AverageLog {
    pub factor: usize,
    /// The new sample interval (s).
    pub dt_s: f64,
    /// Samples at the end that made no whole group and were dropped.
    pub dropped: usize,
}

/// The log of what was done to one run of one channel: only the steps applied.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PreprocessLog {
    /// Samples read, and samples analysed.
    pub samples_in: usize,
    pub samples_out: usize,
    pub trim_start_s: Option<f64>,
    pub trim_end_s: Option<f64>,
    pub outliers: Option<OutlierLog>,
    pub detrend: Option<DetrendLog>,
    pub average: Option<AverageLog>,
}

/// Why preprocessing cannot go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PreprocessError {
    #[error(
        "'{0}' is not a length: give a time (600s, 10min, 1.5h) or a sample count (5000samples)"
    )]
    Span(String),
    #[error("trimming {trimmed} of {samples} samples leaves fewer than 2")]
    TrimTooLong { trimmed: usize, samples: usize },
    #[error("'{0}' is not an outlier test: give mad:FACTOR or mad:FACTOR:WINDOW (e.g. mad:6)")]
    OutlierSpec(String),
    #[error("the outlier factor {0} must be a number > 0")]
    Factor(f64),
    #[error("the outlier window of {0} samples must hold at least 3")]
    Window(usize),
    #[error("the averaging factor must be at least 1")]
    AverageZero,
    #[error("averaging by {factor} leaves {groups} samples of {samples}: at least 2 are needed")]
    AverageTooLong {
        factor: usize,
        samples: usize,
        groups: usize,
    },
    #[error("{kind} drift removal needs at least {needed} samples, the run has {samples}")]
    DetrendTooShort {
        kind: Detrend,
        needed: usize,
        samples: usize,
    },
}

/// Applies the steps of `p` in order to `rate` (physical unit/s) at interval `dt_s`: the
/// rate to analyse (as [`crate::SampleKind::Rate`]), its sample interval, and the log.
pub fn preprocess(
    rate: Vec<f64>,
    dt_s: f64,
    p: &Preprocess,
) -> Result<(Vec<f64>, f64, PreprocessLog), PreprocessError> {
    let mut log = PreprocessLog {
        samples_in: rate.len(),
        ..PreprocessLog::default()
    };
    let start = p.trim_start.map_or(0, |s| s.samples(dt_s));
    let end = p.trim_end.map_or(0, |s| s.samples(dt_s));
    let mut rate = trim(rate, start, end)?;
    if p.trim_start.is_some() {
        log.trim_start_s = Some(start as f64 * dt_s);
    }
    if p.trim_end.is_some() {
        log.trim_end_s = Some(end as f64 * dt_s);
    }
    if let Some(o) = p.outliers {
        let found = outliers(&mut rate, o);
        log.outliers = Some(OutlierLog {
            count: found.len(),
            positions: found
                .iter()
                .take(OutlierLog::LISTED)
                .map(|i| i + start)
                .collect(),
        });
    }
    if let Some(kind) = p.detrend {
        let coefficients = detrend(&mut rate, dt_s, kind)?;
        log.detrend = Some(DetrendLog { kind, coefficients });
    }
    let mut dt = dt_s;
    if let Some(factor) = p.average {
        let before = rate.len();
        rate = average(&rate, factor)?;
        dt = dt_s * factor as f64;
        log.average = Some(AverageLog {
            factor,
            dt_s: dt,
            dropped: before - rate.len() * factor,
        });
    }
    log.samples_out = rate.len();
    Ok((rate, dt, log))
}
