//! The preprocessing flags (`--trim-start`, `--trim-end`, `--outliers`, `--detrend`,
//! `--average`, `--gaps`, `--temperature-column`, `--temp-comp`) shared by the subcommands that analyse runs, and the `preprocess` block of
//! their JSON: what was done to each channel ([`allan_core::preprocess`]).

use allan_core::SampleKind;
use allan_core::preprocess::{
    Detrend, GapMode, Outliers, Preprocess, PreprocessLog, Span, TempComp,
};
use clap::Args;

use allan_report::preprocess_text::{DRIFT_NOTE, drift_units, line, plain, temperature_unit};
use serde::Serialize;

#[derive(Debug, Clone, Default, Args)]
pub struct PreprocessArgs {
    /// Drop the start of each run: a time (600s, 10min, 1.5h) or samples (5000samples),
    /// e.g. a thermal warm-up.
    #[arg(long, value_parser = crate::args::parse_from_str::<Span>)]
    pub trim_start: Option<Span>,
    /// Drop the end of each run, as --trim-start.
    #[arg(long, value_parser = crate::args::parse_from_str::<Span>)]
    pub trim_end: Option<Span>,
    /// Replace outliers of the rate by their window's median: mad:FACTOR[:WINDOW], a
    /// sample further than FACTOR x 1.4826 MAD from the median of its window of WINDOW
    /// samples (default 1000), e.g. mad:6; ending in :split (mad:6:split) leaves each out
    /// and splits the run there instead (no difference across it, as at a gap).
    #[arg(long, value_parser = crate::args::parse_from_str::<Outliers>)]
    pub outliers: Option<Outliers>,
    /// Remove the least-squares linear or quadratic drift of the rate (a removed linear
    /// drift is what R would show: R then reads only what is left).
    #[arg(long, value_parser = crate::args::parse_from_str::<Detrend>)]
    pub detrend: Option<Detrend>,
    /// Average groups of N samples (the sample interval becomes N dt).
    #[arg(long)]
    pub average: Option<usize>,
    /// Gaps in the time column: split (the segments' variance sums pooled, no difference
    /// across a gap) or fill (linear interpolation, the count stated). Reads on over gaps.
    #[arg(long, value_parser = crate::args::parse_from_str::<GapMode>)]
    pub gaps: Option<GapMode>,
    /// The temperature column, by name or 1-based number (default: one named temp,
    /// temperature, `T_degC`, ...): its correlation with the rate and the rate's slope on it
    /// are reported.
    #[arg(long)]
    pub temperature_column: Option<String>,
    /// Compensate the rate for temperature: linear, rate - k (T - T0) with k the fitted
    /// slope and T0 the mean temperature (both reported).
    #[arg(long, value_parser = crate::args::parse_from_str::<TempComp>)]
    pub temp_comp: Option<TempComp>,
}

impl PreprocessArgs {
    /// The flags over a unit file's steps: each given flag replaces the unit's and each
    /// run's own; the temperature column named replaces the unit's.
    pub fn apply_to(&self, unit: &mut allan_core::unit::UnitSpec) {
        unit.set_steps_over(&self.steps());
        if self.temperature_column.is_some() {
            unit.text.temperature_column = self.temperature_column.clone();
        }
    }

    pub fn steps(&self) -> Preprocess {
        Preprocess {
            trim_start: self.trim_start,
            trim_end: self.trim_end,
            outliers: self.outliers,
            detrend: self.detrend,
            average: self.average,
            gaps: self.gaps,
            temp_comp: self.temp_comp,
        }
    }
}

/// What preprocessing did to one channel, with what it started from.
#[derive(Debug, Clone)]
pub struct Preprocessed {
    pub log: PreprocessLog,
    /// The file's sample kind (the preprocessed rate is analysed as a rate).
    pub input: SampleKind,
    /// The file's sample interval (s).
    pub dt_in_s: f64,
    /// The samples read from the file.
    pub samples_read: usize,
    /// The rate unit's label (`u/s` without `--unit`).
    pub rate_unit: String,
}

