//! The log-log variance plot: points with their intervals, points left out of the fit
//! hollow, the fitted polynomial, and for one chosen curve each term's line with its slope
//! and the tangents at the characteristic slopes with the value read off, labels placed
//! clear of each other and of the data. The y range comes from the data and intervals.

use allan_core::fit::FitMethod;
use allan_core::units::{RateUnit, to_report};
use allan_core::AllanVariance;
use egui::{Align2, Color32, PointerButton, Pos2};
use egui_plot::{Line, LineStyle, Plot, PlotPoint, PlotTransform, Points, VLine};

use super::axes::{decade_label, decade_marks_x, decade_marks_y};
use super::colors::term_color;
use super::command::CurveId;
use super::labels::{Placer, text_size};
use super::numfmt::number;
use super::settings::Quantity;
use super::source::MethodFits;
use super::tangent::tangent;

/// One curve as drawn.
pub struct PlotCurve<'a> {
    pub id: CurveId,
    pub name: String,
    pub color: Color32,
    pub curve: &'a AllanVariance,
    pub fits: Option<&'a MethodFits>,
    /// The channel's rate unit (report units of the tangents' read-off).
    pub unit: &'a RateUnit,
    /// sigma^2 in the channel's unit times this is sigma^2 in the drawn unit.
    pub k2: f64,
    /// The rate unit the curve is drawn in.
    pub shown_unit: &'static str,
}

/// How the plot is drawn.
pub struct PlotStyle<'a> {
    pub quantity: Quantity,
    pub method: FitMethod,
    pub max_error: f64,
    pub tau_range: Option<(f64, f64)>,
    pub intervals: bool,
    pub terms: bool,
    pub tangents: bool,
    /// The curve the terms and tangents belong to.
    pub decorated: Option<CurveId>,
    pub y_label: String,
    /// Plots with the same link group share their x axis.
    pub link: &'a str,
    /// Back to the default bounds this frame.
    pub reset: bool,
}

impl PlotStyle<'_> {
    /// The drawn y of a variance: log10 sigma^2, or log10 sigma.
    pub fn y(&self, avar: f64) -> f64 {
        match self.quantity {
            Quantity::Variance => avar.log10(),
            Quantity::Deviation => 0.5 * avar.log10(),
        }
    }
}

/// Width of the y axes (points), the same for the curves and residual plots so that their
/// tau axes line up.
pub const Y_AXIS_WIDTH: f32 = 64.0;

/// What the user did on the plot.
pub struct PlotOutput {
    pub response: egui::Response,
    /// A tau range (s) dragged with the right button.
    pub tau_range: Option<(f64, f64)>,
}

/// The log10 tau range every plot of `curves` starts from: the points, a margin each side.
pub fn x_bounds(curves: &[PlotCurve<'_>]) -> Option<(f64, f64)> {
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| c.curve.points.iter().map(|p| p.tau_s.log10()))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    (lo < hi).then_some((lo - 0.3, hi + 0.3))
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
                pui.vline(VLine::new("", x.log10()).color(neutral.gamma_multiply(0.5)).style(LineStyle::dashed_loose()));
            }
        }
        let labels = match curves.iter().find(|c| Some(c.id) == style.decorated) {
            Some(c) => decorate(pui, c, curves, style, neutral),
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
        painter.text(rect.center(), Align2::CENTER_CENTER, text, egui::FontId::proportional(12.0), neutral);
    }
    hover_readout(&response.response, &response.transform, curves, style);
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
    pui.points(Points::new("", filled).color(c.color).radius(3.5).allow_hover(false));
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
    pui.line(Line::new("", model).color(c.color).width(2.0).allow_hover(false));
}

