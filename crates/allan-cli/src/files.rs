//! How files are read, analysed and fitted: the settings every front end turns its options
//! into (the CLI's arguments, Python's keywords, `imu-config`), and the one path a file
//! takes through them (`analyze_file`); its notes are `notes.rs`'s.

use allan_core::load::LoadError;
use allan_core::load::{BinaryFormat, Format as FileFormat, TextOptions, load, sample_interval};
use allan_core::prepare::{ChannelSamples, analyze_channel_samples};
use allan_core::units::RateUnit;
use allan_core::{AnalysisOptions, FitOptions, SampleKind, fit_curve};
use rayon::prelude::*;

use crate::notes::{Note, NoteSink, fit_notes};
use crate::preprocess_args::{Preprocessed, summary};
use crate::result::{ChannelResult, rate_label};

/// The SI unit of a ROS bag's channel: `gyro_*` rad/s, `accel_*` m/s^2.
pub fn bag_unit(channel: &str) -> &'static str {
    if channel.starts_with("gyro") {
        "rad/s"
    } else {
        "m/s^2"
    }
}

/// Why a file's channels could not be analysed. Every message names the file (and the
/// column where it is about one).
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// `--topic` for a file that is not a bag.
    #[error(transparent)]
    Topic(#[from] crate::args::TopicNotABag),
    /// The file could not be read, or gives no sample interval.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// A column's preprocessing or analysis failed.
    #[error("{}: column '{column}': {source}", path.display())]
    Analysis {
        path: std::path::PathBuf,
        column: String,
        source: allan_core::prepare::PrepareError,
    },
    /// A column's curve could not be fitted.
    #[error("{}: column '{column}': {source}", path.display())]
    Fit {
        path: std::path::PathBuf,
        column: String,
        source: allan_core::FitError,
    },
    /// The noise model asked for could not be fitted.
    #[error("{}: column '{column}': model: {source}", path.display())]
    Model {
        path: std::path::PathBuf,
        column: String,
        source: allan_core::gauss_markov::ModelError,
    },
    /// The rate was asked for (a spectrum) of a run split at its gaps or outliers.
    #[error(
        "{}: column '{column}': a run split (at its gaps or outliers) is not one series: give --gaps fill, and --outliers without :split, for this",
        path.display()
    )]
    NotOneSeries {
        path: std::path::PathBuf,
        column: String,
    },
}

impl FileError {
    /// The file the error is about.
    pub fn path(&self) -> &std::path::Path {
        match self {
            Self::Topic(e) => &e.path,
            Self::Load(e) => e.path(),
            Self::Analysis { path, .. }
            | Self::Fit { path, .. }
            | Self::Model { path, .. }
            | Self::NotOneSeries { path, .. } => path,
        }
    }

    /// The operating system's error number, when the system refused the file.
    pub fn os_error(&self) -> Option<i32> {
        match self {
            Self::Load(LoadError::Io { source, .. }) => source.raw_os_error(),
            _ => None,
        }
    }
}

/// How a file's channels are read: which, at what interval, as what samples.
#[derive(Debug, Clone, PartialEq)]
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
/// Python's keywords, `imu-config`) turns its options into, once checked. Its `Default` is
/// the one set of defaults: the engine's (`SampleKind`, `AnalysisOptions`, `FitOptions`
/// and `TextOptions` defaults, scale 1, every file's channels), which the CLI's options
/// show as theirs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Settings {
    pub read: ReadSettings,
    pub text: TextOptions,
    pub analysis: AnalysisOptions,
    pub fit: FitOptions,
    pub steps: allan_core::preprocess::Preprocess,
    /// Text files are read to their last whole line (a recording followed).
    pub whole_lines: bool,
    /// A noise model to fit beside the polynomial (`N+GM`, ...), and the filter step (s)
    /// its discrete parameters are also given at.
    pub model: Option<allan_core::gauss_markov::ModelSpec>,
    /// The step of the filter that takes the model (s), when not the record's interval.
    pub filter_dt_s: Option<f64>,
}

impl Default for ReadSettings {
    fn default() -> Self {
        Self {
            dt_s: None,
            input: SampleKind::default(),
            columns: Vec::new(),
            scale: 1.0,
            unit: None,
            binary: None,
            topic: None,
        }
    }
}

