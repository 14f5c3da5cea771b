//! One channel of one run from its samples as loaded to its variance curve, through the
//! preprocessing steps asked for: the one path of the CLI, the report and the window.

use crate::analysis::{AllanVariance, AnalysisError, AnalysisOptions, analyze_samples};
use crate::dynamic::{DynamicError, Halves, halves_of_segments};
use crate::fit::FitError;
use crate::load::{Column, Gap, LoadError, Progress, load, sample_interval};
use crate::preprocess::{Preprocess, PreprocessError, Run, Segments, preprocess};
use crate::segments::analyze_segments;
use crate::series::{SampleKind, Series};
use crate::unit::UnitSpec;

/// A channel's samples as loaded, with what the file says about the run.
#[derive(Debug, Clone)]
pub struct ChannelSamples<'a> {
    /// The channel's samples as read from the file, in its unit (codes or physical), before
    /// the scale factor.
    pub values: Vec<f64>,
    /// The run's sample interval (s), as [`sample_interval`] chose it.
    pub dt_s: f64,
    /// What each sample is (increment, rate or cumulative angle).
    pub kind: SampleKind,
    /// Physical units per code.
    pub scale: f64,
    /// The gaps of the file's time column (read on over).
    pub gaps: &'a [Gap],
    /// The file's temperature column.
    pub temperature: Option<&'a Column>,
}

/// Why a channel could not be analysed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PrepareError {
    /// A preprocessing step failed.
    #[error(transparent)]
    Preprocess(#[from] PreprocessError),
    /// The variance could not be computed.
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

/// A channel's variance curve after `steps` (its `preprocess` log set when a step was
/// applied or the file has a temperature column), and with `keep_rate` the rate it was
/// computed from (physical unit/s; a run split at gaps or outliers keeps none: its
/// segments are not one series).
pub fn analyze_channel_samples(
    c: ChannelSamples<'_>,
    steps: &Preprocess,
    options: &AnalysisOptions,
    keep_rate: bool,
) -> Result<(AllanVariance, Option<Vec<f64>>), PrepareError> {
    let (curve, kept) = analyze_keeping(c, steps, options, keep_rate)?;
    let rate = kept.and_then(|(rate, segments)| (segments.starts.len() == 1).then_some(rate));
    Ok((curve, rate))
}

/// The rate a curve was computed from, and its segments.
type Kept = (Vec<f64>, Segments);

/// As [`analyze_channel_samples`], keeping with `keep_rate` the rate and its segments.
fn analyze_keeping(
    c: ChannelSamples<'_>,
    steps: &Preprocess,
    options: &AnalysisOptions,
    keep_rate: bool,
) -> Result<(AllanVariance, Option<Kept>), PrepareError> {
    let rate_of = |values: Vec<f64>| -> Result<Vec<f64>, AnalysisError> {
        Ok(Series::new(values, c.dt_s, c.kind)?
            .with_scale(c.scale)?
            .rate())
    };
    if steps.is_empty() {
        // The run as read; a temperature column is surveyed beside it.
        let mut rate = (keep_rate || c.temperature.is_some())
            .then(|| rate_of(c.values.clone()))
            .transpose()?;
        // (No step: the survey hands the rate back unchanged, without a copy.)
        let log = match (c.temperature, rate.take()) {
            (Some(t), Some(r)) => {
                let surveyed = preprocess(Run::new(r, c.dt_s, c.kind, c.gaps, Some(t)), steps)?;
                rate = Some(surveyed.rate);
                Some(surveyed.log)
            }
            (_, r) => {
                rate = r;
                None
            }
        };
        let mut curve = analyze_samples(c.values, c.dt_s, c.kind, c.scale, options)?;
        curve.preprocess = log;
        let kept = rate.filter(|_| keep_rate).map(|r| (r, Segments::whole()));
        return Ok((curve, kept));
    }
    let run = Run::new(rate_of(c.values)?, c.dt_s, c.kind, c.gaps, c.temperature);
    let prepared = preprocess(run, steps)?;
    let kept = keep_rate.then(|| (prepared.rate.clone(), prepared.segments.clone()));
    let mut curve = analyze_segments(prepared.rate, &prepared.segments, prepared.dt_s, options)?;
    curve.preprocess = Some(prepared.log);
    Ok((curve, kept))
}

/// Why a report failed; each names the run file and channel where that applies.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A run file could not be loaded.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// A channel's steps or variance failed.
    #[error("{run}: channel '{channel}': {source}")]
    Analysis {
        /// The run file, as its path is displayed.
        run: String,
        /// The channel's name in the unit.
        channel: String,
        /// What failed.
        source: PrepareError,
    },
    /// A channel's curve could not be fitted.
    #[error("{run}: channel '{channel}': {source}")]
    Fit {
        /// The run file, as its path is displayed.
        run: String,
        /// The channel's name in the unit.
        channel: String,
        /// Why the fit failed.
        source: FitError,
    },
}

/// One run of a unit as loaded: each channel's samples (in the unit's channel order), the
/// sample interval, and what the file says about the run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSamples {
    /// The samples of each of the unit's channels as read, `columns[channel][row]`, in the
    /// file's unit (the scale factor not yet applied).
    pub columns: Vec<Vec<f64>>,
    /// By [`sample_interval`]: the unit's, else the file's time column, else the unit's
    /// fallback.
    pub dt_s: f64,
    /// The gaps in the file's time column (read on over).
    pub gaps: Vec<Gap>,
    /// The file's temperature column, when it has one.
    pub temperature: Option<Column>,
}

