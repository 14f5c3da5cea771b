//! `allan-studio analyze`: the variance curve and the fitted noise polynomial of each
//! channel of each file.

use std::path::PathBuf;

use allan_core::confidence::ONE_SIGMA;
use allan_core::load::{BinaryFormat, Delimiter, TextOptions};
use allan_core::units::RateUnit;
use allan_core::{
    AnalysisOptions, Estimator, FitMethod, FitOptions, SampleKind, TauGrid, Term, TermSet,
};
use clap::{Args, ValueEnum};

use crate::files::{ReadSettings, Settings, SettingsError};
use crate::notes::{NoteSink, to_stderr};
use crate::output;
use crate::preprocess_args::PreprocessArgs;
use crate::result::ChannelResult;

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
    #[arg(long, default_value_t = SampleKind::default(), value_parser = crate::args::parse_from_str::<SampleKind>)]
    pub input: SampleKind,
    /// Columns to analyse, by header name or 1-based index, comma-separated (default: all).
    #[arg(long, value_delimiter = ',')]
    pub columns: Vec<String>,
    /// Multiply every sample by this factor (physical units per code).
    #[arg(long, default_value_t = ReadSettings::default().scale)]
    pub scale: f64,
    /// Rate unit of the scaled samples (deg/s, deg/h, rad/s, m/s^2, g, ...): adds the
    /// coefficients in report units (arcsec, deg/sqrt(h), deg/h, ...).
    #[arg(long, value_parser = crate::args::parse_from_str::<RateUnit>)]
    pub unit: Option<RateUnit>,
    /// Fit method: mpo (log-domain L1), ls (IEEE 952 least squares), wls (relative LS).
    #[arg(long, default_value_t = FitOptions::default().method, value_parser = crate::args::parse_from_str::<FitMethod>)]
    pub method: FitMethod,
    /// Noise terms to fit, letters of QNBKR.
    #[arg(long, default_value_t = FitOptions::default().terms, value_parser = crate::args::parse_from_str::<TermSet>)]
    pub terms: TermSet,
    /// Tau grid: octave | decade | all | N (points per decade) | m1,m2,... (samples per interval).
    #[arg(long, default_value_t = AnalysisOptions::default().grid, value_parser = crate::args::parse_from_str::<TauGrid>)]
    pub taus: TauGrid,
    /// Relative-error bound of the points the fit uses: eq. (1) for the Allan family, 1/sqrt(2 EDF) for the total and Theo estimators.
    #[arg(long, default_value_t = FitOptions::default().max_error)]
    pub max_error: f64,
    /// A noise model fitted beside the polynomial, to every point within the bound: terms
    /// joined by '+', the letters Q N B K R and GM, 2GM or 3GM for Gauss-Markov terms
    /// (e.g. N+GM, N+2GM+K). Its Gauss-Markov terms come with their filter parameters.
    #[arg(long, value_parser = crate::args::parse_from_str::<allan_core::gauss_markov::ModelSpec>)]
    pub model: Option<allan_core::gauss_markov::ModelSpec>,
    /// The step (s) of the filter the model's discrete parameters (phi, q_d) are also given
    /// at (they are always given at the record's interval).
    #[arg(long, requires = "model")]
    pub filter_dt: Option<f64>,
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
    #[arg(long, default_value_t = AnalysisOptions::default().estimator, value_parser = crate::args::parse_from_str::<Estimator>)]
    pub estimator: Estimator,
    /// Confidence level of the intervals.
    #[arg(long, default_value_t = AnalysisOptions::default().confidence.unwrap_or(ONE_SIGMA))]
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
    pub follow: FollowArgs,
    /// Input files (CSV with a header row, one column per channel; binary; ROS bags).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
}

