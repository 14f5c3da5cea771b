//! The checks of [`super::parse_unit`], one concern each: the required fields, the steps,
//! the kind of samples, the text layout, the format, the run files and the channels. Each
//! gives back the message of the first problem it finds; the caller names the file.

use std::path::PathBuf;

use super::{BiasLimit, ChannelSpec, ColumnKey, RawChannel, RawLimits, RawUnit, steps};
use crate::load::{BinaryFormat, Delimiter, Format};
use crate::model::Term;
use crate::preprocess::Preprocess;
use crate::series::SampleKind;
use crate::units::{RateUnit, SensorKind};

impl RawUnit {
    /// Refuses a unit without runs or channels, and a `dt` that is not a number of seconds
    /// > 0 (or is missing where binary runs need it).
    pub(super) fn check_required(&self) -> Result<(), String> {
        if self.runs.is_empty() {
            return Err("'runs' lists no file".into());
        }
        if self.channels.is_empty() {
            return Err("no [[channel]] is described".into());
        }
        match self.dt {
            Some(dt) if !(dt.is_finite() && dt > 0.0) => {
                Err(format!("dt = {dt} must be a number of seconds > 0"))
            }
            None if self.time_column.is_none() && self.binary.is_some() => {
                Err("binary runs have no time column: give dt".into())
            }
            _ => Ok(()),
        }
    }

    /// The unit's `[preprocess]` steps, and each run's own (in the order of `runs`).
    pub(super) fn preprocessing(&self) -> Result<(Preprocess, Vec<Preprocess>), String> {
        let preprocess = match &self.preprocess {
            Some(s) => s.steps().map_err(|e| format!("[preprocess]: {e}"))?,
            None => Preprocess::default(),
        };
        let run_preprocess: Vec<Preprocess> = self
            .runs
            .iter()
            .map(steps::RawRun::steps)
            .collect::<Result<_, steps::RunStepError>>()
            .map_err(|e| e.to_string())?;
        Ok((preprocess, run_preprocess))
    }

    /// What the samples are: `input`, else rates for bags (their IMU messages are rates)
    /// and increments for other runs.
    pub(super) fn sample_kind(&self, bags: bool) -> Result<SampleKind, String> {
        match &self.input {
            Some(s) => s.parse::<SampleKind>().map_err(|e| e.to_string()),
            None if bags => Ok(SampleKind::Rate),
            None => Ok(SampleKind::default()),
        }
    }

    /// The text runs' `delimiter` (`None`: found from the file).
    pub(super) fn text_delimiter(&self) -> Result<Option<Delimiter>, String> {
        Ok(match self.delimiter.as_deref() {
            None => None,
            Some("comma") => Some(Delimiter::Comma),
            Some("semicolon") => Some(Delimiter::Semicolon),
            Some("tab") => Some(Delimiter::Tab),
            Some("space") => Some(Delimiter::Whitespace),
            Some(other) => {
                return Err(format!(
                    "delimiter '{other}' is not one of comma, semicolon, tab, space"
                ));
            }
        })
    }

    /// The format of the runs: `binary`, bags (never with `binary`), else text.
    pub(super) fn format(&self, bags: bool) -> Result<Format, String> {
        Ok(match &self.binary {
            Some(_) if bags => {
                return Err("'binary' and bag runs ('topic') exclude each other".into());
            }
            Some(b) => Format::Binary(b.parse::<BinaryFormat>().map_err(|e| e.to_string())?),
            #[cfg(feature = "bags")]
            None if bags => Format::Bag {
                topic: self.topic.clone(),
            },
            None => Format::Text,
        })
    }

    /// Refuses a run that is not a file (`resolved`: the runs against the TOML's folder; a
    /// ROS 2 bag may be a folder).
    pub(super) fn check_run_files(&self, resolved: &[PathBuf], bags: bool) -> Result<(), String> {
        for (r, resolved) in self.runs.iter().map(steps::RawRun::file).zip(resolved) {
            if !(resolved.is_file() || bags && resolved.is_dir()) {
                return Err(format!("run '{r}' ({}) is not a file", resolved.display()));
            }
        }
        Ok(())
    }
}