/// The variance curves of every run of `unit`, `curves[run][channel]`.
/// Each run is analysed while the next one loads (the load's serial reading then overlaps
/// the analysis), so at most two runs' samples are held at once.
pub fn analyze_unit(
    unit: &UnitSpec,
    analysis: &AnalysisOptions,
) -> Result<Vec<Vec<AllanVariance>>, ReportError> {
    Ok(analyze_unit_with(unit, analysis, false)?
        .into_iter()
        .map(|row| row.into_iter().map(|(curve, _)| curve).collect())
        .collect())
}

/// Whether the rate a curve was computed from is stationary: its two halves compared
/// ([`halves_of_segments`]: a run split at gaps or outliers keeps its boundaries in each
/// half), or why that could not be done.
#[derive(Debug, Clone, PartialEq)]
pub enum Stationarity {
    /// The two halves' curves, compared.
    Halves(Halves),
    /// Too short for two halves with a common tau, or an estimator that cannot be pooled
    /// over a split run.
    Failed(DynamicError),
}

/// As [`analyze_unit`], with `check` each curve's [`Stationarity`] (the halves of the
/// rate after its steps, analysed as the unit is: about a third more work).
pub fn analyze_unit_checked(
    unit: &UnitSpec,
    analysis: &AnalysisOptions,
    check: bool,
) -> Result<Vec<Vec<Checked>>, ReportError> {
    analyze_unit_with(unit, analysis, check)
}

/// A curve and, where it was asked for, its [`Stationarity`].
pub type Checked = (AllanVariance, Option<Stationarity>);

fn analyze_unit_with(
    unit: &UnitSpec,
    analysis: &AnalysisOptions,
    check: bool,
) -> Result<Vec<Vec<Checked>>, ReportError> {
    let runs = unit.runs.len();
    let mut curves = Vec::with_capacity(runs);
    let mut next = (runs > 0).then(|| load_run(unit, 0, None)).transpose()?;
    for run in 0..runs {
        let samples = next.take().expect("loaded above");
        let (analysed, loaded) = crate::util::par_join(
            || analyze_run_with(unit, run, samples, analysis, check),
            || {
                (run + 1 < runs)
                    .then(|| load_run(unit, run + 1, None))
                    .transpose()
            },
        );
        curves.push(analysed?);
        next = loaded?;
    }
    Ok(curves)
}

/// Run `run` of `unit` as loaded.
pub fn load_run(
    unit: &UnitSpec,
    run: usize,
    progress: Option<&Progress<'_>>,
) -> Result<RunSamples, ReportError> {
    let columns: Vec<String> = unit.channels.iter().map(|c| c.column.clone()).collect();
    let path = &unit.runs[run];
    let table = load(path, &unit.format, &unit.text, &columns, progress)?;
    let (dt_s, _) = sample_interval(unit.dt_s, &table, unit.fallback_dt_s)?;
    Ok(RunSamples {
        columns: table.columns.into_iter().map(|c| c.values).collect(),
        dt_s,
        gaps: table.gaps,
        temperature: table.temperature,
    })
}

/// The variance curve of each channel of run `run` of `unit`, analysed in parallel.
pub fn analyze_run(
    unit: &UnitSpec,
    run: usize,
    samples: RunSamples,
    analysis: &AnalysisOptions,
) -> Result<Vec<AllanVariance>, ReportError> {
    Ok(analyze_run_with(unit, run, samples, analysis, false)?
        .into_iter()
        .map(|(curve, _)| curve)
        .collect())
}

fn analyze_run_with(
    unit: &UnitSpec,
    run: usize,
    samples: RunSamples,
    analysis: &AnalysisOptions,
    check: bool,
) -> Result<Vec<Checked>, ReportError> {
    let RunSamples {
        columns,
        dt_s,
        gaps,
        temperature,
    } = samples;
    let context = RunSamples {
        columns: Vec::new(),
        dt_s,
        gaps,
        temperature,
    };
    let jobs: Vec<(usize, Vec<f64>)> = columns.into_iter().enumerate().collect();
    crate::util::par_map_into(jobs, |(channel, values)| {
        analyze_channel_with(unit, run, channel, values, &context, analysis, check)
    })
    .into_iter()
    .collect()
}

/// The variance curve of channel `channel` of run `run` from its samples as loaded (the
/// unit's input kind, the channel's scale factor and the run's steps applied); `run_data`
/// gives the interval, gaps and temperature (its columns are not used).
pub fn analyze_channel(
    unit: &UnitSpec,
    run: usize,
    channel: usize,
    values: Vec<f64>,
    run_data: &RunSamples,
    analysis: &AnalysisOptions,
) -> Result<AllanVariance, ReportError> {
    analyze_channel_with(unit, run, channel, values, run_data, analysis, false).map(|(c, _)| c)
}

fn analyze_channel_with(
    unit: &UnitSpec,
    run: usize,
    channel: usize,
    values: Vec<f64>,
    run_data: &RunSamples,
    analysis: &AnalysisOptions,
    check: bool,
) -> Result<Checked, ReportError> {
    let spec = &unit.channels[channel];
    let samples = ChannelSamples {
        values,
        dt_s: run_data.dt_s,
        kind: unit.input,
        scale: spec.scale,
        gaps: &run_data.gaps,
        temperature: run_data.temperature.as_ref(),
    };
    analyze_keeping(samples, &unit.steps(run), analysis, check)
        .map(|(curve, kept)| {
            let stationarity = kept.map(|(rate, segments)| {
                halves_of_segments(&rate, &segments, curve.dt_s, analysis)
                    .map_or_else(Stationarity::Failed, Stationarity::Halves)
            });
            (curve, stationarity)
        })
        .map_err(|source| ReportError::Analysis {
            run: unit.runs[run].display().to_string(),
            channel: spec.name.clone(),
            source,
        })
}
