//! The raw view: the chosen channel's samples in time as a min/max envelope decimated to
//! the plot's width, so millions of samples draw fast; jumps and drift show before the
//! variance is trusted. The parts trimmed are shaded; a right-drag chooses the part kept
//! (the unit is analysed again with it).

use allan_core::SampleKind;
use allan_core::preprocess::Step;
use allan_core::unit::ChannelSpec;
use allan_worker::ChannelRun;
use egui::PointerButton;
use egui_plot::{Line, MarkerShape, Plot, PlotPoints, Points, Polygon};

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::model::source::Source;
use crate::app::panels::preprocess::with_kept_span;

#[derive(Default)]
pub struct RawView {
    /// Back to the whole run on the next frame (Reset view).
    pub reset: bool,
}

impl RawView {
    /// The chosen run: what it is and what was done to it, its trace (with the temperature
    /// below it); a right-drag across the trace keeps that part (the command returned).
    pub fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Vec<Command> {
        let reset = std::mem::take(&mut self.reset);
        let (id, s, ch) = match super::chosen(model) {
            Ok(c) => c,
            Err(why) => {
                ui.label(why);
                return Vec::new();
            }
        };
        let spec = &s.unit.spec.channels[id.channel];
        let env = ch.envelope.clone();
        let y_label = header_ui(ui, s, id.run, spec, &env);
        let (trimmed, marked) = notes_ui(ui, ch, spec, env.dt_s);
        let trace = Trace::new(ui, &env, trimmed);
        let time = TimeAxis {
            link: egui::Id::unique(("raw-time", s.id)),
            duration: env.duration_s(),
            reset,
        };
        let drag_id = ui.make_persistent_id(("raw-keep-drag", s.id));
        let dragging = ui
            .input(|i| i.pointer.secondary_down())
            .then(|| ui.data(|d| d.get_temp::<f64>(drag_id)))
            .flatten();
        let response = plots_ui(ui, &time, &trace, ch, y_label, &marked, dragging);
        kept_part(ui, s, &response, drag_id, time.duration)
            .into_iter()
            .collect()
    }
}

/// The line naming the run (channel, run, samples, interval, duration, what the samples
/// are); gives back the label of the trace's y axis.
fn header_ui(
    ui: &mut egui::Ui,
    s: &Source,
    run: usize,
    spec: &ChannelSpec,
    env: &allan_worker::Envelope,
) -> String {
    let (what, axis) = match s.unit.spec.input {
        SampleKind::Increments => (
            "increments shown as rate (code × scale / dt)".to_owned(),
            format!("rate ({})", spec.unit),
        ),
        SampleKind::Rate => (
            "rate samples × scale".to_owned(),
            format!("rate ({})", spec.unit),
        ),
        SampleKind::Angle => (
            "cumulative samples × scale".to_owned(),
            format!("cumulative ({} × s)", spec.unit),
        ),
    };
    ui.label(format!(
        "{} {} — {} samples every {} s ({:.1} min), {what}",
        spec.name,
        s.run_name(run),
        env.len(),
        crate::app::widgets::format_value(env.dt_s),
        env.duration_s() / 60.0,
    ));
    axis
}

/// The notes on what preprocessing did to the run (trims, outliers, temperature) and its
/// contamination warning; gives back the trims (s at the start, at the end) and the times
/// of the outliers (samples `dt_s` apart).
fn notes_ui(
    ui: &mut egui::Ui,
    ch: &ChannelRun,
    spec: &ChannelSpec,
    dt_s: f64,
) -> ((f64, f64), Vec<f64>) {
    let log = ch.curve.preprocess.as_ref();
    let trimmed = (
        log.and_then(|l| l.trim_start_s).unwrap_or(0.0),
        log.and_then(|l| l.trim_end_s).unwrap_or(0.0),
    );
    let mut notes = Vec::new();
    if trimmed != (0.0, 0.0) {
        notes.push(format!(
            "shaded: trimmed ({} s at the start, {} s at the end)",
            crate::app::widgets::format_value(trimmed.0),
            crate::app::widgets::format_value(trimmed.1)
        ));
    }
    // Samples the outlier step replaced (or split the run at): marked in time.
    let outliers = log.and_then(|l| Some((l.outliers.as_ref()?, l.samples_in)));
    let marked: Vec<f64> = outliers.map_or_else(Vec::new, |(o, _)| {
        o.all_positions.iter().map(|&i| i as f64 * dt_s).collect()
    });
    let mut contamination = None;
    if let Some((o, _)) = outliers.filter(|(o, _)| o.count > 0) {
        let what = if o.segments.is_some() {
            "split at"
        } else {
            "replaced"
        };
        notes.push(format!(
            "red marks along the foot: {} outliers {what} ({:.2} % of the samples)",
            o.count,
            100.0 * o.fraction()
        ));
        contamination = o.warning();
    }
    if let Some(t) = log.and_then(|l| l.temperature.as_ref()) {
        notes.push(allan_report::preprocess_text::temperature_text(
            t,
            &spec.unit.label,
        ));
    }
    crate::app::widgets::elided(ui, egui::RichText::new(notes.join(" · ")).weak());
    if let Some(w) = contamination {
        ui.add(egui::Label::new(egui::RichText::new(w).color(ui.visuals().warn_fg_color)).wrap());
    }
    (trimmed, marked)
}

