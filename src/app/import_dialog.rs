//! The import dialog: shown when data files are opened, before anything is computed. The
//! file's layout as detected (changeable), its first rows as parsed, the row count and the
//! time column's interval, jitter, gaps and backward steps; the sample interval (time
//! column, or typed as dt or rate); the input kind; per column: used, name, kind, scale,
//! unit, limits. "Analyse" opens it, "Save as unit file" writes the TOML `report` reads.

use allan_core::SampleKind;
use allan_core::load::{Delimiter, Preview};
use allan_core::units::SensorKind;

use super::command::Command;
use super::import::{mismatch, previews};
use super::import_spec::{ImportSpec, Interval, format_limits, guess, parse_limits, sensor_name};
use super::model::Model;
use super::settings::Rate;
use super::widgets::{NumberField, format_value};

/// The import being edited.
struct Edit {
    request: u64,
    replace: Option<u64>,
    spec: ImportSpec,
    previews: Vec<Preview>,
    /// Why the files cannot be read as set up.
    problem: Option<String>,
    /// The limits fields as typed, one per column.
    limits: Vec<String>,
    /// The first limits field that does not read.
    limits_problem: Option<String>,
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
            let files: Vec<_> = req.previews.iter().map(|p| p.path.clone()).collect();
            let spec = match &req.prefill {
                Some(p) => ImportSpec { files, ..p.clone() },
                None => {
                    let mut g = guess(files, &req.previews[0], model.settings.file_unit);
                    if let (Interval::Dt(_), Some(dt)) = (g.interval, model.settings.file_dt_s) {
                        g.interval = Interval::Dt(dt);
                    }
                    g
                }
            };
            self.edit = Some(Edit {
                request: req.id,
                replace: req.replace,
                limits: spec
                    .columns
                    .iter()
                    .map(|c| format_limits(&c.limits))
                    .collect(),
                problem: mismatch(&req.previews),
                limits_problem: None,
                previews: req.previews.clone(),
                spec,
            });
        }
        let edit = self.edit.as_mut().expect("set above");
        egui::Window::new("Import data files")
            .id(egui::Id::unique("import"))
            .collapsible(false)
            .default_size([980.0, 660.0])
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| edit.ui(ui, &mut out));
            });
        out
    }
}

