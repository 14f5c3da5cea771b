//! The residual plot under the curves: `ln sigma^2 - ln p^2` of the chosen method (filled
//! circles) and of the method beside it in the table (hollow squares).

use egui::Color32;
use egui_plot::{HLine, MarkerShape, Plot, Points};

use crate::app::plot::axes::{
    decade_label, decade_marks_x, linear_label, linear_marks, zoom_on_wheel,
};
use crate::app::plot::drawn::Y_AXIS_WIDTH;
use allan_report::figure::Panel;

pub fn residuals_plot(ui: &mut egui::Ui, link: &str, panel: &Panel, height: f32, reset: bool) {
    let link = egui::Id::unique(("plot-link", link));
    let mut plot = Plot::new(("residuals", link))
        .height(height)
        .x_axis_label("τ (s)")
        .y_axis_label("residual")
        .y_axis_min_width(Y_AXIS_WIDTH)
        .x_grid_spacer(decade_marks_x)
        .y_grid_spacer(linear_marks)
        .y_axis_formatter(|m, _| linear_label(m))
        .x_axis_formatter(|m, _| decade_label(m))
        .show_crosshair(false)
        .label_formatter(|_| None)
        .allow_boxed_zoom(false)
        .allow_scroll(false)
        .link_axis(link, [true, false])
        .link_cursor(link, [true, false]);
    if let Some((lo, hi)) = panel.x_bounds {
        plot = plot.default_x_bounds(lo, hi);
    }
    if reset {
        plot = plot.reset();
    }
    plot.show(ui, |pui| {
        zoom_on_wheel(pui);
        pui.hline(HLine::new("", 0.0).color(Color32::GRAY));
        for t in &panel.traces {
            let color = Color32::from_rgb(t.rgb[0], t.rgb[1], t.rgb[2]);
            for (k, pts) in t.residuals.iter().enumerate() {
                let shape = if k == 0 {
                    MarkerShape::Circle
                } else {
                    MarkerShape::Square
                };
                pui.points(
                    Points::new("", pts.clone())
                        .shape(shape)
                        .filled(k == 0)
                        .color(color)
                        .radius(3.0)
                        .allow_hover(false),
                );
            }
        }
    });
}
