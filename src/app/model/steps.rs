//! The window's preprocessing of a source: the steps typed over the unit's own (some of
//! those taken out), or (a unit overlaid "as read") none of the unit file's.

use allan_core::preprocess::{Preprocess, Step, StepsText};
use allan_core::unit::UnitSpec;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct WindowSteps {
    /// The steps typed, over the unit's own.
    #[serde(flatten)]
    pub typed: StepsText,
    /// The unit file's steps taken out (their fields emptied in the window).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub off: Vec<Step>,
    /// The unit file's own steps left out: the source shows the runs as read (beside the
    /// same unit preprocessed), save what is typed.
    pub as_read: bool,
}

impl WindowSteps {
    /// Whether nothing is asked of the window (a session leaves it out).
    pub fn is_empty(&self) -> bool {
        *self == Self::default()
    }

    /// What it does to a unit, checked (the first step that does not read).
    pub fn adjuster(&self) -> Result<impl FnOnce(&mut UnitSpec) + Send + 'static, String> {
        let steps: Preprocess = self.typed.steps()?;
        let as_read = self.as_read;
        let off = self.off.clone();
        Ok(move |spec: &mut UnitSpec| {
            spec.drop_steps(&off);
            if as_read {
                spec.preprocess = Preprocess::default();
                spec.run_preprocess.clear();
                spec.name = format!("{} (as read)", spec.name);
            }
            spec.set_steps_over(&steps);
        })
    }
}
