//! A number field that takes typed input: the text is kept while the field has focus and
//! committed on Enter or when focus leaves; a value out of range or not a number is
//! refused with a visible hint, and the last good value stays in force. A field only
//! passed through (Tab) commits nothing and shows the value as it is now, so a field whose
//! value another one changed never puts back the old one.

use std::ops::RangeInclusive;

/// The edit state of one field (egui's memory, keyed by the field's id).
#[derive(Clone, Default)]
struct Edit {
    text: String,
    error: Option<String>,
    /// Typed into since it took focus.
    edited: bool,
}

/// A labelled number field. The value shown is `value * display_factor` (100 for a
/// percentage), with `unit` after it.
pub struct NumberField<'a> {
    pub label: &'a str,
    pub value: f64,
    pub range: RangeInclusive<f64>,
    pub display_factor: f64,
    pub unit: &'a str,
    pub tooltip: &'a str,
    pub width: f32,
    /// Tells fields of the same label apart (rows of a table).
    pub id_salt: &'a str,
    /// No value yet and one is needed: the field is empty, outlined and says "required".
    pub required: bool,
    /// The field's name for screen readers (and tests) when `label` does not tell it apart.
    pub accessible_name: Option<&'a str>,
}

impl<'a> NumberField<'a> {
    pub fn new(label: &'a str, value: f64, range: RangeInclusive<f64>) -> Self {
        Self {
            label,
            value,
            range,
            display_factor: 1.0,
            unit: "",
            tooltip: "",
            width: 60.0,
            id_salt: "",
            required: false,
            accessible_name: None,
        }
    }

    /// Shown empty, outlined and marked "required" (the value is not used).
    pub fn required(self, required: bool) -> Self {
        Self { required, ..self }
    }

    pub fn accessible_name(self, name: &'a str) -> Self {
        Self {
            accessible_name: Some(name),
            ..self
        }
    }

    pub fn unit(self, unit: &'a str) -> Self {
        Self { unit, ..self }
    }

    pub fn tooltip(self, tooltip: &'a str) -> Self {
        Self { tooltip, ..self }
    }

    pub fn display_factor(self, display_factor: f64) -> Self {
        Self {
            display_factor,
            ..self
        }
    }

    pub fn width(self, width: f32) -> Self {
        Self { width, ..self }
    }

    pub fn id_salt(self, id_salt: &'a str) -> Self {
        Self { id_salt, ..self }
    }
}

impl NumberField<'_> {
    /// Draws the field; `Some(value)` when a new valid value was committed.
    pub fn show(self, ui: &mut egui::Ui) -> Option<f64> {
        let id = ui.make_persistent_id(("number-field", self.label, self.id_salt));
        let shown = |v: f64| format_value(v * self.display_factor);
        let mut edit: Edit = ui.data_mut(|d| d.get_temp(id)).unwrap_or_default();
        let mut committed = None;
        ui.horizontal(|ui| {
            let label = ui.label(self.label);
            let focused_before = ui.memory(|m| m.has_focus(id.with("edit")));
            if (!focused_before || !edit.edited) && edit.error.is_none() {
                edit.text = if self.required {
                    String::new()
                } else {
                    shown(self.value)
                };
            }
            let r = ui.add(
                egui::TextEdit::singleline(&mut edit.text)
                    .id(id.with("edit"))
                    .hint_text(if self.required { "required" } else { "" })
                    .desired_width(self.width),
            );
            let r = match self.accessible_name {
                Some(name) => r.accessible_name(name),
                None => r.labelled_by(label.id),
            }
            .on_hover_text(self.tooltip);
            if !self.unit.is_empty() {
                ui.label(self.unit);
            }
            if r.changed() {
                edit.edited = true;
            }
            let enter = r.has_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if (r.lost_focus() || enter) && (edit.edited || edit.error.is_some()) {
                edit.edited = false;
                match parse(&edit.text) {
                    Some(v) if self.range.contains(&(v / self.display_factor)) => {
                        edit.error = None;
                        edit.text = shown(v / self.display_factor);
                        if self.required || v / self.display_factor != self.value {
                            committed = Some(v / self.display_factor);
                        }
                    }
                    Some(_) => {
                        edit.error = Some(format!(
                            "must be {} .. {}{}",
                            shown(*self.range.start()),
                            shown(*self.range.end()),
                            if self.unit.is_empty() {
                                String::new()
                            } else {
                                format!(" {}", self.unit)
                            }
                        ));
                    }
                    None if self.required && edit.text.trim().is_empty() => edit.error = None,
                    None => edit.error = Some(format!("'{}' is not a number", edit.text.trim())),
                }
            }
            if self.required && edit.error.is_none() {
                ui.painter().rect_stroke(
                    r.rect.expand(1.0),
                    2.0,
                    egui::Stroke::new(1.5, ui.visuals().warn_fg_color),
                    egui::StrokeKind::Outside,
                );
            }
            if let Some(e) = &edit.error {
                ui.painter().rect_stroke(
                    r.rect.expand(1.0),
                    2.0,
                    egui::Stroke::new(1.5, ui.visuals().error_fg_color),
                    egui::StrokeKind::Outside,
                );
                ui.colored_label(ui.visuals().error_fg_color, e);
            }
        });
        ui.data_mut(|d| d.insert_temp(id, edit));
        committed
    }
}

