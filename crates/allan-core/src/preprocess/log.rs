//! What the steps did to one run of one channel, for the JSON, the CSV's `#` lines, the
//! reports and the window's data panel.

use super::spec::{Detrend, GapMode};

/// What the outlier step found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutlierLog {
    pub count: usize,
    /// The first [`OutlierLog::LISTED`] outliers, as sample indices of the run as read
    /// (0-based, before trimming).
    pub positions: Vec<usize>,
    /// Where the run was split at them (each left out): the segments analysed together
    /// then, a gap's boundaries included; `None` where they were replaced.
    pub segments: Option<usize>,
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
    pub gaps: Option<GapLog>,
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
    pub min: f64,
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
