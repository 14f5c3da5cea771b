//! The log-log variance plot (points with intervals, points left out of the fit drawn
//! hollow, the fitted polynomial, each term's line with its slope, tangents at the
//! characteristic slopes with the value read off) and the residual plot under it.

use allan_core::fit::{Fit, FitMethod};
use allan_core::units::{RateUnit, to_report};
use allan_core::{AllanVariance, Term};
use egui::{Color32, PointerButton};
use egui_plot::{
    HoverPosition, Legend, Line, LineStyle, MarkerShape, Plot, PlotPoint, Points, Text,
};

use super::axes::{decade_label, decade_marks, number};

/// One curve as drawn: the variance, its fits in [`FitMethod::ALL`] order, how it is
/// named and coloured.
pub struct PlotCurve<'a> {
    pub name: String,
    pub color: Color32,
    pub curve: &'a AllanVariance,
    pub fits: Option<&'a [Fit]>,
    pub unit: &'a RateUnit,
}

impl PlotCurve<'_> {
    fn fit(&self, method: FitMethod) -> Option<&Fit> {
        let i = FitMethod::ALL.iter().position(|&m| m == method)?;
        self.fits?.get(i)
    }
}

/// How the plot is drawn.
pub struct PlotStyle {
    /// sigma instead of sigma^2 (every log value halves).
    pub sigma: bool,
    pub method: FitMethod,
    /// Term lines and tangents (drawn for the first curve only, to stay readable).
    pub terms: bool,
    pub tangents: bool,
    pub legend: bool,
    /// Points with a larger eq. (1) error are not fitted (shown hollow) when no fit says.
    pub max_error: f64,
    /// Plots with the same link group share their x axis (and y when `link_both[1]`).
    pub link: &'static str,
    pub link_both: [bool; 2],
}

/// Width of the y axes (points), the same for the curves and residual plots so that their
/// tau axes line up.
const Y_AXIS_WIDTH: f32 = 64.0;

/// Term colours, Q N B K R.
const TERM_COLORS: [Color32; 5] = [
    Color32::from_rgb(0x4e, 0x9a, 0xf0),
    Color32::from_rgb(0xe0, 0x6c, 0x4c),
    Color32::from_rgb(0x6c, 0xc0, 0x5c),
    Color32::from_rgb(0xc0, 0x7c, 0xd8),
    Color32::from_rgb(0xd8, 0xb0, 0x3c),
];

