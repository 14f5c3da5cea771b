//! `allan-studio analyze`: the variance curve and the fitted noise polynomial of each
//! channel of each file.

use std::path::PathBuf;

use allan_core::confidence::ONE_SIGMA;
use allan_core::load::{
    BinaryFormat, Delimiter, Format as FileFormat, TextOptions, load, sample_interval,
};
use allan_core::prepare::{ChannelSamples, analyze_channel_samples};
use allan_core::units::RateUnit;
use allan_core::{
    AnalysisOptions, Estimator, FitMethod, FitOptions, SampleKind, TauGrid, TermSet, fit_curve,
};
use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use rayon::prelude::*;

use crate::output::{self, ChannelResult};
use crate::preprocess_args::{PreprocessArgs, Preprocessed, summary};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Table,
    Csv,
    Md,
    Json,
    /// One JSON document a line (the documents of `json`): with --follow, one an update.
    Jsonl,
}

#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// Sample interval (s); overrides a time column. Required when the file has none.
    #[arg(long)]
    pub dt: Option<f64>,
    /// What a sample is: increments (per sample), rate (unit/s) or angle (cumulative).
    #[arg(long, default_value = "increments", value_parser = crate::args::parse_from_str::<SampleKind>)]
    pub input: SampleKind,
    /// Columns to analyse, by header name or 1-based index, comma-separated (default: all).
    #[arg(long, value_delimiter = ',')]
    pub columns: Vec<String>,
    /// Multiply every sample by this factor (physical units per code).
    #[arg(long, default_value_t = 1.0)]
    pub scale: f64,
    /// Rate unit of the scaled samples (deg/s, deg/h, rad/s, m/s^2, g, ...): adds the
    /// coefficients in report units (arcsec, deg/sqrt(h), deg/h, ...).
    #[arg(long, value_parser = crate::args::parse_from_str::<RateUnit>)]
    pub unit: Option<RateUnit>,
    /// Fit method: mpo (log-domain L1), ls (IEEE 952 least squares), wls (relative LS).
    #[arg(long, default_value = "mpo", value_parser = crate::args::parse_from_str::<FitMethod>)]
    pub method: FitMethod,
    /// Noise terms to fit, letters of QNBKR.
    #[arg(long, default_value = "QNBKR", value_parser = crate::args::parse_from_str::<TermSet>)]
    pub terms: TermSet,
    /// Tau grid: octave | decade | all | N (points per decade) | m1,m2,... (samples per interval).
    #[arg(long, default_value = "octave", value_parser = crate::args::parse_from_str::<TauGrid>)]
    pub taus: TauGrid,
    /// Relative-error bound of the points the fit uses: eq. (1) for the Allan family, 1/sqrt(2 EDF) for the total and Theo estimators.
    #[arg(long, default_value_t = 0.1)]
    pub max_error: f64,
    /// Fit only points with tau >= this (s).
    #[arg(long)]
    pub tau_min: Option<f64>,
    /// Fit only points with tau <= this (s).
    #[arg(long)]
    pub tau_max: Option<f64>,
    /// Fit the short-tau points a sensor's low-pass filter pulls below the fit too
    /// (band-limited: below a first fit by more than their standard error); by default
    /// they are left out (listed in the JSON's `band_limited`).
    #[arg(long, conflicts_with = "skip_band_limited")]
    pub include_band_limited: bool,
    /// Leave the band-limited points out of the fit (the default; kept for scripts).
    #[arg(long, hide = true)]
    pub skip_band_limited: bool,
    /// Estimator: oavar (overlapping Allan), avar, mvar (modified), ohvar, hvar (Hadamard), totvar (total), mtotvar, htotvar, theo1 (tau = 0.75 m dt), theobr (bias-removed Theo1), theoh (OAVAR below T/10, `TheoBR` above).
    #[arg(long, default_value = "oavar", value_parser = crate::args::parse_from_str::<Estimator>)]
    pub estimator: Estimator,
    /// Confidence level of the intervals.
    #[arg(long, default_value_t = ONE_SIGMA)]
    pub confidence: f64,
    /// Field separator of text files (default: detected).
    #[arg(long, value_enum)]
    pub delimiter: Option<DelimiterArg>,
    /// Text numbers use a decimal comma (default: detected).
    #[arg(long)]
    pub decimal_comma: bool,
    /// Text files have no header row (default: detected).
    #[arg(long)]
    pub no_header: bool,
    /// Column holding the time (s), by name or 1-based number (default: one named t, time,
    /// `time_s`, timestamp, sec, ...); it gives dt when --dt is not given.
    #[arg(long)]
    pub time_column: Option<String>,
    /// Read on over gaps in the time column instead of failing.
    #[arg(long)]
    pub ignore_gaps: bool,
    /// Longest text line read (bytes; default 1 MiB): a longer one is an error, so a file
    /// without line ends never fills the memory.
    #[arg(long)]
    pub max_line_bytes: Option<usize>,
    /// Raw binary input: TYPE:CHANNELS[:`HEADER_BYTES`], TYPE one of i16le i32le i64le
    /// f32le f64le (or ..be), e.g. i32le:8:0.
    #[arg(long, value_parser = crate::args::parse_from_str::<BinaryFormat>)]
    pub binary: Option<BinaryFormat>,
    /// The `sensor_msgs/Imu` topic of ROS bags (.bag, .db3, .mcap or a ROS 2 bag folder;
    /// default: the bag's only Imu topic). Bags give `gyro_x..z` (rad/s) and `accel_x..z`
    /// (m/s^2) as rates, dt from the header stamps.
    #[arg(long)]
    pub topic: Option<String>,
    /// Output format (default: table for analyze; spectrum writes json or csv, json by
    /// default).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Write there instead of stdout.
    #[arg(long, short)]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub preprocess: PreprocessArgs,
    #[command(flatten)]
    pub follow: crate::follow::FollowArgs,
    /// Input files (CSV with a header row, one column per channel; binary; ROS bags).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DelimiterArg {
    Comma,
    Semicolon,
    Tab,
    Space,
}

