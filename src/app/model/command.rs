//! What the user can do: [`UICommand`], the one table of actions (label, tooltip, shortcut)
//! behind menus, buttons and keys; [`Command`], the model's changes, applied after a frame.

use std::path::PathBuf;

use allan_core::fit::FitMethod;
use egui::{Key, KeyboardShortcut, Modifiers};

use allan_core::fit::FitOptions;

use crate::app::model::keys::CurveId;
use crate::app::model::settings::{AnalysisSettings, PlotSettings, Settings, View};

/// A change of the model.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Open unit files, data files or a session file.
    Open(Vec<PathBuf>),
    Close(u64),
    /// Open data files as the import dialog set them up; `replace`: the source re-analysed.
    Import {
        spec: crate::app::model::import_spec::ImportSpec,
        replace: Option<u64>,
    },
    /// Write the import as a unit TOML.
    SaveUnitFile {
        spec: crate::app::model::import_spec::ImportSpec,
        path: PathBuf,
    },
    /// Ask where to save the import as a unit TOML (the window's file dialog).
    ChooseUnitFile(Box<crate::app::model::import_spec::ImportSpec>),
    /// Opens a source as it was open before (data files with their import choices, no
    /// dialog): the last session at launch.
    Reopen(crate::app::model::import_spec::SessionSource),
    /// Close the import dialog, opening nothing.
    CancelImport,
    /// Preview a recording still being written for the import dialog, to follow it.
    FollowFile(PathBuf),
    /// Follow a recording as the import dialog set it up (one file).
    Follow(crate::app::model::import_spec::ImportSpec),
    /// Stop following a unit's recording (its file is analysed once more, whole).
    StopFollowing(u64),
    /// The targets of followed recordings, e.g. `B=10% K=20%`.
    SetTargets(String),
    /// Read the import dialog's files again (on the worker) with a layout the user chose.
    RereadImport {
        request: u64,
        files: Vec<PathBuf>,
        text: allan_core::load::TextOptions,
    },
    /// Open the import dialog on a source's files and choices ("edit import").
    EditImport(u64),
    /// Compute the stationarity of a curve's run (the stationarity view looks at it).
    Stationarity(CurveId),
    /// Open a source's files again beside it with none of the unit file's steps (the
    /// curves before and after preprocessing overlaid).
    OverlayAsRead(u64),
    /// Analyse a source again with the window's preprocessing: the steps `typed` over its
    /// own, those `off` taken out of them.
    SetSteps {
        source: u64,
        typed: allan_core::preprocess::StepsText,
        off: Vec<allan_core::preprocess::Step>,
    },
    SetFit(FitOptions),
    SetMethod(FitMethod),
    SetAnalysis(AnalysisSettings),
    SetPlot(PlotSettings),
    SetBootstrap(usize),
    /// What the tables judge B limits against.
    SetBiasJudge(crate::app::model::settings::BiasJudge),
    SetFileDefaults {
        dt_s: Option<f64>,
        unit: Option<crate::app::model::settings::Rate>,
    },
    SetDecimalComma(bool),
    SetView(View),
    ToggleTheme,
    /// Show or hide curves.
    SetVisible(Vec<(CurveId, bool)>),
    /// The curve the term lines, tangents and raw view belong to.
    Select(CurveId),
    DismissError(usize),
    /// Cancels a running job (a load: the channels it showed go with it).
    CancelJob(allan_worker::JobId),
    /// Write the report table: Markdown (paper layout) or CSV (long layout).
    ExportTable {
        path: PathBuf,
        markdown: bool,
    },
    /// Write the shown curves' points (CSV).
    ExportCurves(PathBuf),
    /// Write the selected channel's spectrum (CSV).
    ExportSpectrum(PathBuf),
    /// Write the plot of the view (curves, or the compare grid) as a figure: SVG or PNG
    /// by the extension.
    ExportPlot(PathBuf),
    /// Write the one-file HTML report of the chosen curve's unit.
    ExportReport(PathBuf),
    /// Size and resolution of exported figures.
    SetFigure(allan_report::figure::FigureOptions),
    /// Write the IMU noise block of a VIO config (the target of the settings).
    ExportImuConfig(PathBuf),
    /// The IMU config export's settings.
    SetVio(crate::app::model::settings::VioSettings),
    /// Open ROS bags as the runs of one IMU unit, reading `topic`.
    OpenBags {
        paths: Vec<PathBuf>,
        topic: String,
    },
    /// Close the bag dialog without opening.
    CancelBags,
    SaveSession(PathBuf),
    /// A message for the status line.
    Status(String),
}

/// What a changed setting asks of the model beyond keeping it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Effect {
    Nothing,
    /// Fit every curve again (the fit options changed).
    Refit,
    /// Build the tables again from the fits there are (the method or bootstrap changed).
    Retable,
    /// Analyse every source again (the estimator or tau grid changed).
    Reanalyse,
}

