//! The steps as text: what a unit file's `[preprocess]`, a session and the window's
//! fields hold, read into [`Preprocess`] and written back.

use serde::{Deserialize, Serialize};

use super::spec::{Preprocess, PreprocessError};

/// The steps as text, each optional, as the CLI's flags and a unit file's `[preprocess]`
/// write them (`trim_start = "10min"`, `outliers = "mad:6"`, `average = 4`): what a unit
/// file, a session and the window's fields hold.
#[derive(Debug, Clone, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct StepsText {
    /// How much to cut at the start, as [`Span`](super::Span) reads it (`10min`, `5000samples`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trim_start: Option<String>,
    /// How much to cut at the end, as a span (`600s`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trim_end: Option<String>,
    /// The outlier test (`mad:6`, `mad:6:2000:split`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub outliers: Option<String>,
    /// The drift to remove (`linear`, `quadratic`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub detrend: Option<String>,
    /// The averaging factor (samples per group).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub average: Option<usize>,
    /// What to do at gaps (`split`, `fill`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gaps: Option<String>,
    /// The temperature compensation (`linear`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub temp_comp: Option<String>,
}

impl std::fmt::Display for StepsText {
    /// As a unit file's keys, in the order the steps apply: `trim_start = 10min, outliers
    /// = mad:6` (`none` for no step).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let average = self.average.map(|a| a.to_string());
        let keys = [
            ("trim_start", &self.trim_start),
            ("trim_end", &self.trim_end),
            ("outliers", &self.outliers),
            ("gaps", &self.gaps),
            ("temp_comp", &self.temp_comp),
            ("detrend", &self.detrend),
            ("average", &average),
        ];
        let set: Vec<String> = keys
            .iter()
            .filter_map(|(k, v)| v.as_ref().map(|v| format!("{k} = {v}")))
            .collect();
        if set.is_empty() {
            f.write_str("none")
        } else {
            f.write_str(&set.join(", "))
        }
    }
}

/// A step of [`StepsText`] that does not read: its key, the text and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key} = \"{value}\": {reason}")]
pub struct StepError {
    /// The step's key, as in a unit file (`trim_start`, `outliers`, ...).
    pub key: &'static str,
    /// The text given for it.
    pub value: String,
    /// Why it does not read.
    pub reason: PreprocessError,
}

/// The `StepError` as text, for the window's messages.
impl From<StepError> for String {
    fn from(e: StepError) -> Self {
        e.to_string()
    }
}

fn parsed<T: std::str::FromStr>(
    key: &'static str,
    value: Option<&String>,
) -> Result<Option<T>, StepError>
where
    T::Err: Into<PreprocessError>,
{
    value
        .map(|v| {
            v.parse::<T>().map_err(|e| StepError {
                key,
                value: v.clone(),
                reason: e.into(),
            })
        })
        .transpose()
}

impl StepsText {
    /// Whether no step is written.
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// The steps, or the first one that does not read (with its key).
    pub fn steps(&self) -> Result<Preprocess, StepError> {
        if self.average == Some(0) {
            return Err(StepError {
                key: "average",
                value: "0".into(),
                reason: PreprocessError::AverageZero,
            });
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
