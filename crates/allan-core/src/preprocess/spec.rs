//! What the steps are asked to do: lengths, the outlier test, the drift, gaps and the
//! temperature compensation, each read from and written as the text the CLI and the unit
//! file use (`10min`, `mad:6`, `linear`, `split`). One concern, the steps' specs: over 400
//! lines with the documentation of every field the `missing_docs` lint asks for.

use std::fmt;
use std::str::FromStr;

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
        // (checked in seconds: `1e308h` is a finite number of hours, not of seconds)
        let seconds = v * seconds_per;
        if !(v.is_finite() && v >= 0.0 && seconds.is_finite()) {
            return Err(bad());
        }
        Ok(Self::Seconds(seconds))
    }
}

/// The outlier test's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outliers {
    /// How many robust standard deviations (1.4826 MAD) from the median make an outlier.
    pub factor: f64,
    /// Samples per window (the median and MAD are of each window).
    pub window: usize,
    /// Whether the run is split at each outlier (the sample left out, no difference
    /// across it) instead of the outlier being replaced by its window's median.
    pub split: bool,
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
        Ok(Self {
            factor,
            window,
            split: false,
        })
    }

    /// The same test, the run split at each outlier instead.
    pub fn splitting(self) -> Self {
        Self {
            split: true,
            ..self
        }
    }
}

impl FromStr for Outliers {
    type Err = PreprocessError;

    /// `mad:FACTOR`, `mad:FACTOR:WINDOW` (samples), each optionally ending in `:split`
    /// (the run split at each outlier), e.g. `mad:6`, `mad:6:2000`, `mad:6:split`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || PreprocessError::OutlierSpec(s.to_owned());
        let mut parts: Vec<&str> = s.trim().split(':').collect();
        let split = parts.last() == Some(&"split");
        if split {
            parts.pop();
        }
        let (factor, window) = match parts[..] {
            ["mad", f] => (f, None),
            ["mad", f, w] => (f, Some(w)),
            _ => return Err(bad()),
        };
        let factor: f64 = factor.parse().map_err(|_| bad())?;
        let window = match window {
            Some(w) => w.parse().map_err(|_| bad())?,
            None => Self::WINDOW,
        };
        let o = Self::new(factor, window)?;
        Ok(if split { o.splitting() } else { o })
    }
}

/// The polynomial of time a drift removal fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Detrend {
    /// A straight line, `c0 + c1 t` (degree 1).
    Linear,
    /// A parabola, `c0 + c1 t + c2 t^2` (degree 2).
    Quadratic,
}

impl FromStr for Detrend {
    type Err = crate::ParseError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "linear" => Ok(Self::Linear),
            "quadratic" => Ok(Self::Quadratic),
            _ => Err(crate::ParseError::new(
                crate::Parsed::Drift,
                s,
                format!("'{s}' is not a drift: give linear or quadratic"),
            )),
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

impl fmt::Display for Span {
    /// As it is read back: `600s`, `5000samples`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Seconds(s) => write!(f, "{s}s"),
            Self::Samples(n) => write!(f, "{n}samples"),
        }
    }
}

impl fmt::Display for Outliers {
    /// As it is read back: `mad:6:1000`, `mad:6:1000:split`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "mad:{}:{}", self.factor, self.window)?;
        if self.split {
            f.write_str(":split")?;
        }
        Ok(())
    }
}

/// What to do where the time column has a gap.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GapMode {
    /// Analyse the run's segments together: no difference spans a gap (the variance's
    /// sums and counts of every segment pooled).
    Split,
    /// Fill each gap by linear interpolation (the count of samples made up is stated).
    Fill,
}

impl FromStr for GapMode {
    type Err = crate::ParseError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "split" => Ok(Self::Split),
            "fill" => Ok(Self::Fill),
            _ => Err(crate::ParseError::new(
                crate::Parsed::GapMode,
                s,
                format!("'{s}' is not a way to treat gaps: give split or fill"),
            )),
        }
    }
}

impl fmt::Display for GapMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Split => "split",
            Self::Fill => "fill",
        })
    }
}

/// A temperature compensation of the rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TempComp {
    /// `rate - k (T - T0)`, k the least-squares slope of the rate on T, T0 the mean T.
    Linear,
}

impl FromStr for TempComp {
    type Err = crate::ParseError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim() {
            "linear" => Ok(Self::Linear),
            _ => Err(crate::ParseError::new(
                crate::Parsed::TemperatureModel,
                s,
                format!("'{s}' is not a temperature compensation: give linear"),
            )),
        }
    }
}

impl fmt::Display for TempComp {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("linear")
    }
}

/// One of the steps, by name (what a window takes out of a unit file's steps).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Step {
    /// [`Preprocess::trim_start`].
    TrimStart,
    /// [`Preprocess::trim_end`].
    TrimEnd,
    /// [`Preprocess::outliers`].
    Outliers,
    /// [`Preprocess::detrend`].
    Detrend,
    /// [`Preprocess::average`].
    Average,
    /// [`Preprocess::gaps`].
    Gaps,
    /// [`Preprocess::temp_comp`].
    TempComp,
}

impl Step {
    /// Every step, in the order of [`Preprocess`]'s fields (not the order they apply in).
    pub const ALL: [Self; 7] = [
        Self::TrimStart,
        Self::TrimEnd,
        Self::Outliers,
        Self::Detrend,
        Self::Average,
        Self::Gaps,
        Self::TempComp,
    ];
}