/// The channels validated in order; a name used twice is refused.
pub(super) fn channels(raw: Vec<RawChannel>) -> Result<Vec<ChannelSpec>, String> {
    let mut channels: Vec<ChannelSpec> = Vec::with_capacity(raw.len());
    for c in raw {
        if channels.iter().any(|o| o.name == c.name) {
            return Err(format!("channel '{}': the name is used twice", c.name));
        }
        channels.push(c.into_spec()?);
    }
    Ok(channels)
}

impl RawChannel {
    /// The channel validated (kind and unit, scale, column, limits); each message starts
    /// with the channel's name.
    fn into_spec(self) -> Result<ChannelSpec, String> {
        let at = |m: String| format!("channel '{}': {m}", self.name);
        let (sensor, unit) = sensor_and_unit(&self.kind, self.unit.as_deref()).map_err(at)?;
        let scale = self.scale.unwrap_or(1.0);
        if !(scale.is_finite() && scale != 0.0) {
            return Err(at(format!(
                "scale = {scale} must be a finite number other than 0"
            )));
        }
        let column = match self.column {
            ColumnKey::Name(n) => n,
            ColumnKey::Number(0) => return Err(at("column numbers start at 1".into())),
            ColumnKey::Number(n) => n.to_string(),
        };
        let (limits, bias_limit) = self.limits.validate().map_err(at)?;
        Ok(ChannelSpec {
            name: self.name,
            sensor,
            column,
            scale,
            unit,
            limits,
            bias_limit,
        })
    }
}

/// The sensor of `kind` and its rate unit: `unit`, else deg/s for a gyro and m/s^2 for an
/// accelerometer; a unit of the other sensor is refused.
fn sensor_and_unit(kind: &str, unit: Option<&str>) -> Result<(SensorKind, RateUnit), String> {
    let sensor = match kind.to_ascii_lowercase().as_str() {
        "gyro" => SensorKind::Gyro,
        "accelerometer" | "accel" => SensorKind::Accelerometer,
        other => return Err(format!("kind '{other}' is not gyro or accelerometer")),
    };
    let unit: RateUnit = match unit {
        Some(u) => u.parse().map_err(|e: crate::ParseError| e.to_string())?,
        None => (if sensor == SensorKind::Gyro {
            "deg/s"
        } else {
            "m/s^2"
        })
        .parse()
        .expect("known unit"),
    };
    if unit.sensor != sensor {
        let plural = |s: SensorKind| match s {
            SensorKind::Gyro => "gyros",
            SensorKind::Accelerometer => "accelerometers",
        };
        return Err(format!(
            "unit '{}' is for {}, not {}",
            unit.label,
            plural(unit.sensor),
            plural(sensor)
        ));
    }
    Ok((sensor, unit))
}

impl RawLimits {
    /// The limits in the order Q N B K R (each a number > 0 where given) and what the B
    /// limit bounds.
    fn validate(self) -> Result<([Option<f64>; 5], BiasLimit), String> {
        let limits = [self.Q, self.N, self.B, self.K, self.R];
        for (t, v) in Term::ALL.iter().zip(limits) {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return Err(format!("limit {t} = {v} must be a number > 0"));
            }
        }
        let bias_limit = match self.B_definition.as_deref() {
            None | Some("coefficient") => BiasLimit::Coefficient,
            Some("adev_min") => BiasLimit::DeviationMinimum,
            Some(other) => {
                return Err(format!(
                    "B_definition = \"{other}\" is not \"coefficient\" (the fitted B) or \"adev_min\" (the Allan deviation's minimum)"
                ));
            }
        };
        Ok((limits, bias_limit))
    }
}
