//! The import dialog: shown when data files are opened, before anything is computed. The
//! file's layout as detected (changeable: the files are read again on the worker and every
//! choice made that still applies is kept), its first rows as parsed, the row count and
//! the time column's interval, jitter, gaps and backward steps; the sample interval (time
//! column, or typed as dt or rate; required without a time column); the input kind; per
//! column: used, name, kind, scale, unit, limits. "Analyse" opens it, "Save as unit file"
//! writes the TOML `report` reads.

use allan_core::load::{Delimiter, Preview, TextOptions};

use crate::app::dialogs::import_interval::{input_ui, interval_ui, summary};
use crate::app::dialogs::import_table::{columns_ui, preview_ui};
use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::model::import::{ImportRequest, mismatch};

#[path = "import_files.rs"]
mod files;

use crate::app::model::import_spec::{ImportSpec, format_limits, guess};
use crate::app::model::settings::{Rate, Settings};
use crate::app::panels::steps_form::StepsForm;

/// The import being edited.
struct Edit {
    request: u64,
    replace: Option<u64>,
    /// The file is to be followed as it grows (Analyse becomes Follow).
    follow: bool,
    spec: ImportSpec,
    /// What was guessed from `previews`: the user's choices are what `spec` has otherwise.
    guessed: ImportSpec,
    previews: Vec<Preview>,
    /// Why the files cannot be runs of one unit.
    problem: Option<String>,
    /// Why the files cannot be read with the layout chosen.
    layout_problem: Option<String>,
    /// The files are being read again with `spec.text` (the previews are of the layout
    /// before).
    rereading: bool,
    /// The last re-read taken in.
    reread_seen: Option<u64>,
    /// The limits fields as typed, one per column.
    limits: Vec<String>,
    /// The first limits field that does not read.
    limits_problem: Option<String>,
    /// The preprocessing steps as typed (in `spec` once they read).
    steps: StepsForm,
    /// The first step that does not read.
    steps_problem: Option<String>,
}

#[derive(Default)]
pub struct ImportDialog {
    edit: Option<Edit>,
}

impl ImportDialog {
    pub fn ui(&mut self, ctx: &egui::Context, model: &Model) -> Vec<Command> {
        let mut out = Vec::new();
        let Some(req) = &model.import else {
            self.edit = None;
            return out;
        };
        if self.edit.as_ref().is_none_or(|e| e.request != req.id) {
            self.edit = Some(Edit::new(req, &model.settings));
        }
        let edit = self.edit.as_mut().expect("set above");
        if let Some(r) = &req.reread
            && edit.reread_seen != Some(r.id)
        {
            edit.reread_seen = Some(r.id);
            // A re-read of a layout since changed again is followed by a newer one.
            if r.text == edit.spec.text {
                edit.take_reread(r.previews.clone(), model.settings.file_unit);
            }
        }
        let default_dt_s = model.settings.file_dt_s;
        let gyro_unit = model.settings.file_unit;
        let title = if edit.follow {
            "Follow a recording"
        } else {
            "Import data files"
        };
        // As tall as the screen allows (up to 900 px): six runs and three channels fit
        // without scrolling at 1400x900.
        let tall = (ctx.content_rect().height() - 60.0).clamp(660.0, 900.0);
        egui::Window::new(title)
            .id(egui::Id::unique("import"))
            .collapsible(false)
            .default_size([980.0, tall])
            .max_size(ctx.content_rect().size() - egui::vec2(24.0, 24.0))
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                // The buttons under the scrolled part, always in view.
                let errors = model.errors.len().min(3) as f32 * 18.0;
                let body_h = (ui.available_height() - 64.0 - errors).max(120.0);
                egui::ScrollArea::both()
                    .max_height(body_h)
                    .show(ui, |ui| edit.ui(ui, default_dt_s, gyro_unit, &mut out));
                // The errors (a file that could not be read) here, over the buttons: the
                // Errors window waits until the dialog is closed.
                for e in model.errors.iter().rev().take(3) {
                    crate::app::widgets::elided(
                        ui,
                        egui::RichText::new(e).color(ui.visuals().error_fg_color),
                    )
                    .on_hover_text(e.as_str());
                }
                ui.separator();
                let time_dt_s = edit.previews[0].time.as_ref().map(|t| t.dt_s);
                edit.buttons_ui(ui, time_dt_s, &mut out);
            });
        out
    }
}