pub fn run(a: &AnalyzeArgs) -> anyhow::Result<()> {
    if a.follow.follow {
        return crate::follow::run(a);
    }
    let results = analyze_files(a, false, &to_stderr)?;
    let text = match a.format.unwrap_or(Format::Table) {
        Format::Json => output::json(&results)?,
        Format::Jsonl => crate::analyze_json::json_line(&results, None)?,
        Format::Csv => output::csv(&results),
        Format::Md => output::markdown(&results),
        Format::Table => output::table(&results),
    };
    crate::args::emit(text.as_bytes(), a.output.as_deref(), &a.files)
}

/// Where the notes of an analysis go (what was worked around, what to doubt): the CLI's
/// standard error, or the Python module's warnings. Called from the channels' threads.
pub type Report<'a> = &'a (dyn Fn(String) + Sync);

/// The CLI's [`Report`]: each note on standard error after the program's name.
#[allow(clippy::needless_pass_by_value)] // a `Report`
pub fn to_stderr(note: String) {
    eprintln!("allan-studio: {note}");
}

/// What to say of a fit of the curve at `where_`: terms the estimator cannot give, a fit
/// that misses its points, fewer points than terms (`warning: ` before the doubts).
pub fn fit_notes(
    where_: &str,
    curve: &allan_core::AllanVariance,
    fit: &allan_core::Fit,
) -> Vec<String> {
    let mut notes = Vec::new();
    if !fit.not_estimable.is_empty() {
        notes.push(format!(
            "{where_}: {} not estimable with {} (no coefficient given)",
            fit.not_estimable, curve.estimator
        ));
    }
    if fit.misses_points() {
        notes.push(format!(
            "warning: {where_}: the {} fit misses its points (a point lies {:.1} standard errors from the fitted curve)",
            fit.method.label(),
            fit.misfit
        ));
    }
    let used = fit.used.iter().filter(|u| **u).count();
    if used < fit.terms.len() {
        notes.push(format!(
            "warning: {where_}: the fit uses {used} points for {} terms; the data do not determine the coefficients",
            fit.terms.len()
        ));
    }
    notes
}

