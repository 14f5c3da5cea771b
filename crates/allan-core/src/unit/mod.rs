//! The unit under test: a TOML file, written once, that names the channels (kind, column,
//! scale factor, rate unit), the runs (files relative to the TOML) and the datasheet limits
//! ("not more than", in report units). See docs/formats.md for a complete example.

use std::path::{Path, PathBuf};

use serde::Deserialize;

mod steps;
mod validate;
mod write;

pub use write::{WriteUnitError, to_toml};

use crate::load::{Format, TextOptions};
use crate::preprocess::Preprocess;
use crate::series::SampleKind;
use crate::units::{RateUnit, SensorKind};

/// A validated unit description.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitSpec {
    /// The unit file read (for a unit made without one, such as `imu_unit`'s, the first
    /// run file).
    pub path: PathBuf,
    /// The unit's name: the file's `name`, else the file's stem.
    pub name: String,
    /// Sample interval given for every run; `None` takes it from the time column of each
    /// run (see [`crate::load::sample_interval`]).
    pub dt_s: Option<f64>,
    /// The interval of a run that has no time column when `dt_s` is `None` (the window's
    /// setting for data files; a unit file has none).
    pub fallback_dt_s: Option<f64>,
    /// What the samples of every channel are (`input`): increments unless given; rates for
    /// bag runs.
    pub input: SampleKind,
    /// How the run files are read: text, a binary layout (`binary`) or bags (`topic`).
    pub format: Format,
    /// How text run files are read (delimiter, decimal comma, header, time and temperature
    /// columns).
    pub text: TextOptions,
    /// Run files, resolved against the TOML's folder.
    pub runs: Vec<PathBuf>,
    /// The channels analysed, in the order of the file's `[[channel]]` tables.
    pub channels: Vec<ChannelSpec>,
    /// The preprocessing of every run (`[preprocess]`).
    pub preprocess: Preprocess,
    /// Each run's own steps, over the unit's (empty where it has none; as long as `runs`
    /// or empty).
    pub run_preprocess: Vec<Preprocess>,
}

/// One channel of the unit.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSpec {
    /// The channel's name, as reports print it.
    pub name: String,
    /// Gyro or accelerometer (`kind`): decides the report units of its coefficients.
    pub sensor: SensorKind,
    /// Column in the run files: header name or 1-based number (`chN` for binary).
    pub column: String,
    /// Physical units per code.
    pub scale: f64,
    /// Rate unit after scaling.
    pub unit: RateUnit,
    /// Datasheet limits per term (Q N B K R), in the report unit of the sensor.
    pub limits: [Option<f64>; 5],
    /// What the B limit is a limit of (`[channel.limits] B_definition`).
    pub bias_limit: BiasLimit,
}

/// What a datasheet's bias-instability limit bounds. Datasheets often call the Allan
/// deviation's minimum the "in-run bias stability"; IEEE 952's B is the flicker
/// coefficient, the minimum over 0.664 for pure flicker. The verdict compares like with
/// like.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BiasLimit {
    /// The flicker coefficient B of the fit (`B_definition = "coefficient"`, the default).
    #[default]
    Coefficient,
    /// The Allan deviation's minimum (`B_definition = "adev_min"`).
    DeviationMinimum,
}

impl BiasLimit {
    /// The `B_definition` text of the limit: `coefficient` or `adev_min`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Coefficient => "coefficient",
            Self::DeviationMinimum => "adev_min",
        }
    }
}

