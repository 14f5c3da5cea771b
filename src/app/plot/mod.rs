//! The log-log variance plot: points with their intervals, points left out of the fit
//! hollow, the fitted polynomial, and for one chosen curve each term's line with its slope
//! and the tangents at the characteristic slopes with the value read off, labels placed
//! clear of each other and of the data. The y range comes from the data and intervals.

pub(crate) mod axes;
pub(crate) mod colors;
pub(crate) mod decorate;
pub(crate) mod drawn;
pub(crate) mod limits;
pub(crate) mod readout;
pub(crate) mod residuals;

use egui::{Align2, Color32, PointerButton};
use egui_plot::{Line, LineStyle, Plot, Points, VLine};

use crate::app::plot::axes::log_log;
use crate::app::plot::colors::term_color;
use crate::app::plot::drawn::{PlotCurve, PlotStyle};
use crate::app::plot::limits::AxisLimits;
use allan_report::figure::{Panel, Trace};

/// What the user did on the plot.
pub struct PlotOutput {
    /// A tau range (s) dragged with the right button.
    pub tau_range: Option<(f64, f64)>,
    /// What the plot shows now.
    pub shown: AxisLimits,
}

/// The curves plot.
pub fn curves_plot(
    ui: &mut egui::Ui,
    id: &str,
    (curves, panel): (&[PlotCurve<'_>], &Panel),
    style: &PlotStyle<'_>,
    height: f32,
) -> PlotOutput {
    let link = egui::Id::unique(("plot-link", style.link));
    let mut plot = log_log(Plot::new(id).height(height), "τ (s)", style.y_label.clone())
        .show_crosshair(false)
        .label_formatter(|_| None)
        .link_axis(link, [true, false])
        .link_cursor(link, [true, false]);
    if let Some((lo, hi)) = panel.x_bounds {
        plot = plot.default_x_bounds(lo, hi);
    }
    if let Some((lo, hi)) = panel.y_bounds {
        plot = plot.default_y_bounds(lo, hi);
    }
    // A new data extent (curves shown or hidden, another unit or quantity) starts from the
    // whole data again; otherwise the user's zoom stays.
    let extent = (panel.x_bounds, panel.y_bounds);
    let key = ui.make_persistent_id((id, "extent"));
    let changed = ui.data(|d| d.get_temp::<String>(key)) != Some(format!("{extent:?}"));
    ui.data_mut(|d| d.insert_temp(key, format!("{extent:?}")));
    if style.reset || changed {
        plot = plot.reset();
    }
    let neutral = term_color(ui.visuals());
    let response = plot.show(ui, |pui| {
        crate::app::plot::axes::zoom_on_wheel(pui);
        if let Some(l) = style.set_limits {
            pui.set_plot_bounds(l.bounds());
        }
        for t in &panel.traces {
            draw_trace(pui, t);
        }
        if let Some(range) = style.tau_range {
            for x in <[f64; 2]>::from(range) {
                pui.vline(
                    VLine::new("", x.log10())
                        .color(neutral.gamma_multiply(0.5))
                        .style(LineStyle::dashed_loose()),
                );
            }
        }
        let labels = crate::app::plot::decorate::decorate(pui, panel, neutral);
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
    crate::app::plot::readout::hover_readout(
        &response.response,
        &response.transform,
        curves,
        style,
    );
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
        tau_range,
        shown: AxisLimits::shown(response.transform.bounds()),
    }
}

fn draw_trace(pui: &mut egui_plot::PlotUi<'_>, t: &Trace) {
    let color = Color32::from_rgb(t.rgb[0], t.rgb[1], t.rgb[2]);
    for seg in &t.intervals {
        pui.line(
            Line::new("", seg.to_vec())
                .color(color.gamma_multiply(0.6))
                .width(1.0)
                .allow_hover(false),
        );
    }
    for (pts, filled) in [(&t.filled, true), (&t.hollow, false)] {
        pui.points(
            Points::new("", pts.clone())
                .color(color)
                .filled(filled)
                .radius(3.5)
                .allow_hover(false),
        );
    }
    if !t.model.is_empty() {
        pui.line(
            Line::new("", t.model.clone())
                .color(color)
                .width(2.0)
                .allow_hover(false),
        );
    }
}
