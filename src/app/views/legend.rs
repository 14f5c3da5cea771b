//! The curves view's legend: the chosen curve's read-off first, the symbols explained
//! once, a row per drawn curve (run names from where they differ), and why a channel has
//! no mean curve where one was asked for.

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::model::keys::CurveId;
use crate::app::model::settings::other_method;
use crate::app::plot::colors::term_color;
use crate::app::plot::drawn::{PlotCurve, PlotStyle};
use crate::app::widgets;
use allan_report::figure::Panel;
use allan_report::figure::key::{Key, legend_key};

/// Why a channel asked to be drawn as its mean has none (its runs are drawn instead).
pub fn mean_notes(model: &Model, ids: &[CurveId]) -> Vec<String> {
    if !model.settings.plot.runs.mean() {
        return Vec::new();
    }
    let mut seen: Vec<(u64, usize)> = Vec::new();
    let mut notes = Vec::new();
    for id in ids {
        if seen.contains(&(id.source, id.channel)) {
            continue;
        }
        seen.push((id.source, id.channel));
        let Some(s) = model.sources.iter().find(|s| s.id == id.source) else {
            continue;
        };
        if let (true, Some(e)) = (s.runs() > 1, s.mean_error(id.channel)) {
            let name = &s.unit.spec.channels[id.channel].name;
            notes.push(format!("{name}: no mean curve: {e}"));
        }
    }
    notes
}

/// The legend: the chosen curve's read-off (coefficients and tangents) first, where no
/// number of curves can push it away, then the symbols, then a swatch and name per run
/// (click: terms and tangents for it; × hides it).
pub fn legend_ui(
    ui: &mut egui::Ui,
    curves: &[PlotCurve<'_>],
    drawn: &Panel,
    style: &PlotStyle<'_>,
    out: &mut Vec<Command>,
) {
    let method = style.method.label();
    let neutral = term_color(ui.visuals());
    // Folded where the legend is short, so that the curves' rows stay in view.
    let tall = ui.available_height() > 560.0;
    if let Some(name) = &drawn.decorated {
        // The estimator named with the fit: the curves drawn are of it.
        let estimator = curves
            .iter()
            .find(|c| c.id.is_some() && c.id == style.decorated)
            .map_or(String::new(), |c| format!(", {}", c.curve.estimator));
        egui::CollapsingHeader::new(
            egui::RichText::new(format!("{name} ({method}{estimator})")).strong(),
        )
        .id_salt("legend-readout")
        .default_open(true)
        .show(ui, |ui| {
            for line in &drawn.readout {
                // Numbers wrap, never cut.
                ui.add(egui::Label::new(egui::RichText::new(line).small().color(neutral)).wrap());
            }
        });
        ui.separator();
    }
    let other = other_method(style.method).label();
    // The residuals' symbols are said over their plot. Means alone have no fit: their
    // points are only within the error bound or not.
    let fitted = curves.iter().any(|c| c.id.is_some());
    egui::CollapsingHeader::new(egui::RichText::new("Symbols").strong())
        .id_salt("legend-symbols")
        .default_open(tall)
        .show(ui, |ui| {
            symbols_ui(ui, method, other, drawn.confidence, fitted, neutral);
        });
    ui.separator();
    ui.strong(format!("Curves ({})", curves.len()));
    curve_rows(ui, curves, style, out);
}

/// The symbols of the plot, explained.
fn symbols_ui(
    ui: &mut egui::Ui,
    method: &str,
    other: &str,
    confidence: Option<f64>,
    fitted: bool,
    neutral: egui::Color32,
) {
    for (key, text) in legend_key(method, other, confidence)
        .into_iter()
        .filter(|(k, _)| *k != Key::Squares)
        .filter(|(k, _)| fitted || matches!(k, Key::Filled | Key::Hollow | Key::Bar))
        .map(|(k, text)| match k {
            Key::Filled if !fitted => (k, "point within the error bound".to_owned()),
            Key::Hollow if !fitted => (k, "beyond the error bound".to_owned()),
            _ => (k, text),
        })
    {
        ui.horizontal(|ui| {
            let (rect, _) = ui.allocate_exact_size(egui::vec2(22.0, 12.0), egui::Sense::hover());
            key.paint(ui.painter(), rect, neutral);
            ui.label(egui::RichText::new(text).small());
        });
    }
}

/// One row per shown curve: swatch, name (chooses it), × (hides it).
fn curve_rows(
    ui: &mut egui::Ui,
    curves: &[PlotCurve<'_>],
    style: &PlotStyle<'_>,
    out: &mut Vec<Command>,
) {
    let names: Vec<&str> = curves.iter().map(|c| c.name.as_str()).collect();
    for (c, shown) in curves.iter().zip(widgets::distinct_tails(&names)) {
        ui.horizontal(|ui| {
            let (rect, _) = ui.allocate_exact_size(egui::vec2(14.0, 10.0), egui::Sense::hover());
            ui.painter().rect_filled(rect, 2.0, c.color);
            let Some(id) = c.id else {
                // A mean: not fitted (the table averages the runs' fits instead).
                ui.label(shown).on_hover_text(format!(
                    "{}: the runs' curves averaged, with an interval for their noise and \
                     their scatter; not fitted (the table averages the runs' own fits); \
                     filled points are within the error bound",
                    c.name
                ));
                return;
            };
            if ui
                .selectable_label(style.decorated == Some(id), shown)
                .on_hover_text(format!(
                    "{}: click to draw the term lines and tangents for this curve",
                    c.name
                ))
                .clicked()
            {
                out.push(Command::Select(id));
            }
            if ui
                .small_button("×")
                .on_hover_text("Hide this curve")
                .clicked()
            {
                out.push(Command::SetVisible(vec![(id, false)]));
            }
        });
    }
}

/// How the window paints a symbol of the key.
trait Paint {
    fn paint(self, p: &egui::Painter, r: egui::Rect, color: egui::Color32);
}

impl Paint for Key {
    fn paint(self, p: &egui::Painter, r: egui::Rect, color: egui::Color32) {
        let c = r.center();
        let stroke = egui::Stroke::new(1.5, color);
        let h = |x0: f32, x1: f32| [egui::pos2(x0, c.y), egui::pos2(x1, c.y)];
        match self {
            Self::Filled => {
                p.circle_filled(c, 3.5, color);
            }
            Self::Hollow => {
                p.circle_stroke(c, 3.5, stroke);
            }
            Self::Bar => {
                p.line_segment(
                    [egui::pos2(c.x, r.top()), egui::pos2(c.x, r.bottom())],
                    stroke,
                );
            }
            Self::Solid => {
                p.line_segment(h(r.left(), r.right()), egui::Stroke::new(2.0, color));
            }
            Self::Dashed => {
                for k in 0..3 {
                    let x = r.left() + 8.0 * k as f32;
                    p.line_segment(h(x, x + 5.0), stroke);
                }
            }
            Self::Dotted => {
                for k in 0..5 {
                    p.circle_filled(egui::pos2(r.left() + 2.0 + 4.5 * k as f32, c.y), 1.0, color);
                }
            }
            Self::Squares => {
                p.rect_stroke(
                    egui::Rect::from_center_size(c, egui::vec2(6.0, 6.0)),
                    0.0,
                    stroke,
                    egui::StrokeKind::Middle,
                );
            }
        }
    }
}
