//! The residual plot under the curves: `ln sigma^2 - ln p^2` of the chosen method (filled
//! circles) and of the method beside it in the table (hollow squares).

use allan_core::fit::FitMethod;
use egui::Color32;
use egui_plot::{HLine, MarkerShape, Plot, Points};

use super::axes::{decade_label, decade_marks_x, linear_marks};
use super::drawn::{PlotCurve, Y_AXIS_WIDTH, x_bounds};

pub fn residuals_plot(
    ui: &mut egui::Ui,
    link: &str,
    curves: &[PlotCurve<'_>],
    methods: [FitMethod; 2],
    height: f32,
    reset: bool,
) {
    let link = egui::Id::unique(("plot-link", link));
    let mut plot = Plot::new(("residuals", link))
        .height(height)
        .x_axis_label("τ (s)")
        .y_axis_label("residual")
        .y_axis_min_width(Y_AXIS_WIDTH)
        .x_grid_spacer(decade_marks_x)
        .y_grid_spacer(linear_marks)
        .x_axis_formatter(|m, _| decade_label(m))
        .show_crosshair(false)
        .label_formatter(|_| None)
        .allow_boxed_zoom(false)
        .link_axis(link, [true, false])
        .link_cursor(link, [true, false]);
    if let Some((lo, hi)) = x_bounds(curves) {
        plot = plot.default_x_bounds(lo, hi);
    }
    if reset {
        plot = plot.reset();
    }
    plot.show(ui, |pui| {
        pui.hline(HLine::new("", 0.0).color(Color32::GRAY));
        for c in curves {
            for (k, method) in methods.into_iter().enumerate() {
                let Some(f) = c.fits.and_then(|f| f.get(method)) else {
                    continue;
                };
                let pts: Vec<[f64; 2]> = c
                    .curve
                    .points
                    .iter()
                    .zip(&f.residuals)
                    .zip(&f.used)
                    .filter(|(_, used)| **used)
                    .filter_map(|((p, r), _)| r.map(|r| [p.tau_s.log10(), r]))
                    .collect();
                let shape = if k == 0 {
                    MarkerShape::Circle
                } else {
                    MarkerShape::Square
                };
                pui.points(
                    Points::new("", pts)
                        .shape(shape)
                        .filled(k == 0)
                        .color(c.color)
                        .radius(3.0)
                        .allow_hover(false),
                );
            }
        }
    });
}