/// The curves plot; returns its response and a tau range (s) dragged with the right
/// button.
pub fn curves_plot_ui(
    ui: &mut egui::Ui,
    id: &str,
    curves: &[PlotCurve<'_>],
    style: &PlotStyle,
    height: f32,
) -> (egui::Response, Option<(f64, f64)>) {
    let k = if style.sigma { 0.5 } else { 1.0 };
    let ly = move |v: f64| k * v.log10();
    let units: Vec<&str> = curves.iter().map(|c| c.unit.label.as_str()).collect();
    let y_name = if style.sigma { "σ" } else { "σ²" };
    let y_label = match units.first() {
        Some(u) if units.iter().all(|v| v == u) && style.sigma => format!("{y_name} ({u})"),
        Some(u) if units.iter().all(|v| v == u) => format!("{y_name} (({u})²)"),
        _ => format!("{y_name} (each channel's unit)"),
    };
    // The hover readout: the nearest point of the hovered curve.
    let readouts: Vec<(String, &AllanVariance, Option<&Fit>)> = curves
        .iter()
        .map(|c| (c.name.clone(), c.curve, c.fit(style.method)))
        .collect();
    let sigma = style.sigma;
    let mut plot = Plot::new(id)
        .height(height)
        .x_axis_label("τ (s)")
        .y_axis_label(y_label)
        .y_axis_min_width(Y_AXIS_WIDTH)
        .x_grid_spacer(decade_marks)
        .y_grid_spacer(decade_marks)
        .x_axis_formatter(|m, _| decade_label(m))
        .y_axis_formatter(|m, _| decade_label(m))
        .allow_boxed_zoom(false)
        .link_axis(egui::Id::unique(("link", style.link)), style.link_both)
        .link_cursor(egui::Id::unique(("link", style.link)), [true, false])
        .label_formatter(move |h| {
            Some(match h {
                HoverPosition::NearDataPoint {
                    plot_name,
                    position,
                    ..
                } => readout(&readouts, plot_name, position, sigma),
                HoverPosition::Elsewhere { position } => readout(&readouts, "", position, sigma),
            })
        });
    if style.legend {
        plot = plot.legend(Legend::default());
    }
    if let Some((lo, hi)) = x_range(curves) {
        plot = plot.default_x_bounds(lo, hi);
    }
    let response = plot.show(ui, |pui| {
        for (i, c) in curves.iter().enumerate() {
            draw_curve(pui, c, style, &ly, i == 0);
        }
        pui.pointer_coordinate()
    });
    // Right-button drag: the fit's tau range.
    let r = &response.response;
    let drag_id = r.id.with("tau-drag");
    let mut range = None;
    if r.drag_started_by(PointerButton::Secondary)
        && let Some(p) = response.inner
    {
        ui.data_mut(|d| d.insert_temp(drag_id, p.x));
    }
    if r.drag_stopped_by(PointerButton::Secondary)
        && let (Some(start), Some(p)) = (ui.data(|d| d.get_temp::<f64>(drag_id)), response.inner)
    {
        let (a, b) = (start.min(p.x), start.max(p.x));
        if b - a > 0.05 {
            range = Some((10f64.powf(a), 10f64.powf(b)));
        }
    }
    (response.response, range)
}

fn draw_curve(
    pui: &mut egui_plot::PlotUi<'_>,
    c: &PlotCurve<'_>,
    style: &PlotStyle,
    ly: &impl Fn(f64) -> f64,
    first: bool,
) {
    let fit = c.fit(style.method);
    let pts = &c.curve.points;
    let used = |i: usize| match fit {
        Some(f) => f.used.get(i).copied().unwrap_or(false),
        None => pts[i].rel_error <= style.max_error,
    };
    let at = |i: usize| [pts[i].tau_s.log10(), ly(pts[i].avar)];
    let filled: Vec<[f64; 2]> = (0..pts.len()).filter(|&i| used(i)).map(at).collect();
    let hollow: Vec<[f64; 2]> = (0..pts.len()).filter(|&i| !used(i)).map(at).collect();
    pui.points(
        Points::new(c.name.clone(), filled)
            .color(c.color)
            .radius(3.5),
    );
    pui.points(
        Points::new(c.name.clone(), hollow)
            .color(c.color.gamma_multiply(0.7))
            .filled(false)
            .radius(3.5),
    );
    let bar_name = format!("{} interval", c.name);
    for p in pts {
        if let Some((lo, hi)) = p.ci {
            let x = p.tau_s.log10();
            pui.line(
                Line::new(bar_name.clone(), vec![[x, ly(lo)], [x, ly(hi)]])
                    .color(c.color.gamma_multiply(0.6))
                    .width(1.0)
                    .allow_hover(false),
            );
        }
    }
    let (Some(f), Some(t0), Some(t1)) = (fit, pts.first(), pts.last()) else {
        return;
    };
    let (x0, x1) = (t0.tau_s.log10() - 0.2, t1.tau_s.log10() + 0.2);
    let xs: Vec<f64> = (0..200)
        .map(|i| x0 + (x1 - x0) * i as f64 / 199.0)
        .collect();
    let model: Vec<[f64; 2]> = xs
        .iter()
        .map(|&x| [x, ly(f.coefficients.model(10f64.powf(x)))])
        .collect();
    pui.line(
        Line::new(
            format!("{} {} fit", c.name, f.method.as_str().to_uppercase()),
            model,
        )
        .color(c.color)
        .width(2.0),
    );
    if !first {
        return;
    }
    let slope_k = if style.sigma { 0.5 } else { 1.0 };
    if style.terms {
        for t in f.terms.iter() {
            let Some(coef) = f.coefficients.get(t).filter(|&v| v > 0.0) else {
                continue;
            };
            let line: Vec<[f64; 2]> = xs
                .iter()
                .map(|&x| [x, ly(t.value(coef, 10f64.powf(x)))])
                .collect();
            let label_at = line[if t.exponent() < 0 { 10 } else { 189 }];
            pui.line(
                Line::new(format!("{} term", t.letter()), line)
                    .color(TERM_COLORS[t.index()])
                    .style(LineStyle::dashed_dense())
                    .width(1.2)
                    .allow_hover(false),
            );
            let slope = slope_k * t.exponent() as f64;
            pui.text(
                Text::new(
                    format!("{} term", t.letter()),
                    PlotPoint::new(label_at[0], label_at[1]),
                    format!("{} ({:+})", t.letter(), slope),
                )
                .color(TERM_COLORS[t.index()]),
            );
        }
    }
    if style.tangents {
        for t in f.terms.iter() {
            tangent(pui, c, t, ly, slope_k);
        }
    }
}

/// The line of slope `t.exponent()` (in sigma^2) touching the measured curve from below,
/// and the coefficient read off it (IEEE 952 slope reading): an upper bound of the term.
fn tangent(
    pui: &mut egui_plot::PlotUi<'_>,
    c: &PlotCurve<'_>,
    t: Term,
    ly: &impl Fn(f64) -> f64,
    slope_k: f64,
) {
    let s = t.exponent() as f64;
    let Some((x, icpt)) = c
        .curve
        .points
        .iter()
        .filter(|p| p.avar > 0.0)
        .map(|p| (p.tau_s.log10(), p.avar.log10() - s * p.tau_s.log10()))
        .min_by(|a, b| a.1.total_cmp(&b.1))
    else {
        return;
    };
    // sigma^2 = w C^2 tau^s on the line, so C = sqrt(10^icpt / w).
    let coef = (10f64.powf(icpt) / t.weight()).sqrt();
    let q = to_report(c.unit, t, coef);
    let name = format!("{} tangent", t.letter());
    let line = vec![
        [x - 1.0, ly(10f64.powf(icpt + s * (x - 1.0)))],
        [x + 1.0, ly(10f64.powf(icpt + s * (x + 1.0)))],
    ];
    pui.line(
        Line::new(name.clone(), line)
            .color(TERM_COLORS[t.index()].gamma_multiply(0.8))
            .style(LineStyle::dotted_loose())
            .width(1.0)
            .allow_hover(false),
    );
    let y = ly(10f64.powf(icpt + s * x)) - 0.25 * slope_k;
    pui.text(
        Text::new(
            name,
            PlotPoint::new(x, y),
            format!("{} ≈ {} {}", t.letter(), number(q.value), q.unit),
        )
        .color(TERM_COLORS[t.index()]),
    );
}

/// The hover text: the nearest point of the curve named `name`.
fn readout(
    curves: &[(String, &AllanVariance, Option<&Fit>)],
    name: &str,
    p: &PlotPoint,
    sigma: bool,
) -> String {
    let Some((n, curve, fit)) = curves.iter().find(|(n, _, _)| n == name) else {
        let (x, y) = (
            10f64.powf(p.x),
            10f64.powf(if sigma { 2.0 * p.y } else { p.y }),
        );
        return format!("τ = {} s\nσ² = {}", number(x), number(y));
    };
    let Some((i, pt)) = curve.points.iter().enumerate().min_by(|a, b| {
        (a.1.tau_s.log10() - p.x)
            .abs()
            .total_cmp(&(b.1.tau_s.log10() - p.x).abs())
    }) else {
        return n.clone();
    };
    let mut s = format!(
        "{n}\nτ = {} s (m = {})\nσ² = {}\nσ = {}",
        number(pt.tau_s),
        pt.m,
        number(pt.avar),
        number(pt.avar.sqrt())
    );
    if let Some((lo, hi)) = pt.ci {
        s += &format!("\ninterval σ² {} .. {}", number(lo), number(hi));
    }
    s += &format!("\neq. (1) error {:.1} %", 100.0 * pt.rel_error);
    if let Some(r) = fit.and_then(|f| f.residuals.get(i).copied().flatten()) {
        s += &format!("\nresidual ln σ² {r:+.3}");
    }
    s
}

/// The log10 tau range every plot of `curves` starts from (the same for the curves plot
/// and the residuals under it, so that their axes line up): the points, a margin each side.
fn x_range(curves: &[PlotCurve<'_>]) -> Option<(f64, f64)> {
    let taus = curves
        .iter()
        .flat_map(|c| c.curve.points.iter().map(|p| p.tau_s.log10()));
    let (lo, hi) = taus.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    });
    (lo < hi).then_some((lo - 0.3, hi + 0.3))
}

