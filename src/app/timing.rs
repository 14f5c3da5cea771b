//! `--timing`: when, after the process started, the window first showed each stage of the
//! analysis (drawn, not merely computed), printed once each to stderr.

use std::sync::OnceLock;
use std::time::Instant;

use crate::app::model::Model;
use crate::app::views::curves::shown_ids;

static LAUNCH: OnceLock<Instant> = OnceLock::new();

/// Notes the process start (first thing `main` does).
pub fn mark_launch() {
    LAUNCH.get_or_init(Instant::now);
}

/// Seconds since [`mark_launch`] (or since the first call).
pub fn since_launch_s() -> f64 {
    LAUNCH.get_or_init(Instant::now).elapsed().as_secs_f64()
}

/// What the window has shown, in the order they usually come.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The first frame.
    Window,
    /// One shown curve with its fit.
    FirstCurve,
    /// Every shown curve with its fit.
    Curves,
    /// Every opened unit's report table with its values (uncertainties may follow).
    TableValues,
    /// Every opened unit's report table, complete.
    Table,
}

impl Stage {
    const ALL: [Self; 5] = [
        Self::Window,
        Self::FirstCurve,
        Self::Curves,
        Self::TableValues,
        Self::Table,
    ];

    fn label(self) -> &'static str {
        match self {
            Self::Window => "window drawn",
            Self::FirstCurve => "first curve with its fit drawn",
            Self::Curves => "every shown curve with its fit drawn",
            Self::TableValues => "report table's values drawn",
            Self::Table => "report table drawn with its uncertainties",
        }
    }
}

/// The stages reached so far, with their times.
#[derive(Debug, Default)]
pub struct Timing {
    /// Whether to print them (`--timing`).
    pub print: bool,
    pub reached: Vec<(Stage, f64)>,
}

impl Timing {
    /// Notes the stages `model` shows after a frame was drawn from it.
    pub fn frame_drawn(&mut self, model: &Model) {
        for stage in Stage::ALL {
            if !self.reached.iter().any(|(s, _)| *s == stage) && shows(model, stage) {
                let at_s = since_launch_s();
                if self.print {
                    eprintln!("timing: {} at {at_s:.2} s", stage.label());
                }
                self.reached.push((stage, at_s));
            }
        }
    }
}

/// Whether `model`, as drawn, shows `stage`.
fn shows(model: &Model, stage: Stage) -> bool {
    let fitted = |id: &crate::app::model::keys::CurveId| {
        model
            .sources
            .iter()
            .find(|s| s.id == id.source)
            .is_some_and(|s| {
                s.curve(id.run, id.channel).is_some() && s.fits(id.run, id.channel).is_some()
            })
    };
    let ids = shown_ids(model);
    match stage {
        Stage::Window => true,
        Stage::FirstCurve => ids.iter().any(fitted),
        Stage::Curves => !ids.is_empty() && ids.iter().all(fitted),
        Stage::TableValues => {
            !model.sources.is_empty() && model.sources.iter().all(|s| s.report_ok().is_some())
        }
        Stage::Table => {
            !model.sources.is_empty()
                && model
                    .sources
                    .iter()
                    .all(|s| s.report_ok().is_some() && !s.provisional)
        }
    }
}