impl Edit {
    fn new(req: &ImportRequest, settings: &Settings) -> Self {
        let files: Vec<_> = req.previews.iter().map(|p| p.path.clone()).collect();
        let guessed = guess(files.clone(), &req.previews[0], settings.file_unit);
        let spec = match &req.prefill {
            // Remembered for other files of the same header: their choices, not their
            // unit's name.
            Some(p) if p.files != files => ImportSpec {
                files,
                name: guessed.name.clone(),
                ..p.clone()
            },
            Some(p) => p.clone(),
            None => guessed.clone(),
        };
        Self {
            request: req.id,
            replace: req.replace,
            follow: req.follow,
            limits: spec
                .columns
                .iter()
                .map(|c| format_limits(&c.limits))
                .collect(),
            problem: mismatch(&req.previews),
            layout_problem: None,
            rereading: false,
            reread_seen: req.reread.as_ref().map(|r| r.id),
            limits_problem: None,
            steps: StepsForm::of(&spec.preprocess),
            steps_problem: None,
            previews: req.previews.clone(),
            guessed,
            spec,
        }
    }

    fn ui(
        &mut self,
        ui: &mut egui::Ui,
        default_dt_s: Option<f64>,
        gyro_unit: Option<Rate>,
        out: &mut Vec<Command>,
    ) {
        self.files_ui(ui, gyro_unit);
        ui.separator();
        self.layout_ui(ui, out);
        preview_ui(ui, &self.previews[0]);
        ui.separator();
        let time_dt_s = self.previews[0].time.as_ref().map(|t| t.dt_s);
        interval_ui(ui, &mut self.spec.interval, time_dt_s, default_dt_s);
        input_ui(ui, &mut self.spec.input);
        ui.separator();
        self.limits_problem = columns_ui(ui, &mut self.spec.columns, &mut self.limits);
        ui.separator();
        self.steps_ui(ui);
    }

    /// The preprocessing of every run, as the Preprocessing panel offers it once open.
    fn steps_ui(&mut self, ui: &mut egui::Ui) {
        // (As read at the end of the last frame: the fields are read once a frame, below.)
        let header = match (&self.steps_problem, &self.spec.preprocess) {
            (Some(_), _) => "Preprocessing: a step does not read".to_owned(),
            (None, s) if s.is_empty() => "Preprocessing: none (the runs as read)".to_owned(),
            (None, s) => format!("Preprocessing: {s}"),
        };
        egui::CollapsingHeader::new(header)
            .id_salt("import-steps")
            .default_open(true)
            .show(ui, |ui| {
                ui.label(
                    egui::RichText::new(
                        "Applied to every run in this order: trim, outliers, gaps, temperature, drift, average (as the CLI's flags).",
                    )
                    .weak(),
                );
                self.steps.ui(ui, "import");
            });
        match self.steps.steps() {
            Ok(s) => {
                self.spec.preprocess = s;
                self.steps_problem = None;
            }
            Err(e) => self.steps_problem = Some(format!("preprocessing: {e}")),
        }
    }