/// The residuals in ln sigma^2 of MPO (circles) and LS (squares) for each curve.
pub fn residuals_plot_ui(
    ui: &mut egui::Ui,
    id: &str,
    link: &str,
    curves: &[PlotCurve<'_>],
    height: f32,
) {
    let mut plot = Plot::new(format!("{id}-residuals"));
    if let Some((lo, hi)) = x_range(curves) {
        plot = plot.default_x_bounds(lo, hi);
    }
    plot.height(height)
        .x_axis_label("τ (s)")
        .y_axis_label("residual ln σ²")
        .y_axis_min_width(Y_AXIS_WIDTH)
        .x_grid_spacer(decade_marks)
        .x_axis_formatter(|m, _| decade_label(m))
        .link_axis(egui::Id::unique(("link", link)), [true, false])
        .link_cursor(egui::Id::unique(("link", link)), [true, false])
        .legend(Legend::default())
        .show(ui, |pui| {
            pui.hline(egui_plot::HLine::new("zero", 0.0).color(Color32::GRAY));
            for c in curves {
                for (method, shape) in [
                    (FitMethod::Mpo, MarkerShape::Circle),
                    (FitMethod::Ls, MarkerShape::Square),
                ] {
                    let Some(f) = c.fit(method) else { continue };
                    let pts: Vec<[f64; 2]> = c
                        .curve
                        .points
                        .iter()
                        .zip(&f.residuals)
                        .filter_map(|(p, r)| r.map(|r| [p.tau_s.log10(), r]))
                        .collect();
                    pui.points(
                        Points::new(
                            format!("{} {}", c.name, method.as_str().to_uppercase()),
                            pts,
                        )
                        .shape(shape)
                        .filled(method == FitMethod::Mpo)
                        .color(c.color)
                        .radius(3.0),
                    );
                }
            }
        });
}