/// Why a unit file was refused. Every message names the file.
#[derive(Debug, thiserror::Error)]
pub enum UnitError {
    /// The unit file (or a run file) could not be read.
    #[error(transparent)]
    Read(#[from] crate::load::LoadError),
    /// The file is not TOML of the unit file's keys.
    #[error("{path}: {message}")]
    Toml {
        /// The unit file.
        path: PathBuf,
        /// The TOML parser's message.
        message: String,
    },
    /// A value in the file is not valid (a unit, a kind, a step, a limit, ...).
    #[error("{path}: {message}")]
    Invalid {
        /// The unit file.
        path: PathBuf,
        /// What is wrong, for people.
        message: String,
    },
}

impl UnitError {
    /// The file the error is about: the unit file, or the run file it could not read.
    pub fn path(&self) -> &std::path::Path {
        match self {
            Self::Read(e) => e.path(),
            Self::Toml { path, .. } | Self::Invalid { path, .. } => path,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawUnit {
    name: Option<String>,
    dt: Option<f64>,
    time_column: Option<String>,
    temperature_column: Option<String>,
    #[serde(default)]
    ignore_gaps: bool,
    input: Option<String>,
    delimiter: Option<String>,
    decimal_comma: Option<bool>,
    header: Option<bool>,
    binary: Option<String>,
    /// The `sensor_msgs/Imu` topic of bag runs.
    topic: Option<String>,
    runs: Vec<steps::RawRun>,
    preprocess: Option<crate::preprocess::StepsText>,
    #[serde(rename = "channel")]
    channels: Vec<RawChannel>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawChannel {
    name: String,
    kind: String,
    column: ColumnKey,
    scale: Option<f64>,
    unit: Option<String>,
    #[serde(default)]
    limits: RawLimits,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum ColumnKey {
    Name(String),
    Number(u64),
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)] // the letters of the method
struct RawLimits {
    Q: Option<f64>,
    N: Option<f64>,
    B: Option<f64>,
    K: Option<f64>,
    R: Option<f64>,
    B_definition: Option<String>,
}

/// Reads and validates the unit file at `path`.
pub fn read_unit(path: &Path) -> Result<UnitSpec, UnitError> {
    let text = crate::load::read_settings_text(path, "unit file")?;
    parse_unit(&text, path)
}

/// Parses unit TOML `text`; `path` names it in errors and anchors the run files.
pub fn parse_unit(text: &str, path: &Path) -> Result<UnitSpec, UnitError> {
    let invalid = |message: String| UnitError::Invalid {
        path: path.to_path_buf(),
        message,
    };
    let raw: RawUnit = toml::from_str(text).map_err(|e| UnitError::Toml {
        path: path.to_path_buf(),
        message: e.to_string().trim_end().to_owned(),
    })?;
    raw.check_required().map_err(invalid)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let runs: Vec<PathBuf> = raw.runs.iter().map(|r| base.join(r.file())).collect();
    let (preprocess, run_preprocess) = raw.preprocessing().map_err(invalid)?;
    // Gaps are read on over where they are split or filled.
    let gap_mode = preprocess.gaps.is_some() || run_preprocess.iter().any(|p| p.gaps.is_some());
    #[cfg(feature = "bags")]
    let bags = raw.topic.is_some() || runs.iter().any(|r| crate::load::bag::is_bag(r));
    #[cfg(not(feature = "bags"))]
    let bags = false;
    let input = raw.sample_kind(bags).map_err(invalid)?;
    let delimiter = raw.text_delimiter().map_err(invalid)?;
    let format = raw.format(bags).map_err(invalid)?;
    raw.check_run_files(&runs, bags).map_err(invalid)?;
    let channels = validate::channels(raw.channels).map_err(invalid)?;
    Ok(UnitSpec {
        path: path.to_path_buf(),
        name: raw.name.unwrap_or_else(|| {
            path.file_stem()
                .map_or("unit".into(), |s| s.to_string_lossy().into_owned())
        }),
        dt_s: raw.dt,
        fallback_dt_s: None,
        input,
        format,
        text: TextOptions {
            delimiter,
            decimal_comma: raw.decimal_comma,
            header: raw.header,
            time_column: raw.time_column,
            temperature_column: raw.temperature_column,
            ignore_gaps: raw.ignore_gaps || gap_mode,
            max_line_bytes: None,
        },
        runs,
        channels,
        preprocess,
        run_preprocess,
    })
}

/// The unit of IMU bags opened without a unit file: the runs `runs`, the topic `topic` (or
/// each bag's only Imu topic), six channels (`gyro_x..z` in rad/s, `accel_x..z` in m/s^2) as
/// rates, read on over dropped messages.
#[cfg(feature = "bags")]
pub fn imu_unit(runs: &[PathBuf], topic: Option<String>) -> UnitSpec {
    use crate::load::bag::CHANNELS;
    let first = runs.first().cloned().unwrap_or_default();
    let stem = first
        .file_stem()
        .map_or("bag".into(), |s| s.to_string_lossy().into_owned());
    let channels = CHANNELS
        .iter()
        .map(|&c| {
            let gyro = c.starts_with("gyro");
            ChannelSpec {
                name: c.to_owned(),
                sensor: if gyro {
                    SensorKind::Gyro
                } else {
                    SensorKind::Accelerometer
                },
                column: c.to_owned(),
                scale: 1.0,
                unit: (if gyro { "rad/s" } else { "m/s^2" })
                    .parse()
                    .expect("known unit"),
                limits: [None; 5],
                bias_limit: BiasLimit::Coefficient,
            }
        })
        .collect();
    UnitSpec {
        path: first,
        name: if runs.len() > 1 {
            format!("{stem} (+{} runs)", runs.len() - 1)
        } else {
            stem
        },
        dt_s: None,
        fallback_dt_s: None,
        input: SampleKind::Rate,
        format: Format::Bag { topic },
        text: TextOptions {
            ignore_gaps: true,
            ..Default::default()
        },
        runs: runs.to_vec(),
        channels,
        preprocess: Preprocess::default(),
        run_preprocess: Vec::new(),
    }
}
