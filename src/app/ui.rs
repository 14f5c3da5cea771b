//! The window's layout: menu bar, data and fit panel on the left, results table at the
//! bottom, the plots in the middle, errors and status at the foot. Only draws; what the
//! user does becomes a [`Command`].

use std::path::PathBuf;

use allan_core::fit::FitMethod;
use egui::{Color32, Key, KeyboardShortcut, Modifiers, Panel};

use super::Command;
use super::plot::{PlotCurve, PlotStyle, curves_plot_ui, residuals_plot_ui};
use super::state::{AppState, View};

const OPEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
const EXPORT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::E);
const EXPORT_PNG: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::P);
const SAVE_SESSION: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
const THEME: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::D);
const METHODS: [(Key, FitMethod); 3] = [
    (Key::Num1, FitMethod::Mpo),
    (Key::Num2, FitMethod::Ls),
    (Key::Num3, FitMethod::Wls),
];

/// Curve colours, cycled.
const PALETTE: [Color32; 8] = [
    Color32::from_rgb(0x1f, 0x77, 0xb4),
    Color32::from_rgb(0xff, 0x7f, 0x0e),
    Color32::from_rgb(0x2c, 0xa0, 0x2c),
    Color32::from_rgb(0xd6, 0x27, 0x28),
    Color32::from_rgb(0x94, 0x67, 0xbd),
    Color32::from_rgb(0x8c, 0x56, 0x4b),
    Color32::from_rgb(0xe3, 0x77, 0xc2),
    Color32::from_rgb(0x17, 0xbe, 0xcf),
];

