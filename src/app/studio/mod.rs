//! The window's contents without the eframe shell: the model, one value per panel, the
//! screenshot plumbing. Each frame drains the worker, draws every panel (each gives back
//! commands; their layout in `layout`), turns user actions into commands, then applies
//! them to the model.

mod layout;

use std::path::PathBuf;

use crate::app::dialogs::bag_dialog::BagDialog;
use crate::app::dialogs::browser::{FileBrowser, SaveFor};
use crate::app::dialogs::import_dialog::ImportDialog;
use crate::app::dialogs::planner::PlannerWindow;
use crate::app::export::screenshot::Screenshot;
use crate::app::model::Model;
use crate::app::model::command::{Command, UICommand};
use crate::app::model::settings::View;
use crate::app::panels::data::DataPanel;
use crate::app::panels::fit_panel::FitPanel;
use crate::app::panels::menu::{MenuBar, SettingsWindow};
use crate::app::panels::preprocess::PreprocessPanel;
use crate::app::panels::results::ResultsPanel;
use crate::app::panels::status::StatusBar;
use crate::app::timing::Timing;
use crate::app::views::compare::CompareView;
use crate::app::views::curves::CurvesView;
use crate::app::views::raw::RawView;
use crate::app::views::spectrum::SpectrumView;
use crate::app::views::stationarity::StationarityView;

pub struct Studio {
    pub model: Model,
    menu: MenuBar,
    settings_window: SettingsWindow,
    planner: PlannerWindow,
    data: DataPanel,
    preprocess: PreprocessPanel,
    fit: FitPanel,
    curves: CurvesView,
    compare: CompareView,
    raw: RawView,
    stationarity: StationarityView,
    spectrum: SpectrumView,
    results: ResultsPanel,
    status: StatusBar,
    import: ImportDialog,
    bag: BagDialog,
    browser: FileBrowser,
    pub screenshot: Screenshot,
    pub timing: Timing,
    /// The window title last set.
    title: String,
    /// Commands queued from outside (tests, drag and drop), applied with the frame's own.
    pub pending: Vec<Command>,
    /// Exports asked for while results were still being computed: made once they are in.
    waiting: Vec<Command>,
    /// File > Quit was chosen: the window closes after this frame.
    pub quit: bool,
}

impl Studio {
    pub fn new(model: Model) -> Self {
        Self {
            model,
            menu: MenuBar,
            settings_window: SettingsWindow::default(),
            planner: PlannerWindow::default(),
            data: DataPanel::default(),
            preprocess: PreprocessPanel::default(),
            fit: FitPanel,
            curves: CurvesView::default(),
            compare: CompareView::default(),
            raw: RawView::default(),
            stationarity: StationarityView,
            spectrum: SpectrumView,
            results: ResultsPanel::default(),
            status: StatusBar::default(),
            import: ImportDialog::default(),
            bag: BagDialog::default(),
            browser: FileBrowser::default(),
            screenshot: Screenshot::default(),
            timing: Timing::default(),
            title: String::new(),
            pending: Vec::new(),
            waiting: Vec::new(),
            quit: false,
        }
    }

    /// The limits the curves plot showed in the last frame it was drawn.
    pub fn curves_limits(&self) -> Option<crate::app::AxisLimits> {
        self.curves.shown_limits()
    }

    /// Whether nothing is running and nothing is left to apply.
    pub fn settled(&self) -> bool {
        !self.model.busy() && self.pending.is_empty() && self.waiting.is_empty()
    }