/// A number as typed: a decimal point or comma, an exponent.
fn parse(text: &str) -> Option<f64> {
    text.trim()
        .replace(',', ".")
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
}

/// Up to 6 significant digits, no trailing zeros.
pub fn format_value(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e6).contains(&a) {
        let d = (5 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.d$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    } else {
        format!("{v:e}")
    }
}

/// A one-line label that never widens its panel: cut to the width there is with "…", the
/// whole text on hover (egui shows an elided label's text as its tooltip).
pub fn elided(ui: &mut egui::Ui, text: impl Into<egui::WidgetText>) -> egui::Response {
    ui.add(egui::Label::new(text).truncate())
}

/// For a side panel's content: text cut to the width there is ("…", whole on hover for
/// labels), so no line asks the panel (which egui lets grow to fit content) for more.
pub fn hold_width(ui: &mut egui::Ui) {
    ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Truncate);
}

/// A busy indicator that turns ten times a second: egui's spinner repaints the whole window
/// every frame, which takes the cores from the analysis where the drawing is done in
/// software (a remote desktop, Xvfb).
pub fn busy(ui: &mut egui::Ui) {
    const STEP_S: f64 = 0.1;
    let size = ui.spacing().interact_size.y * 0.7;
    let (rect, _) = ui.allocate_exact_size(egui::vec2(size, size), egui::Sense::hover());
    let t = ui.input(|i| i.time);
    let start = (t / STEP_S).floor() * STEP_S * 4.0;
    let radius = size * 0.4;
    let points: Vec<egui::Pos2> = (0..=16)
        .map(|i| {
            let a = start + i as f64 / 16.0 * 4.0;
            rect.center() + radius * egui::vec2(a.cos() as f32, a.sin() as f32)
        })
        .collect();
    let color = ui.visuals().strong_text_color();
    ui.painter()
        .add(egui::Shape::line(points, egui::Stroke::new(2.0, color)));
    ui.ctx()
        .request_repaint_after(std::time::Duration::from_secs_f64(STEP_S));
}

/// `names` with the long beginning they all share cut to "…" at a word break (`_ - . `
/// or a space), so that where they differ stays in view in a narrow list: the run files
/// of one test campaign often differ only after a long common prefix. Unchanged when the
/// shared part is short (under 12 characters) or there is one name.
pub fn distinct_tails(names: &[&str]) -> Vec<String> {
    let shared = match names {
        [first, rest @ ..] if !rest.is_empty() => rest.iter().fold(first.len(), |n, s| {
            first
                .char_indices()
                .zip(s.chars())
                .take_while(|((i, a), b)| *i < n && a == b)
                .last()
                .map_or(0, |((i, a), _)| i + a.len_utf8())
        }),
        _ => 0,
    };
    let cut = names
        .first()
        .and_then(|first| first[..shared].rfind(['_', '-', '.', ' ']))
        .map_or(0, |i| i + 1);
    names
        .iter()
        .map(|n| {
            if cut >= 12 {
                format!("…{}", &n[cut..])
            } else {
                (*n).to_owned()
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_numbers() {
        assert_eq!(parse(" 20 "), Some(20.0));
        assert_eq!(parse("0,5"), Some(0.5));
        assert_eq!(parse("1e-3"), Some(1e-3));
        assert_eq!(parse("x"), None);
        assert_eq!(format_value(10.0), "10");
        assert_eq!(format_value(0.004), "0.004");
        assert_eq!(format_value(2.5e-7), "2.5e-7");
    }

    #[test]
    fn shared_beginnings_are_cut_at_a_word_break() {
        let names = [
            "gx imu_static_run_2026-12-01_lab",
            "gx imu_static_run_2026-12-02_lab",
        ];
        assert_eq!(distinct_tails(&names), ["…01_lab", "…02_lab"]);
        // A short shared part stays.
        assert_eq!(
            distinct_tails(&["gx run1", "gx run2"]),
            ["gx run1", "gx run2"]
        );
        assert_eq!(
            distinct_tails(&["only one name here"]),
            ["only one name here"]
        );
        // Multi-byte characters are cut on their boundaries.
        let greek = ["ττττ ττττ ττττ α", "ττττ ττττ ττττ β"];
        assert_eq!(distinct_tails(&greek), ["…α", "…β"]);
    }
}
