//! The menu bar and the settings window; both give out [`UICommand`]s or commands.

use crate::app::model::Model;
use crate::app::model::command::{Command, UICommand};
use crate::app::model::settings::Rate;
use crate::app::model::settings::{VioRuns, VioSettings};
use crate::app::widgets::NumberField;
use allan_report::figure::FigureOptions;
use allan_report::vio::{Axes, Target};

#[derive(Default)]
pub struct MenuBar;

impl MenuBar {
    /// The user actions chosen, and the commands (recent files, CSV option).
    #[allow(
        clippy::unused_self,
        clippy::needless_pass_by_ref_mut,
        reason = "one signature for every panel, stateless or not"
    )]
    pub fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> (Vec<UICommand>, Vec<Command>) {
        let mut actions = Vec::new();
        let mut out = Vec::new();
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                for c in [UICommand::Open, UICommand::Follow] {
                    if c.menu_button(ui) {
                        actions.push(c);
                    }
                }
                ui.menu_button("Open recent", |ui| {
                    if model.settings.recent.is_empty() {
                        ui.label("(none yet)");
                    }
                    for p in &model.settings.recent {
                        if ui
                            .button(p.display().to_string())
                            .on_hover_text("Open this file again")
                            .clicked()
                        {
                            out.push(Command::Open(vec![p.clone()]));
                        }
                    }
                });
                for c in [
                    UICommand::ExportTable,
                    UICommand::ExportCurves,
                    UICommand::ExportSpectrum,
                    UICommand::ExportPlot,
                    UICommand::ExportReport,
                    UICommand::ExportImuConfig,
                    UICommand::SaveSession,
                ] {
                    let can = match c {
                        UICommand::ExportImuConfig => {
                            crate::app::export::vio_export::imu_axes(model).map(|_| ())
                        }
                        _ => Ok(()),
                    };
                    if c.menu_button_if(ui, can) {
                        actions.push(c);
                    }
                }
                let mut dc = model.settings.decimal_comma;
                if ui
                    .checkbox(&mut dc, "CSV with ; and decimal comma")
                    .on_hover_text("For spreadsheets in locales that write 0,5")
                    .changed()
                {
                    out.push(Command::SetDecimalComma(dc));
                }
                ui.separator();
                for c in [UICommand::Settings, UICommand::Quit] {
                    if c.menu_button(ui) {
                        actions.push(c);
                    }
                }
            });
            ui.menu_button("View", |ui| {
                for c in [
                    UICommand::ViewCurves,
                    UICommand::ViewCompare,
                    UICommand::ViewRaw,
                    UICommand::ViewStationarity,
                    UICommand::ViewSpectrum,
                    UICommand::ResetPlot,
                    UICommand::ToggleTheme,
                ] {
                    if c.menu_button(ui) {
                        actions.push(c);
                    }
                }
            });
            ui.menu_button("Fit", |ui| {
                for c in [
                    UICommand::MethodMpo,
                    UICommand::MethodLs,
                    UICommand::MethodWls,
                    UICommand::Planner,
                ] {
                    if c.menu_button(ui) {
                        actions.push(c);
                    }
                }
            });
        });
        (actions, out)
    }
}

/// The settings window (a window, not a menu: its fields take typed input).
#[derive(Default)]
pub struct SettingsWindow {
    pub open: bool,
}

