//! Session files: everything needed to reproduce the view — the settings (fit, analysis,
//! plot, bootstrap, defaults for data files) and every source with its import choices.
//! Paths under the session file's folder are written relative to it, so a session moved
//! to another machine with its data opens the same.

use std::path::{Path, PathBuf};

use allan_core::fit::FitOptions;
use serde::{Deserialize, Serialize};

use crate::app::model::import_spec::SessionSource;
use crate::app::model::settings::{AnalysisSettings, BiasJudge, PlotSettings, Rate, Settings};
use crate::app::model::source::Source;

/// The settings a session carries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SessionSettings {
    pub fit: FitOptions,
    pub analysis: AnalysisSettings,
    pub plot: PlotSettings,
    pub bootstrap: usize,
    pub file_dt_s: Option<f64>,
    pub file_unit: Option<Rate>,
    pub decimal_comma: bool,
    /// What the tables judge B limits against (sessions of before: as each unit says).
    #[serde(default)]
    pub bias_judge: BiasJudge,
}

impl SessionSettings {
    fn of(s: &Settings) -> Self {
        Self {
            fit: s.fit,
            analysis: s.analysis,
            plot: s.plot.clone(),
            bootstrap: s.bootstrap,
            file_dt_s: s.file_dt_s,
            file_unit: s.file_unit,
            decimal_comma: s.decimal_comma,
            bias_judge: s.bias_judge,
        }
    }

    /// Puts these settings in force.
    pub fn apply_to(&self, s: &mut Settings) {
        s.fit = self.fit;
        s.analysis = self.analysis;
        s.plot = self.plot.clone();
        s.bootstrap = self.bootstrap;
        s.file_dt_s = self.file_dt_s;
        s.file_unit = self.file_unit;
        s.decimal_comma = self.decimal_comma;
        s.bias_judge = self.bias_judge;
    }
}

#[derive(Debug, Serialize, Deserialize)]
pub struct Session {
    allan_studio_session: u32,
    pub settings: SessionSettings,
    pub sources: Vec<SessionSource>,
}

/// `f` applied to every path of `s`.
fn map_paths(s: &mut SessionSource, f: impl Fn(&Path) -> PathBuf) {
    s.files = s.files.iter().map(|p| f(p)).collect();
    if let Some(i) = &mut s.import {
        i.files = i.files.iter().map(|p| f(p)).collect();
    }
}

/// The session file (JSON) at `path` of the open sources and the settings.
pub fn session_text(
    sources: &[Source],
    settings: &Settings,
    path: &Path,
) -> Result<String, String> {
    let dir =
        std::path::absolute(path.parent().unwrap_or(Path::new("."))).map_err(|e| e.to_string())?;
    let sources = sources
        .iter()
        .map(|s| {
            let mut out = SessionSource {
                files: s.opened.clone(),
                import: s.import.clone(),
                steps: s.steps.clone(),
            };
            map_paths(&mut out, |p| {
                p.strip_prefix(&dir)
                    .map_or(p.to_path_buf(), Path::to_path_buf)
            });
            out
        })
        .collect();
    let file = Session {
        allan_studio_session: 2,
        settings: SessionSettings::of(settings),
        sources,
    };
    serde_json::to_string_pretty(&file).map_err(|e| e.to_string())
}

/// The session file at `path`, its paths made absolute.
pub fn read_session(path: &Path) -> Result<Session, String> {
    let text =
        allan_core::load::read_settings_text(path, "session file").map_err(|e| e.to_string())?;
    let mut s: Session = serde_json::from_str(&text)
        .map_err(|e| format!("{}: not an Allan Studio session file: {e}", path.display()))?;
    // Values the settings windows would refuse are refused here too (a damaged file).
    s.settings
        .fit
        .validate()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    if let Some(dt) = s.settings.file_dt_s
        && !(dt.is_finite() && dt > 0.0)
    {
        return Err(format!(
            "{}: the sample interval {dt} s must be > 0",
            path.display()
        ));
    }
    let dir =
        std::path::absolute(path.parent().unwrap_or(Path::new("."))).map_err(|e| e.to_string())?;
    for src in &mut s.sources {
        map_paths(src, |p| dir.join(p));
    }
    Ok(s)
}