    /// One frame: events in, panels drawn, commands applied.
    pub fn frame(&mut self, ui: &mut egui::Ui) {
        let start = std::time::Instant::now();
        self.model.poll();
        let ctx = ui.ctx().clone();
        // A followed recording is looked at again when its next step is due.
        if let Some(wait) = self.model.tick(std::time::Instant::now()) {
            ctx.request_repaint_after(wait);
        }
        let mut actions = UICommand::pressed(&ctx);
        let mut commands = self.queued(&ctx);
        self.panels_ui(ui, &mut actions, &mut commands);
        let model = &self.model;
        commands.extend(self.settings_window.ui(&ctx, model));
        commands.extend(self.planner.ui(&ctx, model));
        commands.extend(self.import.ui(&ctx, model));
        commands.extend(self.bag.ui(&ctx, model));
        for a in actions {
            self.action(a, &mut commands);
        }
        // What this frame drew (the commands below change the model for the next one).
        self.timing.frame_drawn(&self.model);
        self.screenshot.logic(&ctx, &self.model);
        self.title_and_theme(&ctx);
        commands.extend(self.browser.ui(&ctx));
        if let Some(n) = self.browser.notice.take() {
            commands.push(Command::Status(n));
        }
        for c in commands {
            self.dispatch(&ctx, c);
        }
        if self.quit {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        self.status.frame_ms = start.elapsed().as_secs_f32() * 1e3;
    }

    /// The commands queued from outside, the exports that waited (once nothing is being
    /// computed) and the opening of the files dropped on the window.
    fn queued(&mut self, ctx: &egui::Context) -> Vec<Command> {
        let mut commands = std::mem::take(&mut self.pending);
        if !self.model.jobs.computing() {
            commands.extend(std::mem::take(&mut self.waiting));
        }
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if !dropped.is_empty() {
            commands.push(Command::Open(dropped));
        }
        commands
    }

    /// The window's title (the units open) when it changed, and the theme.
    fn title_and_theme(&mut self, ctx: &egui::Context) {
        let title = match self.model.sources.first() {
            Some(s) if self.model.sources.len() > 1 => format!(
                "Allan Studio — {} (+{} more)",
                s.name(),
                self.model.sources.len() - 1
            ),
            Some(s) => format!("Allan Studio — {}", s.name()),
            None => "Allan Studio".into(),
        };
        // Only when it changes: every viewport command asks for another frame.
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
        ctx.set_theme(if self.model.settings.dark {
            egui::Theme::Dark
        } else {
            egui::Theme::Light
        });
    }

    /// Carries out command `c`: the unit file's save dialog, an export kept waiting while
    /// results are computed, an export gathered and written on the worker, else the
    /// model's change.
    fn dispatch(&mut self, ctx: &egui::Context, c: Command) {
        match c {
            Command::ChooseUnitFile(spec) => {
                let name = format!("{}.toml", spec.name);
                self.browser.save(
                    "Save the unit file",
                    &[("unit file", "toml")],
                    &name,
                    SaveFor::UnitFile(spec),
                );
                // The browser asks the desktop in the next frame.
                ctx.request_repaint();
            }
            c if c.exports_results() && self.model.jobs.computing() => {
                // Never the results of settings no longer in force, nor a mix.
                self.model.apply(Command::Status(
                    "the export waits for the results being computed…".into(),
                ));
                self.waiting.push(c);
            }
            c => match crate::app::export::gather(&self.model, &c) {
                // Gathered from the model here, rendered and written on the worker.
                Some((path, render)) => self.model.export(path, render),
                None => self.model.apply(c),
            },
        }
    }

    /// A user action: a dialog, or a command.
    fn action(&mut self, a: UICommand, out: &mut Vec<Command>) {
        match a {
            UICommand::Open => self.browser.open(),
            UICommand::Follow => self.browser.follow(),
            UICommand::ExportTable => {
                let filters = [
                    ("CSV (long layout)", "csv"),
                    ("Markdown (paper layout)", "md"),
                ];
                self.browser.save(
                    "Export the results table",
                    &filters,
                    "report.csv",
                    SaveFor::Table,
                );
            }
            UICommand::ExportCurves => {
                let filters = [("CSV", "csv")];
                self.browser.save(
                    "Export the curve data",
                    &filters,
                    "curves.csv",
                    SaveFor::Curves,
                );
            }
            UICommand::ExportPlot => {
                self.browser.save(
                    "Export the figure",
                    &[("SVG (vector)", "svg"), ("PNG", "png")],
                    "curves.svg",
                    SaveFor::Plot,
                );
            }
            UICommand::ExportReport => {
                self.browser.save(
                    "Export the report",
                    &[("HTML", "html")],
                    "report.html",
                    SaveFor::Report,
                );
            }
            UICommand::ExportImuConfig => {
                let t = self.model.settings.vio.target;
                self.browser.save(
                    "Export the IMU config",
                    &[("YAML", "yaml")],
                    t.file_name(),
                    SaveFor::ImuConfig,
                );
            }
            UICommand::SaveSession => {
                let filters = [("Allan Studio session", "json")];
                self.browser.save(
                    "Save the session",
                    &filters,
                    "session.json",
                    SaveFor::Session,
                );
            }
            UICommand::Settings => self.settings_window.open = true,
            UICommand::Quit => self.quit = true,
            UICommand::Planner => self.planner.open = true,
            UICommand::ToggleTheme => out.push(Command::ToggleTheme),
            UICommand::MethodMpo | UICommand::MethodLs | UICommand::MethodWls => {
                out.extend(a.method().map(Command::SetMethod));
            }
            UICommand::ViewCurves => out.push(Command::SetView(View::Curves)),
            UICommand::ViewCompare => out.push(Command::SetView(View::Compare)),
            UICommand::ViewRaw => out.push(Command::SetView(View::Raw)),
            UICommand::ViewStationarity => out.push(Command::SetView(View::Stationarity)),
            UICommand::ViewSpectrum => out.push(Command::SetView(View::Spectrum)),
            UICommand::ExportSpectrum => {
                self.browser.save(
                    "Export the spectrum",
                    &[("CSV", "csv")],
                    "spectrum.csv",
                    SaveFor::Spectrum,
                );
            }
            UICommand::ResetPlot => {
                self.curves.reset = true;
                self.compare.reset = true;
                self.raw.reset = true;
            }
        }
    }
}