impl SettingsWindow {
    pub fn ui(&mut self, ctx: &egui::Context, model: &Model) -> Vec<Command> {
        let mut out = Vec::new();
        let mut open = self.open;
        egui::Window::new("Settings")
            .open(&mut open)
            .resizable(false)
            .collapsible(false)
            .show(ctx, |ui| {
                ui.strong("The import dialog's first guesses");
                let s = &model.settings;
                let dt = NumberField::new("sample interval", s.file_dt_s.unwrap_or(0.0), 0.0..=1e4)
            .unit("s")
            .tooltip("The default interval of files without a time column: the import dialog offers it, used only when ticked there (0: none). A file's own time column comes first.")
            .width(70.0);
                if let Some(v) = dt.show(ui) {
                    out.push(Command::SetFileDefaults { dt_s: (v > 0.0).then_some(v), unit: s.file_unit });
                }
                ui.horizontal(|ui| {
                    ui.label("gyro unit");
                    let mut unit = s.file_unit;
                    egui::ComboBox::from_id_salt("file-unit")
                        .selected_text(unit.map_or("from the values", Rate::label))
                        .show_ui(ui, |ui| {
                            ui.selectable_value(&mut unit, None, "from the values");
                            for r in Rate::of(allan_core::units::SensorKind::Gyro) {
                                ui.selectable_value(&mut unit, Some(r), r.label());
                            }
                        })
                        .response
                        .on_hover_text("Of gyro columns whose header does not name a unit (from the values: a noise below 0.01 reads rad/s, else deg/s)");
                    if unit != s.file_unit {
                        out.push(Command::SetFileDefaults { dt_s: s.file_dt_s, unit });
                    }
                });
                ui.separator();
                ui.strong("Results table");
                let boot = NumberField::new("bootstrap refits", s.bootstrap as f64, 0.0..=1000.0)
            .unit("per fit")
            .tooltip("Refits per fit for the table's 68 % uncertainties (0: none); the table is recomputed")
            .width(50.0);
                if let Some(v) = boot.show(ui) {
                    out.push(Command::SetBootstrap(v.round() as usize));
                }
                ui.separator();
                ui.strong("Figures (File > Export figure, the HTML report)");
                out.extend(figure_settings(ui, &s.figure));
                ui.separator();
                ui.strong("IMU config (File > Export IMU config)");
                out.extend(vio_settings(ui, &s.vio));
            });
        self.open = open;
        out
    }
}

/// The exported figures' size, resolution and residual panel.
fn figure_settings(ui: &mut egui::Ui, f: &FigureOptions) -> Option<Command> {
    let mut new = *f;
    ui.horizontal(|ui| {
        let w = NumberField::new("width", f.width_mm, 40.0..=1000.0)
            .unit("mm")
            .tooltip("Width of the figure; the HTML report scales its figures to the page")
            .width(50.0)
            .id_salt("figure-width");
        if let Some(v) = w.show(ui) {
            new.width_mm = v;
        }
        let h = NumberField::new("height", f.height_mm, 30.0..=1000.0)
            .unit("mm")
            .width(50.0)
            .id_salt("figure-height");
        if let Some(v) = h.show(ui) {
            new.height_mm = v;
        }
    });
    ui.horizontal(|ui| {
        let dpi = NumberField::new("PNG resolution", f.dpi, 50.0..=1200.0)
            .unit("dpi")
            .tooltip("Pixels per inch of a PNG figure (an SVG is vector)")
            .width(50.0)
            .id_salt("figure-dpi");
        if let Some(v) = dpi.show(ui) {
            new.dpi = v;
        }
        let (w, h) = new.pixels(new.dpi);
        ui.label(format!("= {w} × {h} px"));
    });
    ui.checkbox(&mut new.residuals, "residual panel under each plot");
    (new != *f).then_some(Command::SetFigure(new))
}

/// The IMU config export's target, axes rule and inflation.
fn vio_settings(ui: &mut egui::Ui, v: &VioSettings) -> Option<Command> {
    let mut new = *v;
    ui.horizontal(|ui| {
        ui.label("for");
        egui::ComboBox::from_id_salt("vio-target")
            .selected_text(new.target.label())
            .show_ui(ui, |ui| {
                for t in Target::ALL {
                    ui.selectable_value(&mut new.target, t, t.label());
                }
            });
    });
    ui.horizontal(|ui| {
        ui.label("per sensor");
        ui.selectable_value(&mut new.axes, Axes::Worst, "worst axis")
            .on_hover_text("The largest of the three axes' values");
        ui.selectable_value(&mut new.axes, Axes::Mean, "mean of the axes");
    });
    ui.horizontal(|ui| {
        ui.label("from");
        ui.selectable_value(&mut new.runs, VioRuns::Mean, "mean of the runs")
            .on_hover_text("The mean over the unit's runs of the table's fits (the table's mean)");
        ui.selectable_value(&mut new.runs, VioRuns::Chosen, "the chosen run")
            .on_hover_text("The table's fits of the run of the chosen curve");
    });
    let inflate = NumberField::new("inflate by", v.inflate, 1e-3..=1e3)
        .unit("×")
        .tooltip("Every value times this (estimators are often tuned with inflated noise)")
        .width(50.0)
        .id_salt("vio-inflate");
    if let Some(x) = inflate.show(ui) {
        new.inflate = x;
    }
    (new != *v).then_some(Command::SetVio(new))
}