    /// What is wrong (else what will be analysed), Analyse, Save as unit file, Cancel.
    fn buttons_ui(&self, ui: &mut egui::Ui, time_dt_s: Option<f64>, out: &mut Vec<Command>) {
        let unit = self.spec.unit();
        let problem = self
            .layout_problem
            .clone()
            .or_else(|| self.problem.clone())
            .or_else(|| self.limits_problem.clone())
            .or_else(|| self.steps_problem.clone())
            .or_else(|| unit.as_ref().err().cloned());
        if self.rereading {
            ui.horizontal(|ui| {
                crate::app::widgets::busy(ui);
                ui.label("reading the files with the new layout…");
            });
        } else if let Some(p) = &problem {
            ui.colored_label(ui.visuals().error_fg_color, p);
        } else {
            let used = self.spec.columns.iter().filter(|c| c.used).count();
            let runs = self.spec.files.len();
            let plural = |n: usize, one: &str, many: &str| {
                format!("{n} {}", if n == 1 { one } else { many })
            };
            let steps = if self.spec.preprocess.is_empty() {
                String::new()
            } else {
                format!("; preprocessing: {}", self.spec.preprocess)
            };
            crate::app::widgets::elided(
                ui,
                format!(
                    "to analyse: {} of {}, {}{steps}",
                    plural(used, "channel", "channels"),
                    plural(runs, "run", "runs"),
                    summary(self.spec.interval, time_dt_s)
                ),
            );
        }
        let why = problem
            .clone()
            .unwrap_or_else(|| "the files are being read again".into());
        ui.horizontal(|ui| {
            let ok = problem.is_none() && !self.rereading;
                        if self.follow {
                // Read as written: the steps are for the finished file.
                let ok = ok && self.spec.preprocess == Default::default();
                let why = if self.spec.preprocess == Default::default() {
                    why.clone()
                } else {
                    "a recording is followed as it is written: take the preprocessing steps out (they apply to the finished file)".into()
                };
                if ui
                    .add_enabled(ok, egui::Button::new("Follow"))
                    .on_hover_text("Follow the file as it grows: the curves, fits, spectrum and table update as rows arrive")
                    .on_disabled_hover_text(&why)
                    .clicked()
                {
                    out.push(Command::Follow(self.spec.clone()));
                }
            } else if ui
                .add_enabled(ok, egui::Button::new("Analyse"))
                .on_hover_text("Open the files as the runs of this unit")
                .on_disabled_hover_text(&why)
                .clicked()
            {
                out.push(Command::Import {
                    spec: self.spec.clone(),
                    replace: self.replace,
                });
            }
            if ui
                .add_enabled(ok, egui::Button::new("Save as unit file…"))
                .on_hover_text("Write the unit TOML that `allan-studio report` reads; opening it gives the same results")
                .on_disabled_hover_text(&why)
                .clicked()
            {
                out.push(Command::ChooseUnitFile(Box::new(self.spec.clone())));
            }
            if ui.button("Cancel").on_hover_text("Open nothing").clicked() {
                out.push(Command::CancelImport);
            }
        });
    }

    /// Separator, decimal comma and header; a change reads the files again on the worker.
    fn layout_ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Command>) {
        let p = &self.previews[0];
        let mut text = self.spec.text.clone();
        ui.horizontal(|ui| {
            let l = ui.label("separator");
            let name = |d: Delimiter| match d {
                Delimiter::Comma => "comma",
                Delimiter::Semicolon => "semicolon",
                Delimiter::Tab => "tab",
                Delimiter::Whitespace => "spaces",
            };
            egui::ComboBox::from_id_salt("import-delimiter")
                .selected_text(
                    text.delimiter
                        .map_or(format!("detected: {}", name(p.delimiter)), |d| {
                            name(d).to_owned()
                        }),
                )
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut text.delimiter, None, "detect");
                    for d in [
                        Delimiter::Comma,
                        Delimiter::Semicolon,
                        Delimiter::Tab,
                        Delimiter::Whitespace,
                    ] {
                        ui.selectable_value(&mut text.delimiter, Some(d), name(d));
                    }
                })
                .response
                .labelled_by(l.id);
            let mut dc = text.decimal_comma.unwrap_or(p.decimal_comma);
            if ui
                .checkbox(&mut dc, "decimal comma")
                .on_hover_text("Numbers are written 0,5")
                .changed()
            {
                text.decimal_comma = Some(dc);
            }
            let mut header = text.header.unwrap_or(p.header);
            if ui
                .checkbox(&mut header, "header row")
                .on_hover_text("The first row names the columns")
                .changed()
            {
                text.header = Some(header);
            }
        });
        if text != self.spec.text {
            self.reread(text, out);
        }
    }

    fn reread(&mut self, text: TextOptions, out: &mut Vec<Command>) {
        self.spec.text = text.clone();
        self.rereading = true;
        out.push(Command::RereadImport {
            request: self.request,
            files: self.spec.files.clone(),
            text,
        });
    }
}