impl AppState {
    /// Draws the window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let start = std::time::Instant::now();
        self.shortcuts_ui(ui);
        self.dropped_files_ui(ui);
        Panel::top("menu").show(ui, |ui| self.menu_ui(ui));
        Panel::bottom("status").show(ui, |ui| self.status_ui(ui));
        Panel::left("data")
            .resizable(true)
            .default_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    ui.heading("Data");
                    self.tree_ui(ui);
                    ui.separator();
                    ui.heading("Fit");
                    self.controls_ui(ui);
                });
            });
        Panel::bottom("table")
            .resizable(true)
            .default_size(260.0)
            .min_size(160.0)
            .show(ui, |ui| {
                ui.heading("Results");
                self.table_ui(ui);
            });
        egui::CentralPanel::default().show(ui, |ui| {
            ui.horizontal(|ui| {
                let v = &mut self.settings.view;
                ui.selectable_value(v, View::Curves, "Curves")
                    .on_hover_text(
                        "The visible curves overlaid, with fit, terms, tangents and residuals",
                    );
                ui.selectable_value(v, View::Grid, "Compare").on_hover_text(
                    "One small plot per channel of the first unit, axes linked, runs overlaid",
                );
                ui.selectable_value(v, View::Raw, "Raw")
                    .on_hover_text("The selected channel's samples in time (min/max envelope)");
            });
            match self.settings.view {
                View::Curves => self.curves_ui(ui),
                View::Grid => self.grid_ui(ui),
                View::Raw => self.raw_ui(ui),
            }
        });
        self.frame_ms = start.elapsed().as_secs_f32() * 1e3;
    }

    fn plot_style(&self, legend: bool) -> PlotStyle {
        PlotStyle {
            link: if legend { "curves" } else { "grid" },
            link_both: [true, !legend],
            sigma: self.settings.sigma,
            method: self.settings.fit.method(),
            terms: self.settings.show_terms && legend,
            tangents: self.settings.show_tangents && legend,
            legend,
            max_error: self.settings.fit.max_error,
        }
    }

    /// The visible curves, coloured in order.
    fn visible(&self) -> Vec<PlotCurve<'_>> {
        let mut out = Vec::new();
        for s in &self.sources {
            for (c, runs) in s.visible.iter().enumerate() {
                for (r, &on) in runs.iter().enumerate() {
                    if on {
                        out.push(self.plot_curve(s, r, c, out.len()));
                    }
                }
            }
        }
        out
    }

    fn plot_curve<'a>(
        &'a self,
        s: &'a super::state::Source,
        r: usize,
        c: usize,
        i: usize,
    ) -> PlotCurve<'a> {
        let spec = &s.unit.spec.channels[c];
        PlotCurve {
            name: format!("{} {}", spec.name, s.run_name(r)),
            color: PALETTE[i % PALETTE.len()],
            curve: s.curve(r, c),
            fits: s
                .fits
                .get(&(r, c))
                .and_then(|f| f.as_ref().ok())
                .map(|v| v.as_slice()),
            unit: &spec.unit,
        }
    }

    fn curves_ui(&mut self, ui: &mut egui::Ui) {
        let curves = self.visible();
        if curves.is_empty() {
            ui.label("No curve shown: tick a run of a channel in the data panel, or open files (Ctrl+O).");
            return;
        }
        let h = ui.available_height();
        let style = self.plot_style(true);
        let (response, range) = curves_plot_ui(ui, "curves", &curves, &style, h * 0.7);
        residuals_plot_ui(ui, "curves", "curves", &curves, ui.available_height());
        drop(curves);
        self.plot_rect = Some(response.rect);
        if let Some(r) = range {
            self.settings.fit.tau_range = Some(r);
            self.commands.push(Command::Refit);
        }
    }

    fn grid_ui(&mut self, ui: &mut egui::Ui) {
        let Some(s) = self.sources.first() else {
            ui.label("Open a unit to compare its channels.");
            return;
        };
        let channels = s.unit.spec.channels.len();
        let cols = if channels > 4 { 4 } else { channels.max(1) };
        let rows = channels.div_ceil(cols);
        let w = ui.available_width() / cols as f32 - 8.0;
        let h = (ui.available_height() / rows as f32 - 24.0).max(80.0);
        let style = self.plot_style(false);
        egui::Grid::new("compare").num_columns(cols).show(ui, |ui| {
            for c in 0..channels {
                ui.vertical(|ui| {
                    ui.set_width(w);
                    ui.label(&s.unit.spec.channels[c].name);
                    let curves: Vec<PlotCurve<'_>> = (0..s.unit.runs.len())
                        .map(|r| self.plot_curve(s, r, c, r))
                        .collect();
                    curves_plot_ui(ui, &format!("grid{c}"), &curves, &style, h);
                });
                if (c + 1) % cols == 0 {
                    ui.end_row();
                }
            }
        });
    }

    fn menu_ui(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if shortcut_button(ui, "Open…", &OPEN, "Open unit files (.toml), data files (each a run of one unit) or a session (.json)") {
                    self.open_dialog();
                }
                ui.menu_button("Open recent", |ui| {
                    for p in self.settings.recent.clone() {
                        if ui
                            .button(p.display().to_string())
                            .on_hover_text("Open this file again")
                            .clicked()
                        {
                            self.commands.push(Command::Open(vec![p]));
                        }
                    }
                });
                if shortcut_button(ui, "Export table…", &EXPORT, "Write the results table: .csv (one row per channel, run, method and characteristic) or .md (the paper's layout)") {
                    self.export_dialog();
                }
                if shortcut_button(ui, "Export plot as PNG…", &EXPORT_PNG, "Write the curves plot as it is on screen") {
                    self.export_png_dialog();
                }
                if shortcut_button(ui, "Save session…", &SAVE_SESSION, "Write the list of open units and files, to reopen them later") {
                    self.save_session_dialog();
                }
                ui.checkbox(
                    &mut self.settings.decimal_comma,
                    "CSV with ; and decimal comma",
                )
                .on_hover_text("For spreadsheets in locales that write 0,5");
            });
            ui.menu_button("View", |ui| {
                let theme = if self.settings.dark {
                    "Light theme"
                } else {
                    "Dark theme"
                };
                if shortcut_button(ui, theme, &THEME, "Switch between the dark and the light theme") {
                    self.settings.dark = !self.settings.dark;
                }
            });
            ui.menu_button("Settings", |ui| {
                ui.label("Data files without a unit file:");
                ui.add(
                    egui::DragValue::new(&mut self.settings.file_dt_s)
                        .speed(0.0001)
                        .range(0.0..=1e4)
                        .prefix("dt ")
                        .suffix(" s"),
                )
                .on_hover_text(
                    "Sample interval of files without a time column (0: the file must have one)",
                );
                ui.horizontal(|ui| {
                    ui.label("rate unit");
                    ui.text_edit_singleline(&mut self.settings.file_unit)
                        .on_hover_text("deg/s, deg/h, rad/s, mrad/s, arcsec/s, m/s^2, g, mg or ug");
                });
                ui.add(
                    egui::Slider::new(&mut self.settings.bootstrap, 0..=200)
                        .text("bootstrap refits"),
                )
                .on_hover_text("Refits per fit for the table's 68 % uncertainties (0: none)");
            });
        });
    }

    fn status_ui(&mut self, ui: &mut egui::Ui) {
        let mut dismiss = None;
        for (i, e) in self.errors.iter().enumerate() {
            ui.horizontal(|ui| {
                ui.colored_label(ui.visuals().error_fg_color, format!("Error: {}", e.text));
                if ui
                    .small_button("dismiss")
                    .on_hover_text("Remove this message")
                    .clicked()
                {
                    dismiss = Some(i);
                }
            });
        }
        if let Some(i) = dismiss {
            self.commands.push(Command::DismissError(i));
        }
        ui.horizontal(|ui| {
            ui.label(&self.status);
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.label(format!("frame {:.1} ms", self.frame_ms))
                    .on_hover_text("Time to lay out the last frame (the debug overlay)");
            });
        });
    }

    fn shortcuts_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        if ctx.input_mut(|i| i.consume_shortcut(&OPEN)) {
            self.open_dialog();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&EXPORT)) {
            self.export_dialog();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&EXPORT_PNG)) {
            self.export_png_dialog();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&SAVE_SESSION)) {
            self.save_session_dialog();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&THEME)) {
            self.settings.dark = !self.settings.dark;
        }
        for (key, m) in METHODS {
            if ctx.input_mut(|i| i.consume_key(Modifiers::COMMAND, key)) {
                self.commands.push(Command::SetMethod(m));
            }
        }
    }

    fn dropped_files_ui(&mut self, ui: &mut egui::Ui) {
        let dropped: Vec<PathBuf> = ui.ctx().input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if !dropped.is_empty() {
            self.commands.push(Command::Open(dropped));
        }
    }

    fn open_dialog(&mut self) {
        if let Some(paths) = rfd::FileDialog::new()
            .set_title("Open unit files, data files or a session")
            .add_filter(
                "unit, data or session",
                &["toml", "csv", "txt", "dat", "gz", "json"],
            )
            .add_filter("all files", &["*"])
            .pick_files()
        {
            self.commands.push(Command::Open(paths));
        }
    }

    fn export_dialog(&mut self) {
        let filters = [
            ("CSV (long layout)", "csv"),
            ("Markdown (paper layout)", "md"),
        ];
        if let Some(path) = save_dialog("Export the results table", &filters, "report.csv") {
            let markdown = path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("md"));
            self.commands.push(Command::ExportTable { path, markdown });
        }
    }

    fn export_png_dialog(&mut self) {
        if let Some(path) = save_dialog("Export the curves plot", &[("PNG", "png")], "curves.png") {
            self.commands.push(Command::ExportPlot(path));
        }
    }

    fn save_session_dialog(&mut self) {
        let filters = [("Allan Studio session", "json")];
        if let Some(path) = save_dialog("Save the session", &filters, "session.json") {
            self.commands.push(Command::SaveSession(path));
        }
    }
}

/// The save dialog with `filters` (name, extension); `None` when the user cancels.
fn save_dialog(title: &str, filters: &[(&str, &str)], name: &str) -> Option<PathBuf> {
    filters
        .iter()
        .fold(rfd::FileDialog::new().set_title(title), |d, (n, e)| {
            d.add_filter(*n, &[*e])
        })
        .set_file_name(name)
        .save_file()
}

/// A menu button showing its keyboard shortcut; true when clicked.
fn shortcut_button(ui: &mut egui::Ui, text: &str, shortcut: &KeyboardShortcut, tip: &str) -> bool {
    let hint = ui.ctx().format_shortcut(shortcut);
    ui.add(egui::Button::new(text).shortcut_text(hint))
        .on_hover_text(tip)
        .clicked()
}