/// Every channel of every file of `a` analysed and fitted, in file and column order; with
/// `with_rate` each keeps its rate samples (the spectrum's input). Notes go to `report`.
pub fn analyze_files(
    a: &AnalyzeArgs,
    with_rate: bool,
    report: Report<'_>,
) -> anyhow::Result<Vec<ChannelResult>> {
    let settings = Settings::of(a)?;
    let mut results = Vec::new();
    for path in &a.files {
        results.extend(analyze_file(path, &settings, with_rate, report)?);
    }
    Ok(results)
}

/// The SI unit of a ROS bag's channel: `gyro_*` rad/s, `accel_*` m/s^2.
pub fn bag_unit(channel: &str) -> &'static str {
    if channel.starts_with("gyro") {
        "rad/s"
    } else {
        "m/s^2"
    }
}

/// How a file's channels are read: which, at what interval, as what samples.
#[derive(Debug, Clone)]
pub struct ReadSettings {
    /// The sample interval given (s); `None`: from the time column or the stamps.
    pub dt_s: Option<f64>,
    pub input: SampleKind,
    /// Columns by header name or 1-based index (empty: all).
    pub columns: Vec<String>,
    /// Physical units per code.
    pub scale: f64,
    /// The rate unit of the scaled samples (a bag's are SI whatever this says).
    pub unit: Option<RateUnit>,
    pub binary: Option<BinaryFormat>,
    /// The `sensor_msgs/Imu` topic of a bag (default: its only one).
    pub topic: Option<String>,
}

/// How files are read, analysed and fitted: what every front end (the CLI's arguments,
/// Python's keywords, `imu-config`) turns its options into, once checked.
#[derive(Debug, Clone)]
pub struct Settings {
    pub read: ReadSettings,
    pub text: TextOptions,
    pub analysis: AnalysisOptions,
    pub fit: FitOptions,
    pub steps: allan_core::preprocess::Preprocess,
    /// Text files are read to their last whole line (a recording followed).
    pub whole_lines: bool,
}

impl Settings {
    /// The settings of `a` (checked).
    pub fn of(a: &AnalyzeArgs) -> anyhow::Result<Self> {
        if let Some(dt) = a.dt
            && !(dt.is_finite() && dt > 0.0)
        {
            bail!("--dt {dt} must be a number of seconds > 0");
        }
        let text = TextOptions {
            delimiter: a.delimiter.map(|d| match d {
                DelimiterArg::Comma => Delimiter::Comma,
                DelimiterArg::Semicolon => Delimiter::Semicolon,
                DelimiterArg::Tab => Delimiter::Tab,
                DelimiterArg::Space => Delimiter::Whitespace,
            }),
            decimal_comma: a.decimal_comma.then_some(true),
            header: a.no_header.then_some(false),
            time_column: a.time_column.clone(),
            temperature_column: a.preprocess.temperature_column.clone(),
            // Gaps split or filled are read on over.
            ignore_gaps: a.ignore_gaps || a.preprocess.gaps.is_some(),
            max_line_bytes: a.max_line_bytes,
        };
        if !(a.confidence > 0.0 && a.confidence < 1.0) {
            bail!(
                "--confidence {} must lie strictly between 0 and 1",
                a.confidence
            );
        }
        let tau_range = match (a.tau_min, a.tau_max) {
            (None, None) => None,
            (lo, hi) => Some((lo.unwrap_or(0.0), hi.unwrap_or(f64::INFINITY))),
        };
        let fit_options = FitOptions {
            method: a.method,
            terms: a.terms,
            max_error: a.max_error,
            tau_range,
            skip_band_limited: !a.include_band_limited,
        };
        // Checked before any file is read (the bound, the tau range, the scale factor).
        fit_options.validate()?;
        if !(a.scale.is_finite() && a.scale != 0.0) {
            bail!("--scale {} must be a finite number other than 0", a.scale);
        }
        let options = AnalysisOptions {
            estimator: a.estimator,
            grid: a.taus.clone(),
            confidence: Some(a.confidence),
        };
        Ok(Self {
            read: ReadSettings {
                dt_s: a.dt,
                input: a.input,
                columns: a.columns.clone(),
                scale: a.scale,
                unit: a.unit.clone(),
                binary: a.binary,
                topic: a.topic.clone(),
            },
            text,
            analysis: options,
            fit: fit_options,
            steps: a.preprocess.steps(),
            whole_lines: false,
        })
    }
}