/// Settings that cannot be used (checked before any file is read). The messages name the
/// CLI's options; the Python module says its keywords instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SettingsError {
    /// The sample interval is not a positive number of seconds.
    #[error("--dt {0} must be a number of seconds > 0")]
    Dt(f64),
    /// The confidence level lies outside (0, 1).
    #[error("--confidence {0} must lie strictly between 0 and 1")]
    Confidence(f64),
    /// A bound or tau range the fit refuses.
    #[error(transparent)]
    Fit(#[from] allan_core::FitError),
    /// The scale factor is zero or not finite.
    #[error("--scale {0} must be a finite number other than 0")]
    Scale(f64),
    /// The filter step is not a positive number of seconds.
    #[error("--filter-dt {0} must be a number of seconds > 0")]
    FilterDt(f64),
}

impl Settings {
    /// The settings, checked, with what follows from them: gaps split or filled are read
    /// on over (`text.ignore_gaps`). Every front end ends with this.
    pub fn checked(mut self) -> Result<Self, SettingsError> {
        if let Some(dt) = self.read.dt_s
            && !(dt.is_finite() && dt > 0.0)
        {
            return Err(SettingsError::Dt(dt));
        }
        if let Some(c) = self.analysis.confidence
            && !(c > 0.0 && c < 1.0)
        {
            return Err(SettingsError::Confidence(c));
        }
        self.fit.validate()?;
        let scale = self.read.scale;
        if !(scale.is_finite() && scale != 0.0) {
            return Err(SettingsError::Scale(scale));
        }
        if let Some(dt) = self.filter_dt_s
            && !(dt.is_finite() && dt > 0.0)
        {
            return Err(SettingsError::FilterDt(dt));
        }
        self.text.ignore_gaps |= self.steps.gaps.is_some();
        Ok(self)
    }
}

/// Every channel of every file of `paths`, in file and column order (see [`analyze_file`]).
pub fn analyze_paths(
    paths: &[std::path::PathBuf],
    settings: &Settings,
    with_rate: bool,
    report: NoteSink<'_>,
) -> Result<Vec<ChannelResult>, FileError> {
    let mut results = Vec::new();
    for path in paths {
        results.extend(analyze_file(path, settings, with_rate, report)?);
    }
    Ok(results)
}

/// Every channel of the file at `path`, analysed and fitted as `settings` ask; notes to
/// `report`.
pub fn analyze_file(
    path: &std::path::Path,
    settings: &Settings,
    with_rate: bool,
    report: NoteSink<'_>,
) -> Result<Vec<ChannelResult>, FileError> {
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
            report(Note::info(format!("{file}: {note}")));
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
        let channel = |col: allan_core::load::Column| -> Result<ChannelResult, FileError> {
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
            let (curve, rate) = analyze_channel_samples(channel, steps, options, with_rate)
                .map_err(|source| FileError::Analysis {
                    path: path.to_path_buf(),
                    column: col.name.clone(),
                    source,
                })?;
            if with_rate && rate.is_none() {
                return Err(FileError::NotOneSeries {
                    path: path.to_path_buf(),
                    column: col.name,
                });
            }
            let preprocess = curve.preprocess.clone().map(|log| Preprocessed {
                log,
                input,
                dt_in_s: dt,
                samples_read: samples,
                rate_unit: rate_label(unit.as_ref()),
            });
            if let Some(done) = &preprocess {
                report(Note::info(format!("{}: {}", where_(), summary(done))));
            }
            let fit = fit_curve(&curve, fit_options).map_err(|source| FileError::Fit {
                path: path.to_path_buf(),
                column: col.name.clone(),
                source,
            })?;
            for note in fit_notes(&where_(), &curve, &fit) {
                report(note);
            }
            let model = settings
                .model
                .map(|spec| allan_core::gauss_markov::fit_model(&curve, spec, fit_options))
                .transpose()
                .map_err(|source| FileError::Model {
                    path: path.to_path_buf(),
                    column: col.name.clone(),
                    source,
                })?
                .map(|fit| crate::result::ChannelModel {
                    fit,
                    filter_dt_s: settings.filter_dt_s,
                });
            if let Some(m) = model
                .as_ref()
                .map(|m| &m.fit)
                .filter(|m| m.misfit > allan_core::Fit::MISFIT_LIMIT)
            {
                report(Note::warning(format!(
                    "{}: the {} model misses its points (a point lies {:.1} standard errors from it)",
                    where_(),
                    m.spec,
                    m.misfit
                )));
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
                model,
            })
        };
        let done: Vec<Result<ChannelResult, FileError>> =
            columns.into_par_iter().map(channel).collect();
        for r in done {
            results.push(r?);
        }
    }
    Ok(results)
}