impl Edit {
    fn ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Command>) {
        self.files_ui(ui);
        ui.separator();
        self.layout_ui(ui);
        self.preview_ui(ui);
        ui.separator();
        self.interval_ui(ui);
        ui.separator();
        self.columns_ui(ui);
        ui.separator();
        let unit = self.spec.unit();
        let problem = self
            .problem
            .clone()
            .or_else(|| self.limits_problem.clone())
            .or_else(|| unit.as_ref().err().cloned());
        if let Some(p) = &problem {
            ui.colored_label(ui.visuals().error_fg_color, p);
        }
        ui.horizontal(|ui| {
            let ok = problem.is_none();
            if ui
                .add_enabled(ok, egui::Button::new("Analyse"))
                .on_hover_text("Open the files as the runs of this unit")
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
                .clicked()
            {
                out.push(Command::ChooseUnitFile(Box::new(self.spec.clone())));
            }
            if ui.button("Cancel").on_hover_text("Open nothing").clicked() {
                out.push(Command::CancelImport);
            }
        });
    }

    fn files_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let l = ui.label("unit name");
            ui.text_edit_singleline(&mut self.spec.name)
                .labelled_by(l.id);
        });
        let mut remove = None;
        for (i, p) in self.previews.iter().enumerate() {
            ui.horizontal(|ui| {
                ui.label(format!(
                    "run {}: {} — {} rows",
                    i + 1,
                    p.path.display(),
                    p.rows
                ));
                if self.previews.len() > 1
                    && ui
                        .small_button("×")
                        .on_hover_text("Leave this file out")
                        .clicked()
                {
                    remove = Some(i);
                }
            });
        }
        if let Some(i) = remove {
            self.previews.remove(i);
            self.spec.files.remove(i);
            self.problem = mismatch(&self.previews);
        }
    }

    fn layout_ui(&mut self, ui: &mut egui::Ui) {
        let p = &self.previews[0];
        let mut text = self.spec.text.clone();
        ui.horizontal(|ui| {
            ui.label("separator");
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
                            name(d).to_string()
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
                });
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
            self.spec.text = text;
            match previews(&self.spec.files, &self.spec.text) {
                Ok(v) => {
                    let files = self.spec.files.clone();
                    let keep = (self.spec.name.clone(), self.spec.text.clone());
                    self.spec = guess(files, &v[0], None);
                    (self.spec.name, self.spec.text) = keep;
                    self.limits = vec![String::new(); self.spec.columns.len()];
                    self.problem = mismatch(&v);
                    self.previews = v;
                }
                Err(e) => self.problem = Some(e),
            }
        }
    }

    fn preview_ui(&self, ui: &mut egui::Ui) {
        let p = &self.previews[0];
        let time = match (&p.time_column, &p.time) {
            (Some(c), Some(t)) => {
                let mut s = format!(
                    "time column '{c}': dt {} s ({} Hz), jitter {:.2} %",
                    format_value(t.dt_s),
                    format_value(1.0 / t.dt_s),
                    100.0 * t.jitter
                );
                let lines = |v: &[u64]| {
                    v.iter()
                        .take(5)
                        .map(u64::to_string)
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                if t.gaps.is_empty() && t.backwards.is_empty() {
                    s += ", no gaps";
                }
                if !t.gaps.is_empty() {
                    let g: Vec<u64> = t.gaps.iter().map(|g| g.0).collect();
                    s += &format!(", {} gaps (lines {})", t.gaps.len(), lines(&g));
                }
                if !t.backwards.is_empty() {
                    s += &format!(
                        ", {} steps back (lines {})",
                        t.backwards.len(),
                        lines(&t.backwards)
                    );
                }
                s
            }
            _ => "no time column".to_string(),
        };
        ui.label(format!("{} rows · {time}", p.rows));
        egui::ScrollArea::horizontal()
            .id_salt("import-preview")
            .show(ui, |ui| {
                egui::Grid::new("import-rows").striped(true).show(ui, |ui| {
                    for n in &p.names {
                        ui.strong(n);
                    }
                    ui.end_row();
                    for row in &p.first_rows {
                        for f in row {
                            ui.monospace(f);
                        }
                        ui.end_row();
                    }
                });
            });
    }

    fn interval_ui(&mut self, ui: &mut egui::Ui) {
        let time = self.previews[0].time.as_ref().map(|t| t.dt_s);
        ui.horizontal(|ui| {
            ui.label("sample interval");
            if let Some(dt) = time {
                ui.radio_value(
                    &mut self.spec.interval,
                    Interval::TimeColumn,
                    format!("from the time column ({} s)", format_value(dt)),
                )
                .on_hover_text("Each file's own time column");
            }
            let typed = match self.spec.interval {
                Interval::Dt(dt) => Some(dt),
                Interval::TimeColumn => None,
            };
            if ui.radio(typed.is_some(), "typed").clicked() && typed.is_none() {
                self.spec.interval = Interval::Dt(time.unwrap_or(0.01));
            }
            if let Some(dt) = typed {
                let f = NumberField::new("dt", dt, 1e-9..=1e6)
                    .unit("s")
                    .tooltip("Sample interval (Enter applies)")
                    .width(70.0);
                if let Some(v) = f.show(ui) {
                    self.spec.interval = Interval::Dt(v);
                }
                let hz = NumberField::new("or rate", 1.0 / dt, 1e-6..=1e9)
                    .unit("Hz")
                    .tooltip("Sample rate (Enter applies)")
                    .width(70.0);
                if let Some(v) = hz.show(ui) {
                    self.spec.interval = Interval::Dt(1.0 / v);
                }
            }
        });
        ui.horizontal(|ui| {
            ui.label("samples are");
            for (k, text, tip) in [
                (
                    SampleKind::Increments,
                    "increments",
                    "The output's change over each sample (codes, or angle/velocity per sample)",
                ),
                (
                    SampleKind::Rate,
                    "rate",
                    "Angular rate or acceleration samples",
                ),
                (
                    SampleKind::Angle,
                    "angle / velocity",
                    "The cumulative output (integrated angle or velocity)",
                ),
            ] {
                ui.radio_value(&mut self.spec.input, k, text)
                    .on_hover_text(tip);
            }
        });
    }

    fn columns_ui(&mut self, ui: &mut egui::Ui) {
        self.limits_problem = None;
        let problem = &mut self.limits_problem;
        egui::Grid::new("import-columns").striped(true).show(ui, |ui| {
            for h in ["use", "column", "channel", "kind", "scale", "unit", "limits (report units)"] {
                ui.strong(h);
            }
            ui.end_row();
            for (c, limits) in self.spec.columns.iter_mut().zip(&mut self.limits) {
                ui.checkbox(&mut c.used, "").on_hover_text("Analyse this column");
                ui.label(&c.column);
                ui.add(egui::TextEdit::singleline(&mut c.name).desired_width(90.0)).on_hover_text("The channel's name in the plots and tables");
                egui::ComboBox::from_id_salt(("kind", &c.column))
                    .selected_text(sensor_name(c.sensor))
                    .show_ui(ui, |ui| {
                        for s in [SensorKind::Gyro, SensorKind::Accelerometer] {
                            if ui.selectable_value(&mut c.sensor, s, sensor_name(s)).changed() {
                                c.unit = Rate::of(s).next().expect("units of a kind");
                            }
                        }
                    });
                let scale = NumberField::new("×", c.scale, -1e12..=1e12).id_salt(&c.column).tooltip("Physical units per sample value (1 when the values are in the unit)").width(70.0);
                if let Some(v) = scale.show(ui) {
                    c.scale = v;
                }
                egui::ComboBox::from_id_salt(("unit", &c.column))
                    .selected_text(c.unit.label())
                    .show_ui(ui, |ui| {
                        for r in Rate::of(c.sensor) {
                            ui.selectable_value(&mut c.unit, r, r.label());
                        }
                    });
                let r = ui.add(egui::TextEdit::singleline(limits).hint_text("e.g. N=0.15 B=3").desired_width(150.0))
                    .on_hover_text("Datasheet limits, not more than, in report units (gyro: N deg/sqrt(h), B deg/h, ...)");
                match parse_limits(limits) {
                    Ok(l) => c.limits = l,
                    Err(e) => {
                        problem.get_or_insert(format!("{}: limits: {e}", c.name));
                        ui.painter().rect_stroke(r.rect.expand(1.0), 2.0, egui::Stroke::new(1.5, ui.visuals().error_fg_color), egui::StrokeKind::Outside);
                        r.on_hover_text(e);
                    }
                }
                ui.end_row();
            }
        });
    }
}