impl Command {
    /// Whether it exports computed results (tables, curves, spectra, figures, reports, IMU
    /// configs): it waits till nothing shown is computed, to write the settings in force.
    pub fn exports_results(&self) -> bool {
        matches!(
            self,
            Self::ExportTable { .. }
                | Self::ExportCurves(_)
                | Self::ExportSpectrum(_)
                | Self::ExportPlot(_)
                | Self::ExportReport(_)
                | Self::ExportImuConfig(_)
        )
    }

    /// Applies a command that changes settings only, and says what else the change asks
    /// for (nothing when the value is the one set already); `None` for any other command.
    pub fn apply_to(&self, settings: &mut Settings) -> Option<Effect> {
        fn set<T: PartialEq + Clone>(field: &mut T, value: &T, effect: Effect) -> Effect {
            if field == value {
                return Effect::Nothing;
            }
            *field = value.clone();
            effect
        }
        let s = settings;
        Some(match self {
            Self::SetFit(f) => set(&mut s.fit, f, Effect::Refit),
            // The drawn fits exist for every method; the table compares another pair.
            Self::SetMethod(m) => set(&mut s.fit.method, m, Effect::Retable),
            Self::SetBootstrap(n) => set(&mut s.bootstrap, n, Effect::Retable),
            Self::SetBiasJudge(j) => set(&mut s.bias_judge, j, Effect::Retable),
            Self::SetAnalysis(a) => set(&mut s.analysis, a, Effect::Reanalyse),
            Self::SetPlot(p) => set(&mut s.plot, p, Effect::Nothing),
            Self::SetFileDefaults { dt_s, unit } => {
                s.file_dt_s = *dt_s;
                s.file_unit = *unit;
                Effect::Nothing
            }
            Self::SetDecimalComma(on) => set(&mut s.decimal_comma, on, Effect::Nothing),
            Self::SetView(v) => set(&mut s.view, v, Effect::Nothing),
            Self::ToggleTheme => {
                s.dark = !s.dark;
                Effect::Nothing
            }
            Self::SetFigure(f) => set(&mut s.figure, f, Effect::Nothing),
            Self::SetVio(v) => set(&mut s.vio, v, Effect::Nothing),
            _ => return None,
        })
    }
}

/// A user action as the menus, buttons and keys offer it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, strum::EnumIter)]
pub enum UICommand {
    Open,
    Follow,
    ExportTable,
    ExportCurves,
    ExportPlot,
    ExportReport,
    ExportImuConfig,
    SaveSession,
    Settings,
    ToggleTheme,
    MethodMpo,
    MethodLs,
    MethodWls,
    ViewCurves,
    ViewCompare,
    ViewRaw,
    ViewStationarity,
    ViewSpectrum,
    ExportSpectrum,
    Planner,
    ResetPlot,
    Quit,
}

impl UICommand {
    /// Label and tooltip.
    pub fn text(self) -> (&'static str, &'static str) {
        match self {
            Self::Open => (
                "Open…",
                "Open unit files (.toml), data files (each a run of one unit) or a session (.json)",
            ),
            Self::Follow => (
                "Follow a recording…",
                "Analyse a data file a logger is still writing: its curves, fits, spectrum and table update as rows arrive, with the time each target still needs",
            ),
            Self::ExportTable => (
                "Export table…",
                "Write the results table: .csv (one row per channel, run, method and characteristic) or .md (the paper's layout)",
            ),
            Self::ExportCurves => (
                "Export curve data…",
                "Write the shown curves' points as CSV: tau, m, sigma^2, sigma, interval, eq. (1) error, used by the fit, residual of each method",
            ),
            Self::ExportPlot => (
                "Export figure…",
                "Write the plot of this view (curves, or the compare grid) for print: .svg (vector) or .png at the size and resolution of Settings > Figures",
            ),
            Self::ExportReport => (
                "Export report (HTML)…",
                "Write one self-contained HTML file: the runs (size, SHA-256), the settings, the tables, MPO against LS, a figure per channel; prints to PDF from a browser",
            ),
            Self::ExportImuConfig => (
                "Export IMU config (VIO)…",
                "Write the noise block of a visual-inertial estimator's config (Kalibr, OpenVINS, VINS, ORB-SLAM3: Settings) from the MPO fits of the chosen unit's 3 gyro and 3 accelerometer channels, in SI units, continuous-time",
            ),
            Self::SaveSession => (
                "Save session…",
                "Write the list of open units and files, to reopen them later",
            ),
            Self::Settings => (
                "Settings…",
                "Data files without a unit file (sample interval, rate unit), bootstrap refits, CSV format",
            ),
            Self::ToggleTheme => (
                "Dark / light theme",
                "Switch between the dark and the light theme",
            ),
            Self::MethodMpo => (
                "MPO",
                "Multi-parameter optimisation (the method's own fit): minimises the sum of absolute ln residuals |ln σ² − ln p²| over the fitted points, coefficients ≥ 0",
            ),
            Self::MethodLs => (
                "LS",
                "IEEE 952 least squares on σ²: minimises Σ (σ² − p²)², coefficients ≥ 0 (NNLS)",
            ),
            Self::MethodWls => (
                "WLS",
                "Least squares of the relative residuals: minimises Σ (1 − p²/σ²)², coefficients ≥ 0 (NNLS)",
            ),
            Self::ViewCurves => (
                "Curves",
                "The visible curves overlaid, with fit, terms, tangents and residuals",
            ),
            Self::ViewCompare => (
                "Compare",
                "One plot per channel of the first unit, runs overlaid",
            ),
            Self::ViewRaw => (
                "Raw",
                "The selected channel's samples in time (min/max envelope)",
            ),
            Self::ViewStationarity => (
                "Stationarity",
                "The selected channel's Allan deviation over a sliding window (time × τ map) and its two halves compared: a warm-up or a change of regime shows at a glance",
            ),
            Self::ViewSpectrum => (
                "Spectrum",
                "The selected channel's rate PSD (Welch), with the white level read as a noise density",
            ),
            Self::ExportSpectrum => (
                "Export spectrum…",
                "Write the selected channel's PSD as CSV (frequency, one-sided PSD, sqrt(S/2)) in the unit the curves are drawn in",
            ),
            Self::Planner => (
                "Recording planner…",
                "How long to record for target uncertainties of the selected run's coefficients, and what this run gives",
            ),
            Self::ResetPlot => (
                "Reset view",
                "Back to the whole curve (double-click on a plot does the same)",
            ),
            Self::Quit => (
                "Quit",
                "Close the window (the open units are reopened at the next launch)",
            ),
        }
    }