/// `preprocess` in a channel's JSON: what the file gave, and the steps applied (only
/// those).
#[derive(Debug, Serialize)]
pub struct JsonPreprocess {
    input_in: &'static str,
    dt_in: f64,
    samples_read: usize,
    /// The rate samples the steps started from (one less than read for angle data).
    samples_in: usize,
    samples_out: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    trim_start_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    trim_end_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    outliers: Option<JsonOutliers>,
    #[serde(skip_serializing_if = "Option::is_none")]
    detrend: Option<JsonDetrend>,
    #[serde(skip_serializing_if = "Option::is_none")]
    average: Option<JsonAverage>,
    #[serde(skip_serializing_if = "Option::is_none")]
    gaps: Option<JsonGaps>,
    #[serde(skip_serializing_if = "Option::is_none")]
    temperature: Option<JsonTemperature>,
}

#[derive(Debug, Serialize)]
struct JsonGaps {
    mode: String,
    count: usize,
    missing: usize,
    filled: usize,
    segments: usize,
    dropped: usize,
}

#[derive(Debug, Serialize)]
struct JsonTemperature {
    column: String,
    mean: f64,
    min: f64,
    max: f64,
    correlation: Option<f64>,
    /// Rate unit per unit of the column.
    slope: Option<f64>,
    slope_unit: String,
    compensated: bool,
    /// Whether the slope was fitted together with the drift.
    joint: bool,
}

#[derive(Debug, Serialize)]
struct JsonOutliers {
    count: usize,
    /// Sample indices in the run as read (0-based), the first 100.
    positions: Vec<usize>,
    /// `replaced` (by the window's median) or `split` (left out, the run split there).
    action: &'static str,
    /// The segments analysed together after a split (a gap's boundaries included).
    #[serde(skip_serializing_if = "Option::is_none")]
    segments: Option<usize>,
}

#[derive(Debug, Serialize)]
struct JsonDetrend {
    kind: String,
    /// `c[k]` of `t^k`, t in s from the first sample kept, in the rate unit (per s^k).
    coefficients: Vec<f64>,
    coefficient_units: Vec<String>,
    note: &'static str,
}

#[derive(Debug, Serialize)]
struct JsonAverage {
    factor: usize,
    dt: f64,
    dropped: usize,
}

impl From<&Preprocessed> for JsonPreprocess {
    fn from(p: &Preprocessed) -> Self {
        let l = &p.log;
        Self {
            input_in: p.input.as_str(),
            dt_in: p.dt_in_s,
            samples_read: p.samples_read,
            samples_in: l.samples_in,
            samples_out: l.samples_out,
            trim_start_s: l.trim_start_s,
            trim_end_s: l.trim_end_s,
            outliers: l.outliers.as_ref().map(|o| JsonOutliers {
                count: o.count,
                positions: o.positions.clone(),
                action: if o.segments.is_some() {
                    "split"
                } else {
                    "replaced"
                },
                segments: o.segments,
            }),
            detrend: l.detrend.as_ref().map(|d| JsonDetrend {
                kind: d.kind.to_string(),
                coefficients: d.coefficients.clone(),
                coefficient_units: drift_units(&p.rate_unit, d.coefficients.len()),
                note: DRIFT_NOTE,
            }),
            average: l.average.map(|a| JsonAverage {
                factor: a.factor,
                dt: a.dt_s,
                dropped: a.dropped,
            }),
            gaps: l.gaps.map(|g| JsonGaps {
                mode: g.mode.to_string(),
                count: g.count,
                missing: g.missing,
                filled: g.filled,
                segments: g.segments,
                dropped: g.dropped,
            }),
            temperature: l.temperature.as_ref().map(|t| JsonTemperature {
                column: t.column.clone(),
                mean: t.mean,
                min: t.min,
                max: t.max,
                correlation: t.correlation,
                slope: t.slope,
                slope_unit: format!("{} per {}", p.rate_unit, temperature_unit(t)),
                compensated: t.compensated,
                joint: t.joint,
            }),
        }
    }
}

/// One line saying what was done, for stderr, the text and Markdown headers and the `#`
/// lines of CSV: the steps, then what was analysed (nothing but the temperature surveyed:
/// the run as read).
pub fn summary(p: &Preprocessed) -> String {
    let l = &p.log;
    let steps = line(l, &p.rate_unit);
    if !l.changes_samples() {
        return steps;
    }
    format!(
        "{steps}; {} samples analysed, as a rate ({} samples of {} at dt {} s read)",
        l.samples_out,
        p.samples_read,
        p.input.as_str(),
        plain(p.dt_in_s)
    )
}
