//! The residual panel under a plot: `ln sigma^2 - ln p^2` of the used points, of the drawn
//! method (filled circles) and of the one beside it (hollow squares), on the plot's tau axis.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::{Axis, decade_text, linear_ticks};
use super::page::{FigureError, FigurePanel};
use super::style::{GRID, INK, Scale, err, rgb};

pub fn draw_residuals<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &FigurePanel,
    (x0, x1): (f64, f64),
    xmaj: &[f64],
    s: Scale,
) -> Result<(), FigureError> {
    let max = p
        .panel
        .traces
        .iter()
        .flat_map(|t| t.residuals.iter().flatten().map(|q| q[1].abs()))
        .fold(0.0f64, f64::max)
        .max(0.05)
        * 1.15;
    let ticks = linear_ticks(max);
    let step = ticks.get(1).zip(ticks.first()).map_or(1.0, |(b, a)| b - a);
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let mut chart = ChartBuilder::on(area)
        .margin(s.px(4.0))
        .margin_top(0)
        .x_label_area_size(s.px(20.0))
        .y_label_area_size(s.px(34.0))
        .build_cartesian_2d(
            Axis {
                range: x0..x1,
                bold: xmaj.to_vec(),
                light: Vec::new(),
            },
            Axis {
                range: -max..max,
                bold: ticks,
                light: Vec::new(),
            },
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_label_formatter(&|v| decade_text(*v))
        .y_label_formatter(&|v| format!("{v:.decimals$}"))
        .label_style(s.font(7.0).color(&INK))
        .axis_desc_style(s.font(8.0).color(&INK))
        .x_desc("τ (s)")
        .y_desc("ln σ² − ln p²")
        .bold_line_style(GRID)
        .light_line_style(WHITE)
        .axis_style(INK)
        .draw()
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], INK.mix(0.5)))
        .map_err(err)?;
    let r = s.px(1.6).max(2);
    for t in &p.panel.traces {
        let c = rgb(t.rgb);
        let pts = |k: usize| t.residuals[k].iter().map(|q| (q[0], q[1]));
        chart
            .draw_series(pts(0).map(|q| Circle::new(q, r, c.filled())))
            .map_err(err)?;
        chart
            .draw_series(pts(1).map(|q| {
                EmptyElement::at(q)
                    + Rectangle::new([(-r, -r), (r, r)], c.stroke_width(s.px(0.6).max(1) as u32))
            }))
            .map_err(err)?;
    }
    Ok(())
}
