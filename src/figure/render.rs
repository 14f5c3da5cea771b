//! Print figures with plotters: one or more panels of the plot model, each with decade
//! axes, axis titles, its curves, term lines and tangents with their labels, a legend beside
//! the plot (never over the data) and optionally the residuals under it; as SVG (vector) or
//! PNG at a chosen size and resolution. Text is set in egui's own font (Ubuntu Light), so
//! the figure looks the same on every machine and needs no system fonts.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;
use plotters::style::FontStyle;

use super::clip::{clip_polyline, inside};
use super::labels::Placer;
use super::model::{MarkKind, Panel};

/// Font family name the figures register their font under.
const FAMILY: &str = "sans-serif";

/// A figure's size and resolution.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct FigureOptions {
    pub width_mm: f64,
    pub height_mm: f64,
    /// Pixels per inch of a PNG (an SVG is laid out at the CSS 96 per inch).
    pub dpi: f64,
    /// The residual panel under each plot.
    pub residuals: bool,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self {
            width_mm: 170.0,
            height_mm: 110.0,
            dpi: 300.0,
            residuals: true,
        }
    }
}

impl FigureOptions {
    /// Pixel size at `dpi`.
    pub fn pixels(&self, dpi: f64) -> (u32, u32) {
        let px = |mm: f64| (mm / 25.4 * dpi).round().clamp(16.0, 20_000.0) as u32;
        (px(self.width_mm), px(self.height_mm))
    }
}

/// One plot of a figure.
pub struct FigurePanel {
    pub title: String,
    pub y_label: String,
    pub panel: Panel,
    /// Names of the drawn method and the one beside it (legend, residual key).
    pub methods: [String; 2],
}

/// A figure: a title over a grid of panels.
pub struct Figure {
    pub title: String,
    pub panels: Vec<FigurePanel>,
}

#[derive(Debug, thiserror::Error)]
#[error("cannot draw the figure: {0}")]
pub struct FigureError(String);

fn err<E: std::fmt::Debug>(e: E) -> FigureError {
    FigureError(format!("{e:?}"))
}

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font shipped with egui; failing here is a bug.
        plotters::style::register_font(
            FAMILY,
            FontStyle::Normal,
            epaint_default_fonts::UBUNTU_LIGHT,
        )
        .unwrap_or_else(|_| panic!("egui's Ubuntu Light font does not load"));
    });
}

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
    Ok(out)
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
    let img = image::RgbImage::from_raw(w, h, rgb).ok_or_else(|| err("buffer size"))?;
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .map_err(err)?;
    Ok(bytes)
}

/// Sizes in pixels from points: `px` per point.
#[derive(Clone, Copy)]
struct Scale(f64);

impl Scale {
    fn px(self, pt: f64) -> i32 {
        (pt * self.0).round() as i32
    }
    fn font(self, pt: f64) -> FontDesc<'static> {
        FontDesc::new(FontFamily::Name(FAMILY), pt * self.0, FontStyle::Normal)
    }
}

const INK: RGBColor = RGBColor(0x30, 0x30, 0x30);
const GRID: RGBColor = RGBColor(0xdd, 0xdd, 0xdd);
const GRID_MINOR: RGBColor = RGBColor(0xf0, 0xf0, 0xf0);

fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    o: &FigureOptions,
    px_per_pt: f64,
) -> Result<(), FigureError> {
    let s = Scale(px_per_pt);
    root.fill(&WHITE).map_err(err)?;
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

/// Decade tick label: the same as the window's axes.
pub fn decade_text(log10: f64) -> String {
    let n = log10.round() as i32;
    match n {
        -2..=-1 => format!("{:.*}", (-n) as usize, 10f64.powi(n)),
        0..=3 => format!("{}", 10i64.pow(n as u32)),
        _ => format!("1e{n}"),
    }
}

/// A linear axis (of log10 values) with the given bold and light grid marks.
struct Axis {
    range: Range<f64>,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, (a, b): (i32, i32)) -> i32 {
        let f = (v - self.range.start) / (self.range.end - self.range.start);
        a + (f * f64::from(b - a)).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.max_num_points() == 0 {
            Vec::new()
        } else if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

/// Decades of `lo..hi`, every `step`-th, and the 2..9 minor marks when a decade is wide.
fn decades(lo: f64, hi: f64, max_labels: usize) -> (Vec<f64>, Vec<f64>) {
    let span = hi - lo;
    let step = [1, 2, 3, 5, 10]
        .into_iter()
        .find(|&k| span / f64::from(k) <= max_labels as f64)
        .unwrap_or(10);
    let major: Vec<f64> = ((lo.ceil() as i32)..=(hi.floor() as i32))
        .filter(|d| d.rem_euclid(step) == 0)
        .map(f64::from)
        .collect();
    let minor = if step == 1 {
        ((lo.floor() as i32)..=(hi.ceil() as i32))
            .flat_map(|d| (2..10).map(move |k| f64::from(d) + f64::from(k).log10()))
            .filter(|v| (lo..=hi).contains(v))
            .collect()
    } else {
        Vec::new()
    };
    (major, minor)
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
        egui::pos2(x as f32, y as f32)
    };
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    let area = egui::Rect::from_min_max(
        egui::pos2(xr.start as f32, yr.start as f32),
        egui::pos2(xr.end as f32, yr.end as f32),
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
        let size = egui::vec2(tw as f32 + s.px(3.0) as f32, th as f32 + s.px(1.5) as f32);
        let centres: Vec<egui::Pos2> = m
            .candidates
            .iter()
            .map(|&(q, dy)| to(q) + egui::vec2(0.0, dy * line_h))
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

/// Ticks of `-max..max` at 1, 2 or 5 times a power of ten, about five.
fn linear_ticks(max: f64) -> Vec<f64> {
    let raw = 2.0 * max / 5.0;
    let p = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * p)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * p);
    let n = (max / step).floor() as i32;
    (-n..=n).map(|k| f64::from(k) * step).collect()
}

fn draw_residuals<DB: DrawingBackend>(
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
        .y_label_formatter(&|v| format!("{v:.*}", decimals))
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

/// A symbol of the legend's key.
#[derive(Clone, Copy)]
enum Key {
    Filled,
    Hollow,
    Bar,
    Solid,
    Dashed,
    Dotted,
    Squares,
}

/// Beside the plot: a swatch and name per curve, the symbols, and the decorated curve's
/// values (fitted, tangent bound).
fn draw_legend<DB: DrawingBackend>(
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
    let keys = [
        (Key::Filled, format!("point used by the {method} fit")),
        (Key::Hollow, "left out (eq. (1) bound, τ range)".to_string()),
        (Key::Bar, "confidence interval (68 %)".to_string()),
        (Key::Solid, format!("fitted polynomial ({method})")),
        (Key::Dashed, "each term, its slope".to_string()),
        (Key::Dotted, "tangent: slope read-off (≤)".to_string()),
        (
            Key::Squares,
            format!("residuals: {method} filled, {other} squares"),
        ),
    ];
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
            area.draw(&Text::new(text.clone(), (x, y), font.clone()))
                .map_err(err)?;
            y += line;
        }
    }
    Ok(())
}
