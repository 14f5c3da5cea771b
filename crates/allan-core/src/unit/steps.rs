//! A unit file's `[preprocess]` table, and a run's own (`runs = ["a.csv", { file =
//! "b.csv", preprocess = { trim_start = "30min" } }]`): the steps as the CLI's flags
//! write them, read into [`Preprocess`] and written back.

use serde::{Deserialize, Serialize};

use crate::preprocess::Preprocess;

/// The steps as text, each optional.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSteps {
    #[serde(skip_serializing_if = "Option::is_none")]
    trim_start: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    trim_end: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    outliers: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    detrend: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    average: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    gaps: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    temp_comp: Option<String>,
}

fn parsed<T: std::str::FromStr>(key: &str, value: Option<&String>) -> Result<Option<T>, String>
where
    T::Err: std::fmt::Display,
{
    value
        .map(|v| v.parse::<T>().map_err(|e| format!("{key} = \"{v}\": {e}")))
        .transpose()
}

impl RawSteps {
    /// The steps, or the first one that does not read (with its key).
    pub fn steps(&self) -> Result<Preprocess, String> {
        if self.average == Some(0) {
            return Err("average = 0: the averaging factor must be at least 1".into());
        }
        Ok(Preprocess {
            trim_start: parsed("trim_start", self.trim_start.as_ref())?,
            trim_end: parsed("trim_end", self.trim_end.as_ref())?,
            outliers: parsed("outliers", self.outliers.as_ref())?,
            detrend: parsed("detrend", self.detrend.as_ref())?,
            average: self.average,
            gaps: parsed("gaps", self.gaps.as_ref())?,
            temp_comp: parsed("temp_comp", self.temp_comp.as_ref())?,
        })
    }

    /// `p` as it is written (`None` for no step).
    pub fn of(p: &Preprocess) -> Option<Self> {
        (!p.is_empty()).then(|| Self {
            trim_start: p.trim_start.map(|s| s.to_string()),
            trim_end: p.trim_end.map(|s| s.to_string()),
            outliers: p.outliers.map(|o| o.to_string()),
            detrend: p.detrend.map(|d| d.to_string()),
            average: p.average,
            gaps: p.gaps.map(|g| g.to_string()),
            temp_comp: p.temp_comp.map(|t| t.to_string()),
        })
    }
}

/// A run of `runs`: a file, or a file with its own steps (over the unit's).
#[derive(Debug, Deserialize, Serialize)]
#[serde(untagged)]
pub(super) enum RawRun {
    File(String),
    WithSteps {
        file: String,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        preprocess: Option<RawSteps>,
    },
}

impl RawRun {
    pub fn file(&self) -> &str {
        match self {
            Self::File(f) | Self::WithSteps { file: f, .. } => f,
        }
    }

    /// The run's own steps (none given: empty).
    pub fn steps(&self) -> Result<Preprocess, String> {
        match self {
            Self::WithSteps {
                preprocess: Some(s),
                file,
            } => s
                .steps()
                .map_err(|e| format!("run '{file}': preprocess: {e}")),
            _ => Ok(Preprocess::default()),
        }
    }
}
