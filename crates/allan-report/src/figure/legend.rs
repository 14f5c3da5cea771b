//! Beside each plot: the curves, the symbols' key, the decorated curve's read-off, in type
//! that shrinks when a grid cell is short.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::key::{Key, legend_key};
use super::page::{FigureError, FigurePanel};
use super::style::{INK, Scale, err, rgb};

/// Beside the plot: a swatch and name per curve, the symbols, and the decorated curve's
/// values (fitted, tangent bound).
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &FigurePanel,
    s: Scale,
) -> Result<(), FigureError> {
    // Smaller type when the legend would not fit beside the plot (a grid of panels).
    let rows = p.panel.traces.len() as f64 + 7.5 + p.panel.readout.len() as f64 + 1.5;
    let (_, h) = area.dim_in_pixel();
    let top = s.px(22.0);
    let room = f64::from(h) - f64::from(top) - f64::from(s.px(2.0));
    let s = Scale(s.0 * (room / (rows * f64::from(s.px(9.0)))).clamp(0.4, 1.0));
    let font = s.font(6.5).color(&INK);
    let line = s.px(9.0);
    let x = s.px(4.0);
    let tx = x + s.px(16.0);
    let mut y = top;
    let thin = s.px(0.6).max(1) as u32;
    for t in &p.panel.traces {
        let r = [(x, y + s.px(1.0)), (x + s.px(12.0), y + s.px(6.0))];
        area.draw(&Rectangle::new(r, rgb(t.rgb).filled()))
            .map_err(err)?;
        area.draw(&Text::new(t.name.clone(), (tx, y), font.clone()))
            .map_err(err)?;
        y += line;
    }
    y += line / 2;
    let [method, other] = &p.methods;
    let keys = legend_key(method, other, p.panel.confidence);
    for (key, text) in keys {
        let cy = y + s.px(3.5);
        let (x0, x1) = (x, x + s.px(12.0));
        let stroke = INK.stroke_width(thin);
        let r = s.px(1.8).max(2);
        let h = |a: i32, b: i32| PathElement::new([(a, cy), (b, cy)], stroke);
        match key {
            Key::Filled => area.draw(&Circle::new((x0 + s.px(6.0), cy), r, INK.filled())),
            Key::Hollow => area.draw(&Circle::new((x0 + s.px(6.0), cy), r, stroke)),
            Key::Bar => area.draw(&PathElement::new(
                [(x0 + s.px(6.0), y), (x0 + s.px(6.0), y + s.px(7.0))],
                stroke,
            )),
            Key::Solid => area.draw(&PathElement::new(
                [(x0, cy), (x1, cy)],
                INK.stroke_width(s.px(1.1).max(1) as u32),
            )),
            Key::Dashed => area
                .draw(&h(x0, x0 + s.px(3.0)))
                .and_then(|_| area.draw(&h(x0 + s.px(5.0), x0 + s.px(8.0))))
                .and_then(|_| area.draw(&h(x0 + s.px(10.0), x1))),
            Key::Dotted => (0..5).try_for_each(|k| {
                let c = (x0 + s.px(1.0 + 2.5 * f64::from(k)), cy);
                area.draw(&Circle::new(c, s.px(0.5).max(1), INK.filled()))
            }),
            Key::Squares => area.draw(&Rectangle::new(
                [(x0 + s.px(4.0), cy - r), (x0 + s.px(4.0) + 2 * r, cy + r)],
                stroke,
            )),
        }
        .map_err(err)?;
        area.draw(&Text::new(text, (tx, y), font.clone()))
            .map_err(err)?;
        y += line;
    }
    if let Some(name) = &p.panel.decorated {
        y += line / 2;
        area.draw(&Text::new(
            format!("{name} ({method})"),
            (x, y),
            font.clone(),
        ))
        .map_err(err)?;
        y += line;
        for text in &p.panel.readout {
            // Indented lines (an SVG would collapse the spaces) by position.
            let body = text.trim_start();
            let indent = s.px(2.0 * (text.len() - body.len()) as f64);
            area.draw(&Text::new(body.to_owned(), (x + indent, y), font.clone()))
                .map_err(err)?;
            y += line;
        }
    }
    Ok(())
}
