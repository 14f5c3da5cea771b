//! What the window holds: the open sources with their curves and fits, the running jobs,
//! the errors shown, and the settings that persist between launches.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use allan_core::fit::{Fit, FitMethod};
use allan_core::report::Report;
use allan_core::{AllanVariance, TermSet};
use allan_worker::{JobHandle, JobId, LoadedUnit, Worker};
use serde::{Deserialize, Serialize};

/// One opened unit (a unit file, or data files taken as the runs of one unit).
pub struct Source {
    pub id: u64,
    /// What was opened, to reopen it (a unit file, or the data files).
    pub opened: Vec<PathBuf>,
    pub unit: Arc<LoadedUnit>,
    /// `visible[channel][run]`.
    pub visible: Vec<Vec<bool>>,
    /// `fits[(run, channel)]`: the fits in [`FitMethod::ALL`] order, or why they failed.
    pub fits: HashMap<(usize, usize), Result<Vec<Fit>, String>>,
    /// The report table (run means, bootstrap uncertainties, limits) for the settings of
    /// `report_for`.
    pub report: Option<Result<Report, String>>,
    pub report_for: Option<FitSettings>,
}

impl Source {
    pub fn name(&self) -> &str {
        &self.unit.spec.name
    }

    pub fn curve(&self, run: usize, channel: usize) -> &AllanVariance {
        &self.unit.runs[run].channels[channel].curve
    }

    /// The fit of `(run, channel)` by `method`, when there is one.
    pub fn fit(&self, run: usize, channel: usize, method: FitMethod) -> Option<&Fit> {
        let i = FitMethod::ALL.iter().position(|&m| m == method)?;
        self.fits.get(&(run, channel))?.as_ref().ok()?.get(i)
    }

    /// A short name of a run: its file name without `.gz`, `.csv`, `.txt` or `.dat`.
    pub fn run_name(&self, run: usize) -> String {
        let mut name = self.unit.spec.runs[run]
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| format!("run {}", run + 1));
        for ext in [".gz", ".csv", ".txt", ".dat"] {
            if name.len() > ext.len() && name.to_ascii_lowercase().ends_with(ext) {
                name.truncate(name.len() - ext.len());
            }
        }
        name
    }
}

/// What a running job is for.
#[derive(Debug, Clone, PartialEq)]
pub enum JobKind {
    Open(Vec<PathBuf>),
    Fit {
        source: u64,
        run: usize,
        channel: usize,
    },
    Report {
        source: u64,
    },
}

/// A job in flight, with its last progress.
pub struct Job {
    pub handle: JobHandle,
    pub kind: JobKind,
    /// The fit settings when the job was submitted (what a report was computed for).
    pub fit: FitSettings,
    pub stage: String,
    pub fraction: f32,
}

/// How curves are fitted; every change re-fits live.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitSettings {
    /// The method drawn and judged against the limits ("mpo", "ls", "wls").
    pub method: String,
    /// Letters of the terms fitted.
    pub terms: String,
    /// Eq. (1) bound: points with a larger relative error are not fitted.
    pub max_error: f64,
    /// Only points with tau in this range (s) are fitted.
    pub tau_range: Option<(f64, f64)>,
}

/// `FitSettings` holds strings for persistence; these read them.
impl FitSettings {
    pub fn method(&self) -> FitMethod {
        self.method.parse().unwrap_or(FitMethod::Mpo)
    }
    pub fn terms(&self) -> TermSet {
        self.terms.parse().unwrap_or(TermSet::ALL)
    }
    /// The method shown beside the chosen one in the table: LS beside MPO, else MPO.
    pub fn other_method(&self) -> FitMethod {
        match self.method() {
            FitMethod::Mpo => FitMethod::Ls,
            _ => FitMethod::Mpo,
        }
    }
}

impl Default for FitSettings {
    fn default() -> Self {
        Self {
            method: "mpo".into(),
            terms: "QNB".into(),
            max_error: 0.1,
            tau_range: None,
        }
    }
}

/// The central view.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum View {
    /// The visible curves overlaid, with fits, terms, tangents and residuals.
    Curves,
    /// One small plot per channel of the first source, linked axes, runs overlaid.
    Grid,
    /// The samples of the selected channel in time.
    Raw,
}

/// Settings kept between launches (eframe storage).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    pub dark: bool,
    /// Plot sigma instead of sigma^2.
    pub sigma: bool,
    pub fit: FitSettings,
    pub view: View,
    /// Most recent first.
    pub recent: Vec<PathBuf>,
    /// What was open at the last exit, reopened at launch when no file is given.
    pub session: Vec<Vec<PathBuf>>,
    /// Sample interval of data files without a time column (s).
    pub file_dt_s: f64,
    /// Rate unit assumed for data files.
    pub file_unit: String,
    /// Bootstrap refits per fit for the table's uncertainties.
    pub bootstrap: usize,
    /// CSV exports with `;` and decimal commas.
    pub decimal_comma: bool,
    /// Draw the term lines and tangents.
    pub show_terms: bool,
    pub show_tangents: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            dark: true,
            sigma: false,
            fit: FitSettings::default(),
            view: View::Curves,
            recent: Vec::new(),
            session: Vec::new(),
            file_dt_s: 0.004,
            file_unit: "deg/s".into(),
            bootstrap: 40,
            decimal_comma: false,
            show_terms: true,
            show_tangents: true,
        }
    }
}

/// A message in the error panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Notice {
    pub text: String,
}

/// Everything the window shows and does; `ui` draws it, `logic` applies events and
/// commands.
pub struct AppState {
    pub worker: Worker,
    pub sources: Vec<Source>,
    pub jobs: HashMap<JobId, Job>,
    pub errors: Vec<Notice>,
    pub settings: Settings,
    /// The channel shown in the raw view: (source, channel, run).
    pub selected: Option<(u64, usize, usize)>,
    pub next_source: u64,
    pub commands: Vec<super::Command>,
    /// Where a PNG of the window goes once the analysis is shown (then the app exits).
    pub screenshot: Option<PathBuf>,
    /// A plot PNG asked for: the file, written from the next screenshot.
    pub plot_png: Option<PathBuf>,
    /// The curves plot's rectangle in the last frame (points), to crop a plot PNG.
    pub plot_rect: Option<egui::Rect>,
    /// How long the last `ui` took (ms): the debug overlay in the status bar.
    pub frame_ms: f32,
    /// A status line (exports written and the like).
    pub status: String,
    /// The screenshot the integration hands back, and whether one was asked for.
    pub shot: Arc<std::sync::Mutex<Option<Arc<egui::ColorImage>>>>,
    pub shot_pending: bool,
    /// Frames drawn since every job finished (a screenshot waits for a few).
    pub frames_ready: u32,
}

impl AppState {
    pub fn new(settings: Settings) -> Self {
        Self {
            worker: Worker::new(0, 4096),
            sources: Vec::new(),
            jobs: HashMap::new(),
            errors: Vec::new(),
            settings,
            selected: None,
            next_source: 1,
            commands: Vec::new(),
            screenshot: None,
            plot_png: None,
            plot_rect: None,
            frame_ms: 0.0,
            status: String::new(),
            shot: Arc::default(),
            shot_pending: false,
            frames_ready: 0,
        }
    }

    /// Whether any job is still running.
    pub fn busy(&self) -> bool {
        !self.jobs.is_empty()
    }

    pub fn source(&self, id: u64) -> Option<&Source> {
        self.sources.iter().find(|s| s.id == id)
    }

    pub fn source_mut(&mut self, id: u64) -> Option<&mut Source> {
        self.sources.iter_mut().find(|s| s.id == id)
    }
}
