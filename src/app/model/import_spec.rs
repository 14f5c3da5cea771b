//! What the import dialog sets up for data files: the text layout, the sample interval, the
//! input kind and, per column, whether it is used, its name, sensor kind, scale, unit and
//! datasheet limits. It converts to the engine's [`UnitSpec`] (so the dialog and a unit
//! TOML are one model) and is guessed from the file's header and values.

use allan_core::preprocess::StepsText;
use std::path::PathBuf;

use allan_core::load::{Preview, TextOptions};
use allan_core::unit::{ChannelSpec, UnitSpec};
use allan_core::units::SensorKind;
use allan_core::{SampleKind, Term};
use serde::{Deserialize, Serialize};

use crate::app::model::rate::Rate;

/// Why files without a time column cannot be analysed yet.
pub const NO_INTERVAL: &str =
    "no time column: give the sample interval (dt in s or rate in Hz) before analysing";

/// Where the sample interval comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Interval {
    /// Each file's time column.
    TimeColumn,
    /// Typed (s), as dt or as a rate.
    Dt(f64),
    /// The default of Settings (s), confirmed in the dialog for files without a time column.
    SettingsDefault(f64),
    /// Not given yet: the files have no time column and nothing was typed or confirmed.
    Missing,
}

impl Interval {
    /// The interval given for every run (s); `None`: each file's time column (or none yet).
    pub fn given_s(self) -> Option<f64> {
        match self {
            Self::Dt(dt) | Self::SettingsDefault(dt) => Some(dt),
            Self::TimeColumn | Self::Missing => None,
        }
    }

    /// Where it comes from, for the data panel.
    pub fn origin(self) -> &'static str {
        match self {
            Self::TimeColumn => "from the time column",
            Self::Dt(_) => "typed in the import dialog",
            Self::SettingsDefault(_) => "the default of Settings",
            Self::Missing => "not given",
        }
    }
}

/// One column of the files.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImportColumn {
    /// The column as the file names it.
    pub column: String,
    pub used: bool,
    pub name: String,
    pub sensor: SensorKind,
    /// Physical units per sample value (1 for values already in `unit`).
    pub scale: f64,
    pub unit: Rate,
    /// Datasheet limits, report units, Q N B K R.
    pub limits: [Option<f64>; 5],
}

/// The import of data files as the runs of one unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImportSpec {
    pub files: Vec<PathBuf>,
    pub name: String,
    pub text: TextOptions,
    pub interval: Interval,
    pub input: SampleKind,
    pub columns: Vec<ImportColumn>,
    /// The preprocessing steps of every run (a unit file's `[preprocess]`).
    #[serde(default, skip_serializing_if = "StepsText::is_empty")]
    pub preprocess: StepsText,
}

impl ImportSpec {
    /// The unit it describes, or what is wrong with it.
    pub fn unit(&self) -> Result<UnitSpec, String> {
        let used: Vec<&ImportColumn> = self.columns.iter().filter(|c| c.used).collect();
        if used.is_empty() {
            return Err("no column is used".into());
        }
        if self.files.is_empty() {
            return Err("no file".into());
        }
        for (i, c) in used.iter().enumerate() {
            if c.name.trim().is_empty() {
                return Err(format!("column '{}' has no channel name", c.column));
            }
            if used[..i].iter().any(|o| o.name == c.name) {
                return Err(format!("the channel name '{}' is used twice", c.name));
            }
            if c.unit.sensor() != c.sensor {
                return Err(format!(
                    "{}: the unit {} is not a {}",
                    c.name,
                    c.unit.label(),
                    c.sensor.name()
                ));
            }
            if !(c.scale.is_finite() && c.scale != 0.0) {
                return Err(format!(
                    "{}: the scale must be a finite number other than 0",
                    c.name
                ));
            }
        }
        let dt_s = match self.interval {
            Interval::TimeColumn => None,
            Interval::Missing => return Err(NO_INTERVAL.into()),
            Interval::Dt(dt) | Interval::SettingsDefault(dt) if dt.is_finite() && dt > 0.0 => {
                Some(dt)
            }
            Interval::Dt(dt) | Interval::SettingsDefault(dt) => {
                return Err(format!("the sample interval {dt} s must be > 0"));
            }
        };
        let steps = self
            .preprocess
            .steps()
            .map_err(|e| format!("preprocessing: {e}"))?;
        let mut unit = UnitSpec {
            path: self.files[0].clone(),
            name: self.name.clone(),
            dt_s,
            fallback_dt_s: None,
            input: self.input,
            format: Default::default(),
            text: self.text.clone(),
            runs: self.files.clone(),
            preprocess: Default::default(),
            run_preprocess: Vec::new(),
            channels: used
                .iter()
                .map(|c| ChannelSpec {
                    name: c.name.trim().to_owned(),
                    sensor: c.sensor,
                    column: c.column.clone(),
                    scale: c.scale,
                    unit: c.unit.unit(),
                    limits: c.limits,
                    bias_limit: allan_core::unit::BiasLimit::Coefficient,
                })
                .collect(),
        };
        unit.set_steps_over(&steps);
        Ok(unit)
    }

