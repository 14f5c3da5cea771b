//! The log-log variance plot: points with their intervals, points left out of the fit
//! hollow, the fitted polynomial, and for one chosen curve each term's line with its slope
//! and the tangents at the characteristic slopes with the value read off, labels placed
//! clear of each other and of the data. The y range comes from the data and intervals.

use egui::{Align2, PointerButton};
use egui_plot::{Line, LineStyle, Plot, Points, VLine};

use super::axes::{decade_label, decade_marks_x, decade_marks_y};
use super::colors::term_color;
use super::drawn::{PlotCurve, PlotStyle, Y_AXIS_WIDTH, x_bounds};

/// What the user did on the plot.
pub struct PlotOutput {
    pub response: egui::Response,
    /// A tau range (s) dragged with the right button.
    pub tau_range: Option<(f64, f64)>,
}

/// The y range of the data and their intervals (never of the term lines), with a margin.
fn y_bounds(curves: &[PlotCurve<'_>], style: &PlotStyle<'_>) -> Option<(f64, f64)> {
    let values = curves.iter().flat_map(|c| {
        c.curve.points.iter().flat_map(move |p| {
            let (lo, hi) = p.ci.unwrap_or((p.avar, p.avar));
            [p.avar, lo, hi]
                .into_iter()
                .filter(|v| *v > 0.0 && v.is_finite())
                .map(move |v| v * c.k2)
        })
    });
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(style.y(v)), b.max(style.y(v)))
    });
    let margin = 0.08 * (hi - lo).max(0.5);
    (lo <= hi).then_some((lo - margin, hi + margin))
}

/// The curves plot.
pub fn curves_plot(
    ui: &mut egui::Ui,
    id: &str,
    curves: &[PlotCurve<'_>],
    style: &PlotStyle<'_>,
    height: f32,
) -> PlotOutput {
    let link = egui::Id::unique(("plot-link", style.link));
    let mut plot = Plot::new(id)
        .height(height)
        .x_axis_label("τ (s)")
        .y_axis_label(style.y_label.clone())
        .y_axis_min_width(Y_AXIS_WIDTH)
        .x_grid_spacer(decade_marks_x)
        .y_grid_spacer(decade_marks_y)
        .x_axis_formatter(|m, _| decade_label(m))
        .y_axis_formatter(|m, _| decade_label(m))
        .allow_boxed_zoom(false)
        .show_crosshair(false)
        .label_formatter(|_| None)
        .link_axis(link, [true, false])
        .link_cursor(link, [true, false]);
    if let Some((lo, hi)) = x_bounds(curves) {
        plot = plot.default_x_bounds(lo, hi);
    }
    if let Some((lo, hi)) = y_bounds(curves, style) {
        plot = plot.default_y_bounds(lo, hi);
    }
    // A new data extent (curves shown or hidden, another unit or quantity) starts from the
    // whole data again; otherwise the user's zoom stays.
    let extent = (x_bounds(curves), y_bounds(curves, style));
    let key = ui.make_persistent_id((id, "extent"));
    let changed = ui.data(|d| d.get_temp::<String>(key)) != Some(format!("{extent:?}"));
    ui.data_mut(|d| d.insert_temp(key, format!("{extent:?}")));
    if style.reset || changed {
        plot = plot.reset();
    }
    let neutral = term_color(ui.visuals());
    let response = plot.show(ui, |pui| {
        for c in curves {
            draw_curve(pui, c, style);
        }
        if let Some((lo, hi)) = style.tau_range {
            for x in [lo, hi] {
                pui.vline(
                    VLine::new("", x.log10())
                        .color(neutral.gamma_multiply(0.5))
                        .style(LineStyle::dashed_loose()),
                );
            }
        }
        let labels = match curves.iter().find(|c| Some(c.id) == style.decorated) {
            Some(c) => super::decorate::decorate(pui, c, curves, style, neutral),
            None => Vec::new(),
        };
        (pui.pointer_coordinate(), labels)
    });
    let (pointer, labels) = response.inner;
    // The labels over everything, on the plot's background, so no line cuts through them.
    let painter = ui.painter_at(*response.transform.frame());
    let bg = ui.visuals().extreme_bg_color.gamma_multiply(0.85);
    for (rect, text) in labels {
        painter.rect_filled(rect, 2.0, bg);
        painter.text(
            rect.center(),
            Align2::CENTER_CENTER,
            text,
            egui::FontId::proportional(12.0),
            neutral,
        );
    }
    super::readout::hover_readout(&response.response, &response.transform, curves, style);
    // Right-button drag: the fit's tau range.
    let r = &response.response;
    let drag_id = r.id.with("tau-drag");
    let mut tau_range = None;
    if r.drag_started_by(PointerButton::Secondary)
        && let Some(p) = pointer
    {
        ui.data_mut(|d| d.insert_temp(drag_id, p.x));
    }
    if r.drag_stopped_by(PointerButton::Secondary)
        && let (Some(start), Some(p)) = (ui.data(|d| d.get_temp::<f64>(drag_id)), pointer)
    {
        let (a, b) = (start.min(p.x), start.max(p.x));
        if b - a > 0.05 {
            tau_range = Some((10f64.powf(a), 10f64.powf(b)));
        }
    }
    PlotOutput {
        response: response.response,
        tau_range,
    }
}

fn draw_curve(pui: &mut egui_plot::PlotUi<'_>, c: &PlotCurve<'_>, style: &PlotStyle<'_>) {
    let fit = c.fits.and_then(|f| f.get(style.method));
    let pts = &c.curve.points;
    let used = |i: usize| match fit {
        Some(f) => f.used.get(i).copied().unwrap_or(false),
        None => pts[i].rel_error <= style.max_error,
    };
    let at = |i: usize| [pts[i].tau_s.log10(), style.y(pts[i].avar * c.k2)];
    if style.intervals {
        for p in pts {
            if let Some((lo, hi)) = p.ci.filter(|(lo, _)| *lo > 0.0) {
                let x = p.tau_s.log10();
                pui.line(
                    Line::new("", vec![[x, style.y(lo * c.k2)], [x, style.y(hi * c.k2)]])
                        .color(c.color.gamma_multiply(0.6))
                        .width(1.0)
                        .allow_hover(false),
                );
            }
        }
    }
    let filled: Vec<[f64; 2]> = (0..pts.len()).filter(|&i| used(i)).map(at).collect();
    let hollow: Vec<[f64; 2]> = (0..pts.len()).filter(|&i| !used(i)).map(at).collect();
    pui.points(
        Points::new("", filled)
            .color(c.color)
            .radius(3.5)
            .allow_hover(false),
    );
    pui.points(
        Points::new("", hollow)
            .color(c.color)
            .filled(false)
            .radius(3.5)
            .allow_hover(false),
    );
    let (Some(f), Some((x0, x1))) = (fit, x_bounds(std::slice::from_ref(c))) else {
        return;
    };
    let model: Vec<[f64; 2]> = (0..200)
        .map(|i| x0 + (x1 - x0) * f64::from(i) / 199.0)
        .map(|x| [x, style.y(f.coefficients.model(10f64.powf(x)) * c.k2)])
        .collect();
    pui.line(
        Line::new("", model)
            .color(c.color)
            .width(2.0)
            .allow_hover(false),
    );
}