/// The time axis the rate's and the temperature's plots share.
struct TimeAxis {
    /// What links the plots' time axes and cursors.
    link: egui::Id,
    /// The run's duration (s).
    duration: f64,
    /// Back to the whole run (Reset view).
    reset: bool,
}

impl TimeAxis {
    /// A plot on the shared time axis with `label` on y: zoomed, panned and hovered with
    /// the other, the same axis width so that their times line up; the right button
    /// chooses the part kept, not a box to zoom to.
    fn plot(&self, id: &'static str, label: String) -> Plot<'static> {
        let p = Plot::new(id);
        let p = if self.reset { p.reset() } else { p };
        p.x_axis_label("t (s)")
            .y_axis_label(label)
            .y_axis_min_width(AXIS_WIDTH)
            .link_axis(self.link, [true, false])
            .link_cursor(self.link, [true, false])
            .include_x(0.0)
            .include_x(self.duration)
            .allow_scroll(false)
            .allow_boxed_zoom(false)
    }
}

/// The trace of run `ch` (labelled `y_label`, the outliers at times `marked`, the part
/// being chosen from `dragging` shaded) and its temperature below it, a third of the
/// height; gives back the trace's plot with the pointer's coordinate in it.
fn plots_ui(
    ui: &mut egui::Ui,
    time: &TimeAxis,
    trace: &Trace,
    ch: &ChannelRun,
    y_label: String,
    marked: &[f64],
    dragging: Option<f64>,
) -> egui_plot::PlotResponse<Option<egui_plot::PlotPoint>> {
    let temperature = ch.temperature.as_deref();
    let below = temperature.map_or(0.0, |_| {
        (ui.available_height() * 0.3).max(120.0) + ui.spacing().item_spacing.y
    });
    let chosen = ui.visuals().selection.bg_fill.gamma_multiply(0.35);
    let response = time
        .plot("raw", y_label)
        .height((ui.available_height() - below).max(120.0))
        .show(ui, |pui| {
            trace.draw(pui, &ch.envelope);
            mark_outliers(pui, marked);
            let pointer = pui.pointer_coordinate();
            // The part being chosen, while the right button drags.
            if let (Some(start), Some(p)) = (dragging, pointer) {
                shade_span(pui, start.min(p.x), start.max(p.x), chosen);
            }
            pointer
        });
    if let Some((name, t)) = temperature {
        time.plot("raw-temperature", name.clone())
            .show(ui, |pui| trace.draw(pui, t));
    }
    response
}

/// The times `a..z` shaded `color` over the plot's height (the part being chosen).
fn shade_span(pui: &mut egui_plot::PlotUi<'_>, a: f64, z: f64, color: egui::Color32) {
    let b = pui.plot_bounds();
    let (y0, y1) = (b.min()[1], b.max()[1]);
    let corners = vec![[a, y0], [z, y0], [z, y1], [a, y1]];
    pui.polygon(
        Polygon::new("kept", PlotPoints::from(corners))
            .fill_color(color)
            .stroke(egui::Stroke::new(1.0, color))
            .allow_hover(false),
    );
}

/// The right-drag across the trace: where it starts is kept under `drag_id`; where it
/// stops, the part between (over 1 % of the run's `duration`) becomes source `s`'s trims.
fn kept_part(
    ui: &egui::Ui,
    s: &Source,
    response: &egui_plot::PlotResponse<Option<egui_plot::PlotPoint>>,
    drag_id: egui::Id,
    duration: f64,
) -> Option<Command> {
    let r = &response.response;
    let pointer = response.inner;
    if r.drag_started_by(PointerButton::Secondary)
        && let Some(p) = pointer
    {
        ui.data_mut(|d| d.insert_temp(drag_id, p.x));
    }
    if r.drag_stopped_by(PointerButton::Secondary)
        && let (Some(start), Some(p)) = (ui.data(|d| d.get_temp::<f64>(drag_id)), pointer)
    {
        let (a, b) = (start.min(p.x).max(0.0), start.max(p.x).min(duration));
        if b - a > 0.01 * duration {
            // (Both trims typed: neither is out any more.)
            let off = s.steps.off.iter().copied();
            return Some(Command::SetSteps {
                source: s.id,
                typed: with_kept_span(&s.steps.typed, a, b, duration),
                off: off
                    .filter(|o| !matches!(o, Step::TrimStart | Step::TrimEnd))
                    .collect(),
            });
        }
    }
    None
}

/// The marks of the samples the outlier step replaced.
const OUTLIER: egui::Color32 = egui::Color32::from_rgb(0xe0, 0x40, 0x40);

/// The samples the outlier step replaced (times `t_s`), as red ticks along the foot of the
/// plot: thousands stay readable as a density, the trace stays in view.
fn mark_outliers(pui: &mut egui_plot::PlotUi<'_>, t_s: &[f64]) {
    if t_s.is_empty() {
        return;
    }
    let b = pui.plot_bounds();
    let y = b.min()[1] + 0.015 * (b.max()[1] - b.min()[1]);
    let points: Vec<[f64; 2]> = t_s.iter().map(|&t| [t, y]).collect();
    pui.points(
        Points::new("replaced samples", points)
            .shape(MarkerShape::Up)
            .radius(3.5)
            .color(OUTLIER)
            .filled(true)
            .allow_hover(false),
    );
}

/// The y axes' width (pt): the rate's and the temperature's plots share their time axis.
const AXIS_WIDTH: f32 = 64.0;

/// How a trace is drawn: the plot's width in columns, the run's duration and trims (s),
/// the trims' shading.
struct Trace {
    width: usize,
    duration: f64,
    trimmed: (f64, f64),
    shade: egui::Color32,
    /// The trace's colour (the theme's text: the outliers' red marks stand apart).
    color: egui::Color32,
}

impl Trace {
    /// How `env` is drawn across the width left in `ui`, the trims `trimmed` (s at the
    /// start, at the end) shaded, in the theme's colours.
    fn new(ui: &egui::Ui, env: &allan_worker::Envelope, trimmed: (f64, f64)) -> Self {
        Self {
            width: ui.available_width().max(100.0) as usize,
            duration: env.duration_s(),
            trimmed,
            shade: ui.visuals().weak_text_color().gamma_multiply(0.35),
            color: ui.visuals().text_color(),
        }
    }