    /// The key its choices are remembered by: the columns of the files.
    pub fn signature(preview: &Preview) -> String {
        preview.names.join("\u{1f}")
    }
}

/// The sensor kind a column's name suggests: `gx`, `gyro_x`, `wz`, `omega`, `rate` are
/// gyros; `ax`, `acc_y`, `accel`, `f_z` are accelerometers.
fn kind_from_name(name: &str) -> Option<SensorKind> {
    let n = name.to_ascii_lowercase();
    let n = n.trim();
    let axis = |prefix: &str| {
        n.strip_prefix(prefix).is_some_and(|r| {
            matches!(
                r.trim_start_matches(['_', ' ', '.']),
                "x" | "y" | "z" | "1" | "2" | "3"
            )
        })
    };
    if n.contains("gyr")
        || n.contains("omega")
        || n.starts_with("rate")
        || n.contains("angular")
        || ["g", "w"].iter().any(|p| axis(p))
    {
        Some(SensorKind::Gyro)
    } else if n.contains("acc") || ["a", "f"].iter().any(|p| axis(p)) {
        Some(SensorKind::Accelerometer)
    } else {
        None
    }
}

/// The unit a column's name says (`gx_dps`, `wz[rad/s]`, `az_g`, `ax (m/s^2)`).
fn unit_from_name(name: &str, sensor: SensorKind) -> Option<Rate> {
    let n = name.to_ascii_lowercase();
    match sensor {
        SensorKind::Gyro if n.contains("rad") => Some(Rate::RadPerS),
        SensorKind::Gyro if n.contains("dps") || n.contains("deg/s") => Some(Rate::DegPerS),
        SensorKind::Gyro if n.contains("deg/h") || n.contains("dph") => Some(Rate::DegPerH),
        SensorKind::Accelerometer if n.contains("m/s") || n.contains("mps") => Some(Rate::MPerS2),
        SensorKind::Accelerometer if n.contains("mg") => Some(Rate::MilliG),
        SensorKind::Accelerometer
            if n.ends_with("_g") || n.contains("[g]") || n.contains("(g)") =>
        {
            Some(Rate::G)
        }
        _ => None,
    }
}

