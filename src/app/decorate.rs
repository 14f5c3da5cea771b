//! The chosen curve's term lines (dashed, labelled with their slope) and tangents (dotted,
//! labelled with the value read off), and their labels placed clear of each other and of
//! the data.

use allan_core::units::to_report;
use egui::{Color32, Pos2};
use egui_plot::{Line, LineStyle, PlotPoint, PlotTransform};

use super::drawn::{PlotCurve, PlotStyle};
use super::labels::{Placer, text_size};
use super::numfmt::number;
use super::settings::Quantity;
use super::tangent::tangent;

/// Term lines and tangents of `c`, and their labels (screen rectangle, text) placed
/// clear of each other and of the points and fitted lines of every curve shown.
pub fn decorate(
    pui: &mut egui_plot::PlotUi<'_>,
    c: &PlotCurve<'_>,
    all: &[PlotCurve<'_>],
    style: &PlotStyle<'_>,
    neutral: Color32,
) -> Vec<(egui::Rect, String)> {
    let Some(fit) = c.fits.and_then(|f| f.get(style.method)) else {
        return Vec::new();
    };
    let t: PlotTransform = *pui.transform();
    let b = pui.plot_bounds();
    let (x0, x1, y0, y1) = (b.min()[0], b.max()[0], b.min()[1], b.max()[1]);
    let screen = |x: f64, y: f64| t.position_from_point(&PlotPoint::new(x, y));
    let xs: Vec<f64> = (0..=60)
        .map(|i| x0 + (x1 - x0) * f64::from(i) / 60.0)
        .collect();
    let points: Vec<Pos2> = all
        .iter()
        .flat_map(|o| o.curve.points.iter().map(move |p| (p, o.k2)))
        .map(|(p, k2)| screen(p.tau_s.log10(), style.y(p.avar * k2)))
        .collect();
    // The fitted lines too, sampled densely enough that no label fits between samples.
    let fine: Vec<f64> = (0..=240)
        .map(|i| x0 + (x1 - x0) * f64::from(i) / 240.0)
        .collect();
    let mut lines = Vec::new();
    for o in all {
        if let Some(f) = o.fits.and_then(|f| f.get(style.method)) {
            lines.extend(
                fine.iter()
                    .map(|&x| screen(x, style.y(f.coefficients.model(10f64.powf(x)) * o.k2))),
            );
        }
    }
    let mut placer = Placer::new(*t.frame(), points, lines);
    let mut labels = Vec::new();
    let slope_k = match style.quantity {
        Quantity::Variance => 1.0,
        Quantity::Deviation => 0.5,
    };
    let mut label = |text: String, centres: Vec<Pos2>| {
        if let Some(r) = placer.place(text_size(&text), &centres) {
            labels.push((r, text));
        }
    };
    if style.terms {
        for term in fit.terms.iter() {
            let Some(coef) = fit.coefficients.get(term).filter(|&v| v > 0.0) else {
                continue;
            };
            let y = |x: f64| style.y(term.value(coef, 10f64.powf(x)) * c.k2);
            let line: Vec<[f64; 2]> = xs
                .iter()
                .map(|&x| [x, y(x)])
                .filter(|p| p[1] > y0 - 1.0 && p[1] < y1 + 1.0)
                .collect();
            pui.line(
                Line::new("", line)
                    .color(neutral)
                    .style(LineStyle::dashed_dense())
                    .width(1.2)
                    .allow_hover(false),
            );
            // Below the term's line, where it is inside the plot; nearest first to where the
            // term dominates the fit (there the line meets the curve, so not at it).
            let share =
                |x: f64| term.value(coef, 10f64.powf(x)) / fit.coefficients.model(10f64.powf(x));
            let home = xs
                .iter()
                .copied()
                .max_by(|a, b| share(*a).total_cmp(&share(*b)))
                .unwrap_or(x0);
            let mut cands: Vec<f64> = xs.iter().copied().filter(|&x| share(x) < 0.5).collect();
            cands.sort_by(|a, b| (a - home).abs().total_cmp(&(b - home).abs()));
            let centres = [11.0, 27.0, 43.0]
                .iter()
                .flat_map(|&dy| cands.iter().map(move |&x| (x, dy)))
                .map(|(x, dy)| screen(x, y(x)) + egui::vec2(0.0, dy))
                .collect();
            let text = format!(
                "{} ({:+})",
                term.letter(),
                slope_k * f64::from(term.exponent())
            );
            label(text, centres);
        }
    }
    if style.tangents {
        for term in fit.terms.iter() {
            let Some(tg) = tangent(&c.curve.points, term, style.max_error) else {
                continue;
            };
            let y = |x: f64| style.y(10f64.powf(tg.at(x)) * c.k2);
            let seg: Vec<[f64; 2]> = [tg.log_tau - 1.0, tg.log_tau + 1.0]
                .iter()
                .map(|&x| [x, y(x)])
                .collect();
            pui.line(
                Line::new("", seg)
                    .color(neutral)
                    .style(LineStyle::dotted_loose())
                    .width(1.0)
                    .allow_hover(false),
            );
            let q = to_report(c.unit, term, tg.coefficient);
            let text = format!("{} ≤ {} {}", term.letter(), number(q.value), q.unit);
            let centres = [14.0, 30.0, 46.0, 62.0]
                .iter()
                .flat_map(|&dy| {
                    (0..12)
                        .flat_map(move |k| [(f64::from(k) * 0.08, dy), (-f64::from(k) * 0.08, dy)])
                })
                .map(|(dx, dy)| screen(tg.log_tau + dx, y(tg.log_tau + dx)) + egui::vec2(0.0, dy))
                .collect();
            label(text, centres);
        }
    }
    labels
}