    /// `env` decimated to the plot's span, the trimmed parts shaded over the samples drawn;
    /// the wheel zooms in time and the y axis spans the samples in view.
    fn draw(&self, pui: &mut egui_plot::PlotUi<'_>, env: &allan_worker::Envelope) {
        crate::app::plot::axes::zoom_axes_on_wheel(pui, [true, false]);
        let b = pui.plot_bounds();
        let (t0, t1) = (b.min()[0], b.max()[0]);
        let (t0, t1) = if t1 > t0 {
            (t0, t1)
        } else {
            (0.0, self.duration)
        };
        let points = env.points(t0, t1, self.width);
        // The shading spans the samples drawn (the plot's own bounds would grow with it,
        // frame after frame).
        let (y0, y1) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p[1]), hi.max(p[1]))
            });
        pui.line(Line::new("", points).width(1.0).color(self.color));
        if y1 > y0 {
            let pad = 0.05 * (y1 - y0);
            pui.set_plot_bounds_y(y0 - pad..=y1 + pad);
        }
        let d = self.duration;
        for (a, z) in [(0.0, self.trimmed.0), (d - self.trimmed.1, d)] {
            if z > a && y1 >= y0 {
                let corners = vec![[a, y0], [z, y0], [z, y1], [a, y1]];
                pui.polygon(
                    Polygon::new("trimmed", PlotPoints::from(corners))
                        .fill_color(self.shade)
                        .stroke(egui::Stroke::NONE)
                        .allow_hover(false),
                );
            }
        }
    }
}