/// A guess of the whole import from the first file's preview: every channel column used,
/// gyros and accelerometers from their names (else from their values: one near 1 g or
/// 9.8 m/s^2 is an accelerometer), units from the names or the values, one for each group
/// (an accelerometer group whose largest mean is near 1 reads g, near 9.8 m/s^2, near 1000
/// mg; a gyro group whose largest noise is below 0.01 reads rad/s, else deg/s, unless
/// `gyro_unit` is given), rate input (increments when every
/// value is a whole number), and the time column's interval when there is one (else the
/// interval is missing: the user gives it).
pub fn guess(files: Vec<PathBuf>, preview: &Preview, gyro_unit: Option<Rate>) -> ImportSpec {
    let kinds: Vec<SensorKind> = preview
        .columns
        .iter()
        .map(|c| {
            kind_from_name(&c.name).unwrap_or(
                if (0.5..1.5).contains(&c.mean.abs()) || (5.0..15.0).contains(&c.mean.abs()) {
                    SensorKind::Accelerometer
                } else {
                    SensorKind::Gyro
                },
            )
        })
        .collect();
    let accel_max = preview
        .columns
        .iter()
        .zip(&kinds)
        .filter(|(_, k)| **k == SensorKind::Accelerometer)
        .map(|(c, _)| c.mean.abs())
        .fold(0.0, f64::max);
    let accel_unit = if (5.0..15.0).contains(&accel_max) {
        Rate::MPerS2
    } else if (500.0..1500.0).contains(&accel_max) {
        Rate::MilliG
    } else {
        Rate::G
    };
    // One guess for all the gyros of a file, as for the accelerometers: from the noisiest
    // (a static gyro whose noise stays below 0.01 reads rad/s, else deg/s).
    let gyro_std = preview
        .columns
        .iter()
        .zip(&kinds)
        .filter(|(_, k)| **k == SensorKind::Gyro)
        .map(|(c, _)| c.std)
        .fold(0.0, f64::max);
    let gyro_by_value = match gyro_unit {
        Some(u) => u,
        None if gyro_std < 0.01 => Rate::RadPerS,
        None => Rate::DegPerS,
    };
    let integers = preview.columns.iter().all(|c| c.integers);
    let columns = preview
        .columns
        .iter()
        .zip(kinds)
        .map(|(c, sensor)| {
            let by_value = match sensor {
                SensorKind::Accelerometer => accel_unit,
                SensorKind::Gyro => gyro_by_value,
            };
            ImportColumn {
                column: c.name.clone(),
                used: true,
                name: c.name.clone(),
                sensor,
                scale: 1.0,
                unit: unit_from_name(&c.name, sensor).unwrap_or(by_value),
                limits: [None; 5],
            }
        })
        .collect();
    let name = files.first().and_then(|f| f.file_name()).map_or_else(
        || "data".into(),
        |n| {
            n.to_string_lossy()
                .trim_end_matches(".gz")
                .trim_end_matches(".csv")
                .trim_end_matches(".txt")
                .to_owned()
        },
    );
    ImportSpec {
        files,
        name,
        text: TextOptions::default(),
        interval: match &preview.time {
            Some(_) => Interval::TimeColumn,
            None => Interval::Missing,
        },
        input: if integers {
            SampleKind::Increments
        } else {
            SampleKind::Rate
        },
        columns,
        preprocess: StepsText::default(),
    }
}

/// Limits as typed, `N=0.15 B=3` (report units, any of Q N B K R, spaces or commas).
pub fn parse_limits(text: &str) -> Result<[Option<f64>; 5], String> {
    let mut out = [None; 5];
    for part in text.split([',', ' ', ';']).filter(|p| !p.trim().is_empty()) {
        let (k, v) = part
            .split_once('=')
            .ok_or_else(|| format!("'{part}': write LETTER=value, e.g. B=3"))?;
        let t = Term::ALL
            .into_iter()
            .find(|t| k.trim().eq_ignore_ascii_case(&t.letter().to_string()))
            .ok_or_else(|| format!("'{k}' is not one of Q N B K R"))?;
        let v: f64 = v
            .trim()
            .parse()
            .map_err(|_| format!("'{v}' is not a number"))?;
        if !(v.is_finite() && v > 0.0) {
            return Err(format!("{t} = {v} must be > 0"));
        }
        out[t.index()] = Some(v);
    }
    Ok(out)
}

/// Limits as `parse_limits` reads them.
pub fn format_limits(limits: &[Option<f64>; 5]) -> String {
    Term::ALL
        .iter()
        .zip(limits)
        .filter_map(|(t, l)| l.map(|l| format!("{t}={l}")))
        .collect::<Vec<_>>()
        .join(" ")
}

/// One source: what was opened and, for data files, how they were imported.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SessionSource {
    pub files: Vec<PathBuf>,
    pub import: Option<ImportSpec>,
    /// The window's preprocessing (sessions of before have none).
    #[serde(
        default,
        skip_serializing_if = "crate::app::model::steps::WindowSteps::is_empty"
    )]
    pub steps: crate::app::model::steps::WindowSteps,
}

#[cfg(test)]
#[path = "import_spec_tests.rs"]
mod tests;