/// The steps asked for (none: the run as it was read).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Preprocess {
    /// Cut from the start of the run, before any other step; `None` keeps it.
    pub trim_start: Option<Span>,
    /// Cut from the end of the run, before any other step; `None` keeps it.
    pub trim_end: Option<Span>,
    /// The windowed median/MAD outlier test; `None` tests nothing.
    pub outliers: Option<Outliers>,
    /// Least-squares polynomial of time subtracted from the rate (one polynomial of the whole
    /// run's time when split at gaps; fitted jointly with the temperature slope when both are
    /// asked for); `None` removes none.
    pub detrend: Option<Detrend>,
    /// Averaging factor (>= 1; 1 changes nothing).
    pub average: Option<usize>,
    /// What to do at gaps in the time column; `None` analyses the samples as if contiguous.
    pub gaps: Option<GapMode>,
    /// Temperature compensation of the rate; needs a temperature column. `None` compensates
    /// nothing (the temperature is still surveyed when there is a column).
    pub temp_comp: Option<TempComp>,
}

impl Preprocess {
    /// Whether any step is asked for.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// These steps with `step` as `from` has it (or has it not).
    pub fn with_step(&self, step: Step, from: &Self) -> Self {
        let mut p = self.clone();
        match step {
            Step::TrimStart => p.trim_start = from.trim_start,
            Step::TrimEnd => p.trim_end = from.trim_end,
            Step::Outliers => p.outliers = from.outliers,
            Step::Detrend => p.detrend = from.detrend,
            Step::Average => p.average = from.average,
            Step::Gaps => p.gaps = from.gaps,
            Step::TempComp => p.temp_comp = from.temp_comp,
        }
        p
    }

    /// These steps without `step`.
    pub fn without(&self, step: Step) -> Self {
        self.with_step(step, &Self::default())
    }

    /// Only `step`, as these steps have it.
    pub fn only(&self, step: Step) -> Self {
        Self::default().with_step(step, self)
    }

    /// Whether `step` is asked for.
    pub fn has(&self, step: Step) -> bool {
        *self != self.without(step)
    }

    /// These steps, each replaced by `over`'s where it asks for one (a run's own steps
    /// over its unit's).
    pub fn overridden_by(&self, over: &Self) -> Self {
        Self {
            trim_start: over.trim_start.or(self.trim_start),
            trim_end: over.trim_end.or(self.trim_end),
            outliers: over.outliers.or(self.outliers),
            detrend: over.detrend.or(self.detrend),
            average: over.average.or(self.average),
            gaps: over.gaps.or(self.gaps),
            temp_comp: over.temp_comp.or(self.temp_comp),
        }
    }
}

/// Why preprocessing cannot go on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PreprocessError {
    /// A step's text did not parse (drift, gap mode, temperature model).
    #[error(transparent)]
    Parse(#[from] crate::ParseError),
    /// A length that is not `NUMBER` followed by `s`, `sec`, `min`, `h` or `samples`; holds
    /// the text.
    #[error(
        "'{0}' is not a length: give a time (600s, 10min, 1.5h) or a sample count (5000samples)"
    )]
    Span(String),
    /// The two trims together leave fewer than 2 samples.
    #[error("trimming {trimmed} of {samples} samples leaves fewer than 2")]
    TrimTooLong {
        /// Samples the two trims cut together.
        trimmed: usize,
        /// Samples in the run before trimming.
        samples: usize,
    },
    /// An outlier test that is not `mad:FACTOR[:WINDOW][:split]`; holds the text.
    #[error(
        "'{0}' is not an outlier test: give mad:FACTOR or mad:FACTOR:WINDOW, optionally ending in :split (e.g. mad:6, mad:6:split)"
    )]
    OutlierSpec(String),
    /// An outlier factor that is not finite and > 0.
    #[error("the outlier factor {0} must be a number > 0")]
    Factor(f64),
    /// An outlier window of fewer than 3 samples.
    #[error("the outlier window of {0} samples must hold at least 3")]
    Window(usize),
    /// An averaging factor of 0.
    #[error("the averaging factor must be at least 1")]
    AverageZero,
    /// Averaging leaves fewer than 2 samples.
    #[error("averaging by {factor} leaves {groups} samples of {samples}: at least 2 are needed")]
    AverageTooLong {
        /// The averaging factor.
        factor: usize,
        /// Samples before averaging.
        samples: usize,
        /// Whole groups of `factor` samples (samples after averaging).
        groups: usize,
    },
    /// Too few samples for the drift polynomial (degree + 2, or degree + 3 when fitted with
    /// the temperature slope).
    #[error("{kind} drift removal needs at least {needed} samples, the run has {samples}")]
    DetrendTooShort {
        /// The drift asked for.
        kind: Detrend,
        /// Samples the fit needs.
        needed: usize,
        /// Samples the run has when the drift is fitted (after the trim and gap steps).
        samples: usize,
    },
    /// Temperature compensation asked for, but the file has no temperature column.
    #[error(
        "temperature compensation needs a temperature column (one named temp, temperature, T_degC, ... or chosen)"
    )]
    NoTemperature,
    /// The temperature column does not have one value per rate sample.
    #[error("the temperature column '{column}' has {values} values for {samples} rate samples")]
    TemperatureLength {
        /// The temperature column's name.
        column: String,
        /// Temperature values.
        values: usize,
        /// Rate samples (before trimming).
        samples: usize,
    },
    /// The temperature (column named) is constant, or its slope cannot be fitted.
    #[error("the temperature column '{0}' does not vary: no slope can be fitted")]
    ConstantTemperature(String),
    /// A step that needs a run without gaps (the step's name).
    #[error("{0} needs a run without gaps: give --gaps fill (split analyses the segments apart)")]
    NeedsRegular(&'static str),
}
