//! A run of a unit file's `runs`, with its own steps over the unit's `[preprocess]`
//! (`runs = ["a.csv", { file = "b.csv", preprocess = { trim_start = "30min" } }]`).

use serde::{Deserialize, Serialize};

use crate::preprocess::{Preprocess, StepsText as RawSteps};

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