/// Every channel of the file at `path`, analysed and fitted as `settings` ask; notes to
/// `report`.
pub fn analyze_file(
    path: &std::path::Path,
    settings: &Settings,
    with_rate: bool,
    report: Report<'_>,
) -> anyhow::Result<Vec<ChannelResult>> {
    let Settings {
        read: a,
        text,
        analysis: options,
        fit: fit_options,
        steps,
        ..
    } = settings;
    let mut results = Vec::new();
    {
        let file = path.display().to_string();
        let file_format = crate::args::input_format(path, a.topic.as_deref(), a.binary)?;
        let bag = matches!(file_format, FileFormat::Bag { .. });
        // A recording still being written is read to its last whole line.
        let table = match file_format {
            FileFormat::Text if settings.whole_lines => {
                allan_core::load::load_whole_lines(path, text, &a.columns)?
            }
            _ => load(path, &file_format, text, &a.columns, None)?,
        };
        for note in &table.notes {
            report(format!("{file}: {note}"));
        }
        let (dt, _) = sample_interval(a.dt_s, &table, None)?;
        let allan_core::load::Table {
            columns,
            gaps,
            temperature,
            topic,
            ..
        } = table;
        let (gaps, temperature) = (&gaps, temperature.as_ref());
        // A bag's IMU gives rates in SI units, whatever --input and --unit say.
        let (input, scale) = if bag {
            (SampleKind::Rate, 1.0)
        } else {
            (a.input, a.scale)
        };
        // Channels in parallel (each one's taus are parallel too); results in column order.
        let channel = |col: allan_core::load::Column| -> anyhow::Result<ChannelResult> {
            let where_ = || format!("{file}: column '{}'", col.name);
            let samples = col.values.len();
            let unit = if bag {
                bag_unit(&col.name).parse::<RateUnit>().ok()
            } else {
                a.unit.clone()
            };
            // Preprocessed: the rate after the steps, analysed as a rate.
            let channel = ChannelSamples {
                values: col.values,
                dt_s: dt,
                kind: input,
                scale,
                gaps,
                temperature,
            };
            let (curve, rate) =
                analyze_channel_samples(channel, steps, options, with_rate).with_context(where_)?;
            if with_rate && rate.is_none() {
                bail!(
                    "{}: a run split (at its gaps or outliers) is not one series: give --gaps fill, and --outliers without :split, for this",
                    where_()
                );
            }
            let preprocess = curve.preprocess.clone().map(|log| Preprocessed {
                log,
                input,
                dt_in_s: dt,
                samples_read: samples,
                rate_unit: output::rate_label(unit.as_ref()),
            });
            if let Some(done) = &preprocess {
                report(format!("{}: {}", where_(), summary(done)));
            }
            let fit = fit_curve(&curve, fit_options).with_context(where_)?;
            for note in fit_notes(&where_(), &curve, &fit) {
                report(note);
            }
            Ok(ChannelResult {
                file: file.clone(),
                topic: topic.clone(),
                name: col.name,
                // The samples analysed (the preprocessing log has those read).
                samples: preprocess
                    .as_ref()
                    .filter(|p| p.log.changes_samples())
                    .map_or(samples, |p| p.log.samples_out),
                curve,
                fit,
                unit,
                fit_options: *fit_options,
                rate,
                preprocess,
            })
        };
        let done: Vec<anyhow::Result<ChannelResult>> =
            columns.into_par_iter().map(channel).collect();
        for r in done {
            results.push(r?);
        }
    }
    Ok(results)
}
