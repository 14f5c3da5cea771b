//! What the steps did to one run of one channel, for the JSON, the CSV's `#` lines, the
//! reports and the window's data panel.

use super::spec::{Detrend, GapMode};

/// What the outlier step found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutlierLog {
    /// Samples found to be outliers (all of them, not only the listed ones).
    pub count: usize,
    /// The samples the step tested (those kept by the trim): the denominator of
    /// [`OutlierLog::fraction`].
    pub tested: usize,
    /// The first [`OutlierLog::LISTED`] outliers, as sample indices of the run as read
    /// (0-based, before trimming): what the JSON and the text list.
    pub positions: Vec<usize>,
    /// Every outlier, as sample indices of the run as read (0-based, before trimming), in
    /// increasing order, not capped (`count` of them): what the window marks.
    pub all_positions: Vec<usize>,
    /// Where the run was split at them (each left out): the segments analysed together
    /// then, a gap's boundaries included; `None` where they were replaced.
    pub segments: Option<usize>,
}

impl OutlierLog {
    /// How many outlier positions [`OutlierLog::positions`] holds at most.
    pub const LISTED: usize = 100;

    /// The share of the tested samples above which the step is taken to have met
    /// contamination, not outliers: 1 %. Outliers in Hampel's sense are rare isolated
    /// samples; a run where more than one sample in a hundred is replaced (by the window's
    /// median, which holds no noise) has had its noise taken out with them: a real gyro
    /// with 5.4 % replaced read an N 30 % low.
    pub const CONTAMINATION_FRACTION: f64 = 0.01;

    /// `count / tested`, the share of the tested samples found to be outliers (0 when none
    /// were tested).
    pub fn fraction(&self) -> f64 {
        if self.tested == 0 {
            0.0
        } else {
            self.count as f64 / self.tested as f64
        }
    }

    /// Whether more than [`Self::CONTAMINATION_FRACTION`] of the samples were outliers.
    pub fn is_contamination(&self) -> bool {
        self.fraction() > Self::CONTAMINATION_FRACTION
    }

    /// The contamination, where [`Self::is_contamination`]: what the CLI and the window
    /// warn of (its `Display` is the warning's text).
    pub fn contamination(&self) -> Option<Contamination> {
        self.is_contamination().then(|| Contamination {
            count: self.count,
            tested: self.tested,
            split: self.segments.is_some(),
        })
    }

    /// The warning's text, where [`Self::is_contamination`].
    pub fn warning(&self) -> Option<String> {
        self.contamination().map(|c| c.to_string())
    }
}

/// More than [`OutlierLog::CONTAMINATION_FRACTION`] of a run's samples found to be
/// outliers ([`OutlierLog::contamination`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Contamination {
    /// Samples found to be outliers.
    pub count: usize,
    /// Samples tested.
    pub tested: usize,
    /// Whether the run was split at them (left out) rather than they were replaced.
    pub split: bool,
}

impl Contamination {
    /// `count / tested`.
    pub fn fraction(&self) -> f64 {
        self.count as f64 / self.tested.max(1) as f64
    }
}

impl std::fmt::Display for Contamination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} of {} samples ({:.1} %) {} as outliers, above {} %: this is contamination, \
             not outliers, and the noise read from the run is not the sensor's (look at the \
             raw run, or raise the outlier factor)",
            self.count,
            self.tested,
            100.0 * self.fraction(),
            if self.split { "left out" } else { "replaced" },
            100.0 * OutlierLog::CONTAMINATION_FRACTION
        )
    }
}

/// What the drift step removed: `c[0] + c[1] t + c[2] t^2`, t in s from the first sample
/// kept, in the rate's unit (per s, per s^2).
#[derive(Debug, Clone, PartialEq)]
pub struct DetrendLog {
    /// The polynomial fitted.
    pub kind: Detrend,
    /// `c[k]`, the coefficient of `t^k` (k = 0 to the degree), t in s from the first sample
    /// kept, in the rate's unit per s^k.
    pub coefficients: Vec<f64>,
}

/// What the average step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AverageLog {
    /// Samples per group: each output sample is the mean of `factor` consecutive input
    /// samples, the interval multiplied by `factor`.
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
    /// Samples left to analyse after every step.
    pub samples_out: usize,
    /// Duration trimmed from the start (s, the samples cut times the interval read); `None`
    /// when not asked for.
    pub trim_start_s: Option<f64>,
    /// Duration trimmed from the end (s); `None` when not asked for.
    pub trim_end_s: Option<f64>,
    /// The outlier step's findings, when it ran.
    pub outliers: Option<OutlierLog>,
    /// The drift removed, when the step ran.
    pub detrend: Option<DetrendLog>,
    /// The averaging, when the step ran.
    pub average: Option<AverageLog>,
    /// The gap step's findings, when it ran.
    pub gaps: Option<GapLog>,
    /// The temperature column's survey (and compensation), whenever the run has one.
    pub temperature: Option<TemperatureLog>,
}

impl PreprocessLog {
    /// Whether the samples analysed differ from those read (a step was applied, not only
    /// a temperature column surveyed).
    pub fn changes_samples(&self) -> bool {
        self.trim_start_s.is_some()
            || self.trim_end_s.is_some()
            || self.outliers.is_some()
            || self.detrend.is_some()
            || self.average.is_some()
            || self.gaps.is_some()
            || self.temperature.as_ref().is_some_and(|t| t.compensated)
    }
}

/// What the gap step found and did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GapLog {
    /// Whether the gaps were filled or the run split at them.
    pub mode: GapMode,
    /// Gaps in the part of the run kept.
    pub count: usize,
    /// Samples the gaps lack (at the run's interval).
    pub missing: usize,
    /// Samples made up by interpolation (fill; 0 for split).
    pub filled: usize,
    /// Segments analysed together (split; 1 for fill).
    pub segments: usize,
    /// Rate samples left out because their difference of a cumulative angle spans a gap
    /// (split of angle data).
    pub dropped: usize,
}

/// The temperature column beside the rate, and what was done with it.
#[derive(Debug, Clone, PartialEq)]
pub struct TemperatureLog {
    /// The column's name (its unit is the file's, degC for the usual names).
    pub column: String,
    /// The mean temperature T0, and its extremes, over the samples kept.
    pub mean: f64,
    /// Lowest temperature over the samples kept (the column's unit).
    pub min: f64,
    /// Highest temperature over the samples kept (the column's unit).
    pub max: f64,
    /// Pearson's correlation of the rate with the temperature (`None` when it is constant).
    pub correlation: Option<f64>,
    /// The least-squares slope k of the rate on the temperature (rate unit per T unit;
    /// `None` when it is constant).
    pub slope: Option<f64>,
    /// Whether `rate - k (T - T0)` was analysed (a linear compensation).
    pub compensated: bool,
    /// Whether k was fitted together with the drift (then the slope is that joint fit's).
    pub joint: bool,
}
