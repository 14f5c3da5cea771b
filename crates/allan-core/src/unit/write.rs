//! A unit description written as the TOML that [`super::read_unit`] reads, so that a unit
//! set up elsewhere (the window's import dialog) and the file are one model: reading the
//! written file gives the same [`UnitSpec`].

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::UnitSpec;
use super::steps::RawRun;
use crate::load::{Delimiter, Format};
use crate::model::Term;
use crate::preprocess::StepsText as RawSteps;
use crate::series::SampleKind;

/// Why a unit could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteUnitError {
    /// A run file whose path is not valid UTF-8, so TOML cannot hold it.
    #[error("{0}: the run file name is not valid UTF-8")]
    Path(PathBuf),
    /// The TOML serialiser's error.
    #[error("the unit could not be written as TOML: {0}")]
    Toml(String),
}

#[derive(Serialize)]
struct OutUnit {
    name: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    dt: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    time_column: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    temperature_column: Option<String>,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    ignore_gaps: bool,
    input: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    delimiter: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    decimal_comma: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    header: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    binary: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    topic: Option<String>,
    runs: Vec<RawRun>,
    #[serde(skip_serializing_if = "Option::is_none")]
    preprocess: Option<RawSteps>,
    #[serde(rename = "channel")]
    channels: Vec<OutChannel>,
}

#[derive(Serialize)]
struct OutChannel {
    name: String,
    kind: &'static str,
    column: String,
    scale: f64,
    unit: String,
    limits: std::collections::BTreeMap<String, toml::Value>,
}

/// `path` relative to `base` when it lies under it, else absolute.
fn relative(path: &Path, base: &Path) -> Result<String, WriteUnitError> {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let base = std::path::absolute(base).unwrap_or_else(|_| base.to_path_buf());
    let shown = abs
        .strip_prefix(&base)
        .map_or(abs.clone(), Path::to_path_buf);
    shown
        .to_str()
        .map(str::to_owned)
        .ok_or_else(|| WriteUnitError::Path(path.to_path_buf()))
}

/// The TOML text of `unit` for a file in the folder `base` (runs under it are written
/// relative to it).
pub fn to_toml(unit: &UnitSpec, base: &Path) -> Result<String, WriteUnitError> {
    let delimiter = unit.text.delimiter.map(|d| match d {
        Delimiter::Comma => "comma",
        Delimiter::Semicolon => "semicolon",
        Delimiter::Tab => "tab",
        Delimiter::Whitespace => "space",
    });
    let (binary, topic) = match &unit.format {
        Format::Text => (None, None),
        Format::Binary(b) => (Some(b.to_string()), None),
        #[cfg(feature = "bags")]
        Format::Bag { topic } => (None, topic.clone()),
    };
    let out = OutUnit {
        name: unit.name.clone(),
        dt: unit.dt_s,
        time_column: unit.text.time_column.clone(),
        temperature_column: unit.text.temperature_column.clone(),
        ignore_gaps: unit.text.ignore_gaps,
        input: match unit.input {
            SampleKind::Increments => "increments",
            SampleKind::Rate => "rate",
            SampleKind::Angle => "angle",
        },
        delimiter,
        decimal_comma: unit.text.decimal_comma,
        header: unit.text.header,
        binary,
        topic,
        runs: unit
            .runs
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let file = relative(r, base)?;
                Ok(match unit.run_preprocess.get(i).and_then(RawSteps::of) {
                    Some(steps) => RawRun::WithSteps {
                        file,
                        preprocess: Some(steps),
                    },
                    None => RawRun::File(file),
                })
            })
            .collect::<Result<_, WriteUnitError>>()?,
        preprocess: RawSteps::of(&unit.preprocess),
        channels: unit
            .channels
            .iter()
            .map(|c| OutChannel {
                name: c.name.clone(),
                kind: c.sensor.name(),
                column: c.column.clone(),
                scale: c.scale,
                unit: c.unit.label.clone(),
                limits: Term::ALL
                    .iter()
                    .zip(c.limits)
                    .filter_map(|(t, l)| l.map(|l| (t.to_string(), toml::Value::Float(l))))
                    .chain((c.bias_limit != super::BiasLimit::Coefficient).then(|| {
                        (
                            "B_definition".to_owned(),
                            toml::Value::String(c.bias_limit.as_str().into()),
                        )
                    }))
                    .collect(),
            })
            .collect(),
    };
    let body = toml::to_string(&out).map_err(|e| WriteUnitError::Toml(e.to_string()))?;
    Ok(format!(
        "# Unit description for `allan-studio report` and the window (written by Allan Studio).\n{body}"
    ))
}