/// Term lines and tangents of `c`, and their labels (screen rectangle, text) placed
/// clear of each other and of the points and fitted lines of every curve shown.
fn decorate(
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
    let xs: Vec<f64> = (0..=60).map(|i| x0 + (x1 - x0) * f64::from(i) / 60.0).collect();
    let points: Vec<Pos2> = all
        .iter()
        .flat_map(|o| o.curve.points.iter().map(move |p| (p, o.k2)))
        .map(|(p, k2)| screen(p.tau_s.log10(), style.y(p.avar * k2)))
        .collect();
    // The fitted lines too, sampled densely enough that no label fits between samples.
    let fine: Vec<f64> = (0..=240).map(|i| x0 + (x1 - x0) * f64::from(i) / 240.0).collect();
    let mut lines = Vec::new();
    for o in all {
        if let Some(f) = o.fits.and_then(|f| f.get(style.method)) {
            lines.extend(fine.iter().map(|&x| screen(x, style.y(f.coefficients.model(10f64.powf(x)) * o.k2))));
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
            let line: Vec<[f64; 2]> = xs.iter().map(|&x| [x, y(x)]).filter(|p| p[1] > y0 - 1.0 && p[1] < y1 + 1.0).collect();
            pui.line(Line::new("", line).color(neutral).style(LineStyle::dashed_dense()).width(1.2).allow_hover(false));
            // Below the term's line, where it is inside the plot; nearest first to where the
            // term dominates the fit (there the line meets the curve, so not at it).
            let share = |x: f64| term.value(coef, 10f64.powf(x)) / fit.coefficients.model(10f64.powf(x));
            let home = xs.iter().copied().max_by(|a, b| share(*a).total_cmp(&share(*b))).unwrap_or(x0);
            let mut cands: Vec<f64> = xs.iter().copied().filter(|&x| share(x) < 0.5).collect();
            cands.sort_by(|a, b| (a - home).abs().total_cmp(&(b - home).abs()));
            let centres = [11.0, 27.0, 43.0]
                .iter()
                .flat_map(|&dy| cands.iter().map(move |&x| (x, dy)))
                .map(|(x, dy)| screen(x, y(x)) + egui::vec2(0.0, dy))
                .collect();
            let text = format!("{} ({:+})", term.letter(), slope_k * f64::from(term.exponent()));
            label(text, centres);
        }
    }
    if style.tangents {
        for term in fit.terms.iter() {
            let Some(tg) = tangent(&c.curve.points, term, style.max_error) else {
                continue;
            };
            let y = |x: f64| style.y(10f64.powf(tg.at(x)) * c.k2);
            let seg: Vec<[f64; 2]> = [tg.log_tau - 1.0, tg.log_tau + 1.0].iter().map(|&x| [x, y(x)]).collect();
            pui.line(Line::new("", seg).color(neutral).style(LineStyle::dotted_loose()).width(1.0).allow_hover(false));
            let q = to_report(c.unit, term, tg.coefficient);
            let text = format!("{} ≤ {} {}", term.letter(), number(q.value), q.unit);
            let centres = [14.0, 30.0, 46.0, 62.0]
                .iter()
                .flat_map(|&dy| (0..12).flat_map(move |k| [(f64::from(k) * 0.08, dy), (-f64::from(k) * 0.08, dy)]))
                .map(|(dx, dy)| screen(tg.log_tau + dx, y(tg.log_tau + dx)) + egui::vec2(0.0, dy))
                .collect();
            label(text, centres);
        }
    }
    labels
}

/// Shows the nearest measured point (within 24 px of the pointer) of any curve: tau, m,
/// the value, its interval, the eq. (1) error and the residual of the drawn fit.
fn hover_readout(r: &egui::Response, t: &PlotTransform, curves: &[PlotCurve<'_>], style: &PlotStyle<'_>) {
    let Some(pointer) = r.hover_pos() else { return };
    let nearest = curves
        .iter()
        .flat_map(|c| c.curve.points.iter().enumerate().map(move |(i, p)| (c, i, p)))
        .map(|(c, i, p)| {
            let s = t.position_from_point(&PlotPoint::new(p.tau_s.log10(), style.y(p.avar * c.k2)));
            (s.distance(pointer), s, c, i, p)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let Some((_, at, c, i, p)) = nearest.filter(|n| n.0 < 24.0) else { return };
    r.ctx
        .layer_painter(egui::LayerId::new(egui::Order::Tooltip, r.id.with("ring")))
        .circle_stroke(at, 6.0, egui::Stroke::new(2.0, c.color));
    let u = c.shown_unit;
    let mut s = format!("{}\nτ = {} s (m = {})\n", c.name, number(p.tau_s), p.m);
    match style.quantity {
        Quantity::Variance => s += &format!("σ² = {} ({u})²", number(p.avar * c.k2)),
        Quantity::Deviation => s += &format!("σ = {} {u}", number((p.avar * c.k2).sqrt())),
    }
    if let Some((lo, hi)) = p.ci {
        s += &match style.quantity {
            Quantity::Variance => format!("\ninterval {} .. {} ({u})²", number(lo * c.k2), number(hi * c.k2)),
            Quantity::Deviation => format!("\ninterval {} .. {} {u}", number((lo * c.k2).sqrt()), number((hi * c.k2).sqrt())),
        };
    }
    s += &format!("\neq. (1) error {:.1} %", 100.0 * p.rel_error);
    if let Some(res) = c.fits.and_then(|f| f.get(style.method)).and_then(|f| f.residuals.get(i).copied().flatten()) {
        s += &format!("\nresidual ln σ² − ln p² ({}) {res:+.3}", style.method.label());
    }
    egui::Tooltip::always_open(r.ctx.clone(), r.layer_id, r.id.with("readout"), egui::PopupAnchor::Pointer)
        .show(|ui| ui.label(s));
}