    pub fn label(self) -> &'static str {
        self.text().0
    }

    pub fn tooltip(self) -> &'static str {
        self.text().1
    }

    pub fn shortcut(self) -> Option<KeyboardShortcut> {
        let cmd = |key| Some(KeyboardShortcut::new(Modifiers::COMMAND, key));
        match self {
            Self::Open => cmd(Key::O),
            Self::ExportTable => cmd(Key::E),
            Self::ExportCurves => Some(KeyboardShortcut::new(
                Modifiers::COMMAND.plus(Modifiers::SHIFT),
                Key::E,
            )),
            Self::ExportPlot => cmd(Key::P),
            Self::ExportReport => Some(KeyboardShortcut::new(
                Modifiers::COMMAND.plus(Modifiers::SHIFT),
                Key::R,
            )),
            Self::ExportImuConfig | Self::Follow => None,
            Self::SaveSession => cmd(Key::S),
            Self::Settings => cmd(Key::Comma),
            Self::ToggleTheme => cmd(Key::D),
            Self::MethodMpo => cmd(Key::Num1),
            Self::MethodLs => cmd(Key::Num2),
            Self::MethodWls => cmd(Key::Num3),
            Self::ViewCurves => cmd(Key::F1),
            Self::ViewCompare => cmd(Key::F2),
            Self::ViewRaw => cmd(Key::F3),
            Self::ViewStationarity => cmd(Key::F5),
            Self::ViewSpectrum => cmd(Key::F4),
            Self::ExportSpectrum => None,
            Self::Planner => None,
            Self::ResetPlot => cmd(Key::R),
            Self::Quit => cmd(Key::Q),
        }
    }

    /// The tooltip with the shortcut, for buttons.
    pub fn tooltip_with_shortcut(self, ctx: &egui::Context) -> String {
        match self.shortcut() {
            Some(s) => format!("{} ({})", self.tooltip(), ctx.format_shortcut(&s)),
            None => self.tooltip().to_owned(),
        }
    }

    /// The method this command chooses, if it is one.
    pub fn method(self) -> Option<FitMethod> {
        match self {
            Self::MethodMpo => Some(FitMethod::Mpo),
            Self::MethodLs => Some(FitMethod::Ls),
            Self::MethodWls => Some(FitMethod::Wls),
            _ => None,
        }
    }

    /// A menu entry for this command, with its shortcut; true when clicked.
    pub fn menu_button(self, ui: &mut egui::Ui) -> bool {
        self.menu_button_if(ui, Ok(()))
    }

    /// [`Self::menu_button`], greyed with the reason `can` gives (no dialog for no file).
    pub fn menu_button_if(self, ui: &mut egui::Ui, can: Result<(), String>) -> bool {
        let mut button = egui::Button::new(self.label());
        if let Some(s) = self.shortcut() {
            button = button.shortcut_text(ui.ctx().format_shortcut(&s));
        }
        let r = ui.add_enabled(can.is_ok(), button);
        match can {
            Ok(()) => r.on_hover_text(self.tooltip()).clicked(),
            Err(why) => {
                r.on_disabled_hover_text(why);
                false
            }
        }
    }

    /// The commands whose shortcut was pressed this frame (consumed).
    pub fn pressed(ctx: &egui::Context) -> Vec<Self> {
        <Self as strum::IntoEnumIterator>::iter()
            .filter(|c| {
                c.shortcut()
                    .is_some_and(|s| ctx.input_mut(|i| i.consume_shortcut(&s)))
            })
            .collect()
    }
}
