//! What persists between launches (eframe storage, serde): typed settings only, no string
//! round trips. Transient state (jobs, edit buffers, errors) lives elsewhere.

use std::path::PathBuf;

use allan_core::fit::{FitMethod, FitOptions};
use allan_core::report::ReportOptions;
use allan_core::units::{RateUnit, SensorKind};
use allan_core::{AnalysisOptions, Estimator, TauGrid};
use serde::{Deserialize, Serialize};

use allan_report::figure::FigureOptions;
use allan_report::vio::{Axes, Target};

pub use crate::app::model::rate::Rate;
use allan_report::figure::Plotted;

/// Recent files kept.
const RECENT: usize = 10;

impl Settings {
    /// Puts `paths` first in the recent files.
    pub fn note_recent(&mut self, paths: &[PathBuf]) {
        for p in paths {
            self.recent.retain(|r| r != p);
            self.recent.insert(0, p.clone());
        }
        self.recent.truncate(RECENT);
    }

    pub fn report_options(&self) -> ReportOptions {
        ReportOptions {
            analysis: self.analysis.options(),
            fit: self.fit,
            methods: vec![self.fit.method, other_method(self.fit.method)],
            bootstrap: self.bootstrap,
        }
    }
}

/// The method shown beside `method` (table, residuals): LS beside MPO, else MPO.
pub fn other_method(method: FitMethod) -> FitMethod {
    match method {
        FitMethod::Mpo => FitMethod::Ls,
        _ => FitMethod::Mpo,
    }
}

/// The tau grid densities offered in the window (the CLI's `--taus`, less the lists).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum GridDensity {
    Octave,
    Decade,
    PerDecade(u32),
}

impl GridDensity {
    pub fn grid(self) -> TauGrid {
        match self {
            Self::Octave => TauGrid::Octave,
            Self::Decade => TauGrid::Decade,
            Self::PerDecade(n) => TauGrid::PerDecade(n),
        }
    }

    pub fn label(self) -> String {
        match self {
            Self::Octave => "octave (m = 2^k)".into(),
            Self::Decade => "decade (1, 2, 4 × 10^k)".into(),
            Self::PerDecade(n) => format!("{n} per decade"),
        }
    }
}

/// How the curves are computed; a change re-analyses every open unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct AnalysisSettings {
    pub estimator: Estimator,
    pub grid: GridDensity,
}

impl Default for AnalysisSettings {
    fn default() -> Self {
        Self {
            estimator: Estimator::Overlapping,
            grid: GridDensity::Octave,
        }
    }
}

impl AnalysisSettings {
    pub fn options(&self) -> AnalysisOptions {
        AnalysisOptions {
            estimator: self.estimator,
            grid: self.grid.grid(),
            ..Default::default()
        }
    }
}

/// How the curves are drawn.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlotSettings {
    pub quantity: Plotted,
    /// Rate unit the gyro curves are drawn in.
    pub gyro_unit: Rate,
    /// Rate unit the accelerometer curves are drawn in.
    pub accel_unit: Rate,
    pub show_terms: bool,
    pub show_tangents: bool,
    pub show_intervals: bool,
    /// A channel's runs, their mean, or both.
    pub runs: RunsDrawn,
}

/// What a channel with several runs is drawn as.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, strum::EnumIter)]
pub enum RunsDrawn {
    /// Every shown run.
    #[default]
    Each,
    /// The mean curve of the channel's runs, with its interval.
    Mean,
    /// The shown runs and their mean.
    EachAndMean,
}

impl RunsDrawn {
    pub fn label(self) -> &'static str {
        match self {
            Self::Each => "each run",
            Self::Mean => "mean of runs",
            Self::EachAndMean => "runs and mean",
        }
    }

    pub fn each(self) -> bool {
        self != Self::Mean
    }

    pub fn mean(self) -> bool {
        self != Self::Each
    }
}

impl Default for PlotSettings {
    fn default() -> Self {
        Self {
            quantity: Plotted::Variance,
            gyro_unit: Rate::DegPerH,
            accel_unit: Rate::MPerS2,
            show_terms: true,
            show_tangents: true,
            show_intervals: true,
            runs: RunsDrawn::Each,
        }
    }
}

impl PlotSettings {
    /// The unit curves of `sensor` are drawn in.
    pub fn rate(&self, sensor: SensorKind) -> Rate {
        match sensor {
            SensorKind::Gyro => self.gyro_unit,
            SensorKind::Accelerometer => self.accel_unit,
        }
    }

    /// [`Self::rate`] as the engine's unit.
    pub fn unit(&self, sensor: SensorKind) -> RateUnit {
        self.rate(sensor).unit()
    }
}