/// How `--follow` follows a recording still being written (`follow.rs`).
#[derive(Debug, Args)]
pub struct FollowArgs {
    /// Follow a recording still being written (text or raw binary): one JSON line an update
    /// as rows arrive (--format jsonl), until it has not grown for --idle seconds or Ctrl+C;
    /// the last line is the analysis of the whole file.
    #[arg(long)]
    pub follow: bool,
    /// With --follow: seconds without growth after which the recording is taken as finished.
    #[arg(long, default_value_t = 30.0, requires = "follow")]
    pub idle: f64,
    /// With --follow: seconds between looks at the file (an update each time it grew).
    #[arg(long, default_value_t = 2.0, requires = "follow")]
    pub every: f64,
    /// With --follow: a target TERM=U for a coefficient's relative uncertainty, e.g. B=0.1
    /// or K=20% (repeat for several; default B=0.1 and K=0.2).
    #[arg(long = "target", value_parser = allan_core::plan::parse_target, requires = "follow")]
    pub targets: Vec<(Term, f64)>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DelimiterArg {
    Comma,
    Semicolon,
    Tab,
    Space,
}

pub fn run(a: &AnalyzeArgs) -> anyhow::Result<()> {
    let results = analyze_files(a, false, &to_stderr)?;
    let text = match a.format.unwrap_or(Format::Table) {
        Format::Json => crate::analyze_json::json(&results)?,
        Format::Jsonl => crate::analyze_json::json_line(&results, None)?,
        Format::Csv => output::csv(&results),
        Format::Md => output::markdown(&results),
        Format::Table => output::table(&results),
    };
    crate::args::emit(text.as_bytes(), a.output.as_deref(), &a.files)
}

/// Every channel of every file of `a` analysed and fitted, in file and column order; with
/// `with_rate` each keeps its rate samples (the spectrum's input). Notes go to `report`.
pub fn analyze_files(
    a: &AnalyzeArgs,
    with_rate: bool,
    report: NoteSink<'_>,
) -> Result<Vec<ChannelResult>, AnalyzeError> {
    let settings = Settings::of(a)?;
    Ok(crate::files::analyze_paths(
        &a.files, &settings, with_rate, report,
    )?)
}

/// Why files could not be analysed: the options, or a file.
#[derive(Debug, thiserror::Error)]
pub enum AnalyzeError {
    /// The options make no settings.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// A file could not be read or analysed.
    #[error(transparent)]
    File(#[from] crate::files::FileError),
}

impl Settings {
    /// The settings of `a` (checked).
    pub fn of(a: &AnalyzeArgs) -> Result<Self, SettingsError> {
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
            ignore_gaps: a.ignore_gaps,
            max_line_bytes: a.max_line_bytes,
        };
        let tau_range = match (a.tau_min, a.tau_max) {
            (None, None) => None,
            (lo, hi) => Some((lo.unwrap_or(0.0), hi.unwrap_or(f64::INFINITY))),
        };
        Self {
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
            analysis: AnalysisOptions {
                estimator: a.estimator,
                grid: a.taus.clone(),
                confidence: Some(a.confidence),
            },
            fit: FitOptions {
                method: a.method,
                terms: a.terms,
                max_error: a.max_error,
                tau_range,
                skip_band_limited: !a.include_band_limited,
            },
            steps: a.preprocess.steps(),
            whole_lines: false,
            model: a.model,
            filter_dt_s: a.filter_dt,
        }
        .checked()
    }
}

#[cfg(test)]
mod tests {
    use clap::Parser;

    use super::AnalyzeArgs;
    use crate::files::Settings;

    #[derive(Parser)]
    struct Call {
        #[command(flatten)]
        args: AnalyzeArgs,
    }

    /// The options the CLI shows as defaults are the engine's, which Python's keywords
    /// start from: one set of defaults.
    #[test]
    fn the_cli_defaults_are_the_settings_defaults() {
        let call = Call::try_parse_from(["analyze", "run.csv"]).unwrap();
        assert_eq!(Settings::of(&call.args).unwrap(), Settings::default());
    }
}
