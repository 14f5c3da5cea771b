//! A run of a unit file's `runs`, with its own steps over the unit's `[preprocess]`
//! (`runs = ["a.csv", { file = "b.csv", preprocess = { trim_start = "30min" } }]`), and
//! the steps of a unit as they are changed (the CLI's flags, the window's fields) and applied.

use serde::{Deserialize, Serialize};

use super::UnitSpec;
use crate::preprocess::{Preprocess, Step, StepsText as RawSteps};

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

/// A run's own `[preprocess]` step that does not read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("run '{run}': preprocess: {step}")]
pub struct RunStepError {
    pub run: String,
    pub step: crate::preprocess::StepError,
}

impl RawRun {
    pub fn file(&self) -> &str {
        match self {
            Self::File(f) | Self::WithSteps { file: f, .. } => f,
        }
    }

    /// The run's own steps (none given: empty).
    pub fn steps(&self) -> Result<Preprocess, RunStepError> {
        match self {
            Self::WithSteps {
                preprocess: Some(s),
                file,
            } => s.steps().map_err(|step| RunStepError {
                run: file.clone(),
                step,
            }),
            _ => Ok(Preprocess::default()),
        }
    }
}

impl UnitSpec {
    /// `over`'s steps over the unit's and each run's own (each step given replaces
    /// theirs): the CLI's flags, the window's fields.
    pub fn set_steps_over(&mut self, over: &Preprocess) {
        self.preprocess = self.preprocess.overridden_by(over);
        for run in &mut self.run_preprocess {
            *run = run.overridden_by(over);
        }
        if over.gaps.is_some() {
            self.text.ignore_gaps = true;
        }
    }

    /// Takes `steps` out of the unit's steps and every run's own (a step the window
    /// removes from a unit file). Without a gap step the gaps are refused again (the
    /// unit's `ignore_gaps` set by its gap step is dropped with it).
    pub fn drop_steps(&mut self, steps: &[Step]) {
        for &s in steps {
            self.preprocess = self.preprocess.without(s);
            for run in &mut self.run_preprocess {
                *run = run.without(s);
            }
            if s == Step::Gaps {
                self.text.ignore_gaps = false;
            }
        }
    }

    /// The steps applied to run `run`: the unit's, each replaced by the run's own.
    pub fn steps(&self, run: usize) -> Preprocess {
        match self.run_preprocess.get(run) {
            Some(own) => self.preprocess.overridden_by(own),
            None => self.preprocess.clone(),
        }
    }
}
