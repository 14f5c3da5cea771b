//! The decorated curve's term lines (dashed, labelled with their slope) and tangents
//! (dotted, labelled with the value read off), from the plot model, and their labels
//! placed clear of each other and of the data.

use egui::Color32;
use egui_plot::{Line, LineStyle, PlotPoint};

use allan_report::figure::labels::{Placer, text_size};
use allan_report::figure::{MarkKind, Panel};

/// Text height of `egui_plot`'s labels (points): the model's label offsets are in these.
const LINE_H: f32 = 16.0;

/// Draws the marks of `panel` and returns their labels (screen rectangle, text) placed
/// clear of each other and of the points and fitted lines of every curve shown.
pub fn decorate(
    pui: &mut egui_plot::PlotUi<'_>,
    panel: &Panel,
    neutral: Color32,
) -> Vec<(egui::Rect, String)> {
    let t = *pui.transform();
    let screen = |q: [f64; 2]| t.position_from_point(&PlotPoint::new(q[0], q[1]));
    let mut placer = Placer::new(
        *t.frame(),
        panel.points().map(screen).collect(),
        panel.model_points().map(screen).collect(),
    );
    let mut labels = Vec::new();
    for m in &panel.marks {
        let (style, width) = match m.kind {
            MarkKind::Term => (LineStyle::dashed_dense(), 1.2),
            MarkKind::Tangent => (LineStyle::dotted_loose(), 1.0),
        };
        pui.line(
            Line::new("", m.path.clone())
                .color(neutral)
                .style(style)
                .width(width)
                .allow_hover(false),
        );
        let centres: Vec<egui::Pos2> = m
            .candidates
            .iter()
            .map(|&(q, dy)| screen(q) + egui::vec2(0.0, dy * LINE_H))
            .collect();
        if let Some(r) = placer.place(text_size(&m.text), &centres) {
            labels.push((r, m.text.clone()));
        }
    }
    labels
}
