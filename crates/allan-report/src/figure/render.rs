//! Print figures with plotters: one or more panels of the plot model, each with decade
//! axes, axis titles, its curves, term lines and tangents with their labels, a legend beside
//! the plot (never over the data) and optionally the residuals under it; as SVG (vector) or
//! PNG at a chosen size and resolution. Text is set in egui's own font (Ubuntu Light), so
//! the figure looks the same on every machine and needs no system fonts.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::{Axis, decade_text, decades};
use super::clip::{clip_polyline, inside};
use super::labels::Placer;
use super::legend::draw_legend;
use super::page::{Figure, FigureError, FigureOptions, FigurePanel};
use super::plot::MarkKind;
use super::residuals::draw_residuals;
use super::style::{GRID, GRID_MINOR, INK, Scale, err, register_font, rgb};

/// The figure as an SVG document.
pub fn svg(fig: &Figure, o: &FigureOptions) -> Result<String, FigureError> {
    register_font();
    let size = o.pixels(96.0);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        draw(&root, fig, o, 96.0 / 72.0)?;
        root.present().map_err(err)?;
    }
    if !fig.metadata.is_empty() {
        let meta = fig
            .metadata
            .iter()
            .map(|l| xml_text(l))
            .collect::<Vec<_>>()
            .join("\n");
        let at = out
            .find("<svg")
            .and_then(|i| out[i..].find('>').map(|j| i + j + 1))
            .ok_or(FigureError::NoSvgElement)?;
        out.insert_str(at, &format!("\n<metadata>\n{meta}\n</metadata>"));
    }
    Ok(out)
}

/// `text` for an XML element's content.
fn xml_text(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The figure as a PNG image of `o.pixels(o.dpi)`.
pub fn png(fig: &Figure, o: &FigureOptions) -> Result<Vec<u8>, FigureError> {
    register_font();
    let (w, h) = o.pixels(o.dpi);
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        draw(&root, fig, o, o.dpi / 72.0)?;
        root.present().map_err(err)?;
    }
    let img = image::RgbImage::from_raw(w, h, rgb).ok_or(FigureError::Buffer {
        width: w,
        height: h,
    })?;
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )?;
    Ok(bytes)
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    o: &FigureOptions,
    px_per_pt: f64,
) -> Result<(), FigureError> {
    let s = Scale(px_per_pt);
    root.fill(&WHITE).map_err(err)?;
    let root = &draw_caption(root, &fig.caption, s)?;
    // A little room above the title: its glyphs reach above the font's top line.
    let body = if fig.title.is_empty() {
        root.clone()
    } else {
        root.margin(s.px(4.0), 0, 0, 0)
            .titled(&fig.title, s.font(10.5).color(&INK))
            .map_err(err)?
    };
    let n = fig.panels.len().max(1);
    let cols = if n == 1 {
        1
    } else if n <= 4 {
        2
    } else {
        3
    };
    let rows = n.div_ceil(cols);
    let cells = body.split_evenly((rows, cols));
    for (cell, p) in cells.iter().zip(&fig.panels) {
        draw_panel(cell, p, o, s)?;
    }
    Ok(())
}

/// Writes `caption` at the foot of `root` (wrapped at word breaks to its width, 6 pt, grey)
/// and gives back the area above it.
fn draw_caption<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    caption: &str,
    s: Scale,
) -> Result<DrawingArea<DB, Shift>, FigureError> {
    if caption.is_empty() {
        return Ok(root.clone());
    }
    let font = s.font(6.0).color(&RGBColor(0x60, 0x60, 0x60));
    let (w, h) = root.dim_in_pixel();
    let room = w as i32 - 2 * s.px(6.0);
    let mut lines: Vec<String> = Vec::new();
    for word in caption.split(' ') {
        let longer = match lines.last() {
            Some(l) => format!("{l} {word}"),
            None => word.to_owned(),
        };
        let fits = root
            .estimate_text_size(&longer, &font)
            .map_or(true, |(lw, _)| lw as i32 <= room);
        match lines.last_mut() {
            Some(l) if fits => *l = longer,
            _ => lines.push(word.to_owned()),
        }
    }
    let line_h = s.px(8.0);
    let foot_h = line_h * lines.len() as i32 + s.px(3.0);
    let (body, foot) = root.split_vertically(h as i32 - foot_h);
    for (i, l) in lines.iter().enumerate() {
        foot.draw(&Text::new(
            l.as_str(),
            (s.px(6.0), i as i32 * line_h),
            font.clone(),
        ))
        .map_err(err)?;
    }
    Ok(body)
}

fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    p: &FigurePanel,
    o: &FigureOptions,
    s: Scale,
) -> Result<(), FigureError> {
    let (w, h) = cell.dim_in_pixel();
    // The legend beside the plot: about 46 mm, at most 42 % of the cell.
    let legend_w = (f64::from(w) * 0.42).min(f64::from(s.px(130.0)));
    let (plots, legend) = cell.split_horizontally(w - legend_w as u32);
    let (main, resid) = if o.residuals {
        let (a, b) = plots.split_vertically((f64::from(h) * 0.70) as u32);
        (a, Some(b))
    } else {
        (plots, None)
    };
    let (Some((x0, x1)), Some((y0, y1))) = (p.panel.x_bounds, p.panel.y_bounds) else {
        return Ok(());
    };
    let (xmaj, xmin) = decades(x0, x1, 8);
    let (ymaj, ymin) = decades(y0, y1, 7);
    let tick = s.font(7.0).color(&INK);
    let title = s.font(8.0).color(&INK);
    let mut chart = ChartBuilder::on(&main)
        .caption(&p.title, s.font(8.5).color(&INK))
        .margin(s.px(4.0))
        .margin_top(s.px(6.0))
        .x_label_area_size(if resid.is_some() {
            s.px(4.0)
        } else {
            s.px(20.0)
        })
        .y_label_area_size(s.px(34.0))
        .build_cartesian_2d(
            Axis {
                range: x0..x1,
                bold: xmaj.clone(),
                light: xmin,
            },
            Axis {
                range: y0..y1,
                bold: ymaj,
                light: ymin,
            },
        )
        .map_err(err)?;
    let no_label = |_: &f64| String::new();
    let mut mesh = chart.configure_mesh();
    mesh.x_label_formatter(&|v| decade_text(*v))
        .y_label_formatter(&|v| decade_text(*v))
        .label_style(tick.clone())
        .axis_desc_style(title.clone())
        .y_desc(&p.y_label)
        .bold_line_style(GRID)
        .light_line_style(GRID_MINOR)
        .axis_style(INK);
    // With the residuals under it, the tau labels are theirs.
    if resid.is_some() {
        mesh.x_label_formatter(&no_label);
    } else {
        mesh.x_desc("τ (s)");
    }
    mesh.draw().map_err(err)?;
    let bx = ((x0, x1), (y0, y1));
    let thin = s.px(0.6).max(1) as u32;
    for t in &p.panel.traces {
        let c = rgb(t.rgb);
        for seg in &t.intervals {
            for part in clip_polyline(seg, bx) {
                let pts: Vec<(f64, f64)> = part.iter().map(|q| (q[0], q[1])).collect();
                chart
                    .draw_series(LineSeries::new(pts, c.mix(0.6).stroke_width(thin)))
                    .map_err(err)?;
            }
        }
        for part in clip_polyline(&t.model, bx) {
            let pts: Vec<(f64, f64)> = part.iter().map(|q| (q[0], q[1])).collect();
            chart
                .draw_series(LineSeries::new(
                    pts,
                    c.stroke_width(s.px(1.1).max(1) as u32),
                ))
                .map_err(err)?;
        }
        let r = s.px(1.8).max(2);
        let at = |q: &[f64; 2]| (q[0], q[1]);
        chart
            .draw_series(
                t.filled
                    .iter()
                    .filter(|q| inside(q, bx))
                    .map(|q| Circle::new(at(q), r, c.filled())),
            )
            .map_err(err)?;
        chart
            .draw_series(
                t.hollow
                    .iter()
                    .filter(|q| inside(q, bx))
                    .map(|q| Circle::new(at(q), r, c.stroke_width(thin))),
            )
            .map_err(err)?;
    }
    let dot = s.px(0.5).max(1);
    for m in &p.panel.marks {
        for part in clip_polyline(&m.path, bx) {
            let pts: Vec<(f64, f64)> = part.iter().map(|q| (q[0], q[1])).collect();
            let style = INK.stroke_width(thin);
            match m.kind {
                MarkKind::Term => chart
                    .draw_series(DashedLineSeries::new(pts, s.px(3.0), s.px(2.0), style))
                    .map(|_| ()),
                MarkKind::Tangent => chart
                    .draw_series(DottedLineSeries::new(pts, 0, s.px(2.5), move |c| {
                        Circle::new(c, dot, INK.filled())
                    }))
                    .map(|_| ()),
            }
            .map_err(err)?;
        }
    }
    draw_labels(&chart, cell, p, s)?;
    if let Some(resid) = resid {
        draw_residuals(&resid, p, (x0, x1), &xmaj, s)?;
    }
    draw_legend(&legend, p, s)
}

/// The marks' labels, placed clear of each other and the points (as in the window).
fn draw_labels<DB: DrawingBackend, X, Y>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    cell: &DrawingArea<DB, Shift>,
    p: &FigurePanel,
    s: Scale,
) -> Result<(), FigureError>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let to = |q: [f64; 2]| {
        let (x, y) = chart.backend_coord(&(q[0], q[1]));
        emath::pos2(x as f32, y as f32)
    };
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let area = emath::Rect::from_min_max(
        emath::pos2(xr.start as f32, yr.start as f32),
        emath::pos2(xr.end as f32, yr.end as f32),
    );
    let (cx, cy) = cell.get_base_pixel();
    let mut placer = Placer::new(
        area,
        p.panel.points().map(to).collect(),
        p.panel.model_points().map(to).collect(),
    );
    let font = s.font(6.5);
    let line_h = s.px(9.0) as f32;
    for m in &p.panel.marks {
        let (tw, th) = cell
            .estimate_text_size(&m.text, &font.clone().into_text_style(cell))
            .map_err(err)?;
        // 12 % wider than set in Ubuntu Light: an SVG viewer without it sets a wider font.
        let size = emath::vec2(
            tw as f32 * 1.12 + s.px(3.0) as f32,
            th as f32 + s.px(1.5) as f32,
        );
        let centres: Vec<emath::Pos2> = m
            .candidates
            .iter()
            .map(|&(q, dy)| to(q) + emath::vec2(0.0, dy * line_h))
            .collect();
        let Some(r) = placer.place(size, &centres) else {
            continue;
        };
        // The cell's coordinates are relative to its corner.
        let rel = |x: f32, y: f32| (x as i32 - cx, y as i32 - cy);
        cell.draw(&Rectangle::new(
            [rel(r.min.x, r.min.y), rel(r.max.x, r.max.y)],
            WHITE.mix(0.85).filled(),
        ))
        .map_err(err)?;
        let style = font
            .clone()
            .color(&INK)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            ));
        let c = r.center();
        cell.draw(&Text::new(m.text.clone(), rel(c.x, c.y), style))
            .map_err(err)?;
    }
    Ok(())
}