/// The central view.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum View {
    /// The visible curves overlaid, with fits, terms, tangents and residuals.
    Curves,
    /// One plot per channel of the first unit, runs overlaid.
    Compare,
    /// The samples of the selected channel in time.
    Raw,
    /// The selected channel's dynamic Allan deviation and halves check.
    Stationarity,
    /// The Welch PSD of the selected channel's rate.
    Spectrum,
}

/// Settings kept between launches.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Settings {
    pub dark: bool,
    /// How curves are fitted (the method drawn and judged); every change re-fits live.
    pub fit: FitOptions,
    pub analysis: AnalysisSettings,
    pub plot: PlotSettings,
    pub view: View,
    /// Most recent first (absolute paths).
    pub recent: Vec<PathBuf>,
    /// What was open at the last exit, reopened at launch when no file is given.
    pub last_session: Vec<crate::app::model::import_spec::SessionSource>,
    /// Sample interval of data files without a time column (s); `None`: they need one.
    pub file_dt_s: Option<f64>,
    /// The import dialog's first guess of the gyro columns' unit when the header does not
    /// name it (`None`: from the values).
    pub file_unit: Option<Rate>,
    /// Bootstrap refits per fit for the table's uncertainties (0: none).
    pub bootstrap: usize,
    /// CSV exports with `;` and decimal commas.
    pub decimal_comma: bool,
    /// The import dialog's choices, by the files' columns (most recent first).
    pub imports: Vec<(String, crate::app::model::import_spec::ImportSpec)>,
    /// Size and resolution of exported figures.
    pub figure: FigureOptions,
    /// What File > Export IMU config writes.
    pub vio: VioSettings,
    /// The targets a followed recording is judged by, e.g. `B=10% K=20%`.
    pub follow_targets: String,
    /// What the tables judge a B limit against.
    pub bias_judge: BiasJudge,
}

/// What the tables judge a bias-instability (B) limit against: as each unit says (its
/// `B_definition`, else the coefficient), or for every unit the fitted coefficient B or the
/// Allan deviation's minimum (what datasheets often call "in-run bias stability").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, strum::EnumIter)]
pub enum BiasJudge {
    #[default]
    AsUnit,
    Coefficient,
    DeviationMinimum,
}

impl BiasJudge {
    pub fn label(self) -> &'static str {
        match self {
            Self::AsUnit => "as the unit says",
            Self::Coefficient => "the fitted B",
            Self::DeviationMinimum => "the σ minimum",
        }
    }

    /// `spec` with every channel's B limit judged as chosen.
    pub fn apply(self, spec: &allan_core::unit::UnitSpec) -> allan_core::unit::UnitSpec {
        use allan_core::unit::BiasLimit;
        let mut out = spec.clone();
        let limit = match self {
            Self::AsUnit => return out,
            Self::Coefficient => BiasLimit::Coefficient,
            Self::DeviationMinimum => BiasLimit::DeviationMinimum,
        };
        for c in &mut out.channels {
            c.bias_limit = limit;
        }
        out
    }
}

/// The targets of a followed recording when none are set: B within 10 %, K within 20 %.
pub fn default_targets() -> Vec<(allan_core::Term, f64)> {
    allan_core::plan::DEFAULT_TARGETS.to_vec()
}

/// The IMU config export's target, axes rule and inflation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct VioSettings {
    pub target: Target,
    pub axes: Axes,
    pub inflate: f64,
    /// Which of the table's fits it is made from.
    pub runs: VioRuns,
}

/// The fits an IMU config is made from: the results table's, of every run or of one.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum VioRuns {
    /// The mean over the unit's runs (the table's mean).
    #[default]
    Mean,
    /// The run of the chosen curve.
    Chosen,
}

impl Default for VioSettings {
    fn default() -> Self {
        Self {
            target: Target::Kalibr,
            axes: Axes::Worst,
            inflate: 1.0,
            runs: VioRuns::Mean,
        }
    }
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            dark: true,
            fit: FitOptions::default(),
            analysis: AnalysisSettings::default(),
            plot: PlotSettings::default(),
            view: View::Curves,
            recent: Vec::new(),
            last_session: Vec::new(),
            file_dt_s: Some(0.004),
            file_unit: None,
            bootstrap: 40,
            decimal_comma: false,
            imports: Vec::new(),
            figure: FigureOptions::default(),
            vio: VioSettings::default(),
            follow_targets: allan_core::plan::targets_text(&allan_core::plan::DEFAULT_TARGETS),
            bias_judge: BiasJudge::AsUnit,
        }
    }
}
