//! The curves view: the visible curves overlaid with their fits, the chosen curve's term
//! lines and tangents, the residuals under them, and a legend beside the plot (never over
//! the data; [`legend`]).

use allan_core::fit::FitOptions;

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::model::keys::CurveId;
use crate::app::model::settings::other_method;
use crate::app::plot::colors::{curve_color, mean_color};
use crate::app::plot::curves_plot;
use crate::app::plot::drawn::{PlotCurve, PlotStyle, panel};
use crate::app::plot::limits::AxisLimits;
use crate::app::plot::residuals::residuals_plot;
use crate::app::views::legend;
use crate::app::views::limits::{LimitsAsk, LimitsForm};
use allan_report::figure::Plotted;

/// What tells a unit overlaid "as read" from the same files after their steps, in the
/// names of their curves (else nothing).
fn overlay_tag(model: &Model, s: &crate::app::model::source::Source) -> &'static str {
    let twin = model
        .sources
        .iter()
        .any(|o| o.id != s.id && o.opened == s.opened && o.steps.as_read != s.steps.as_read);
    match (twin, s.steps.as_read) {
        (false, _) => "",
        (true, true) => " (as read)",
        (true, false) => " (after the steps)",
    }
}

/// The curve `id` as drawn (colour from what it is, unit from the plot settings).
pub fn plot_curve(model: &Model, id: CurveId) -> Option<PlotCurve<'_>> {
    let si = model.sources.iter().position(|s| s.id == id.source)?;
    let s = &model.sources[si];
    let spec = s.unit.spec.channels.get(id.channel)?;
    let shown = model.settings.plot.rate(spec.sensor);
    let k = spec.unit.to_base / shown.unit().to_base;
    Some(PlotCurve {
        id: Some(id),
        name: format!(
            "{} {}{}",
            spec.name,
            s.run_name(id.run),
            overlay_tag(model, s)
        ),
        color: curve_color(si, id.channel, id.run),
        curve: s.curve(id.run, id.channel)?.as_ref(),
        fits: s.fits(id.run, id.channel),
        unit: &spec.unit,
        k2: k * k,
        shown_unit: shown.label(),
    })
}

/// The curves drawn for the runs `ids` as the plot settings say: the runs, each channel's
/// mean over all its runs after them, or the means alone (a channel of one run is drawn as
/// that run). Used by the views and the figures alike.
pub fn drawn_curves<'a>(model: &'a Model, ids: &[CurveId]) -> Vec<PlotCurve<'a>> {
    let runs = model.settings.plot.runs;
    let mut out = Vec::new();
    let mut k = 0;
    while k < ids.len() {
        let (source, channel) = (ids[k].source, ids[k].channel);
        let n = ids[k..]
            .iter()
            .take_while(|i| i.source == source && i.channel == channel)
            .count();
        let group = &ids[k..k + n];
        k += n;
        let mean = runs
            .mean()
            .then(|| mean_curve(model, source, channel))
            .flatten();
        if runs.each() || mean.is_none() {
            out.extend(group.iter().filter_map(|&id| plot_curve(model, id)));
        }
        out.extend(mean);
    }
    out
}

/// The mean curve of `channel` of source `source` over its runs, as drawn.
fn mean_curve(model: &Model, source: u64, channel: usize) -> Option<PlotCurve<'_>> {
    let si = model.sources.iter().position(|s| s.id == source)?;
    let s = &model.sources[si];
    let spec = s.unit.spec.channels.get(channel)?;
    let shown = model.settings.plot.rate(spec.sensor);
    let k = spec.unit.to_base / shown.unit().to_base;
    Some(PlotCurve {
        id: None,
        name: format!("{} mean of {} runs", spec.name, s.runs()),
        // Alone it takes the channel's first colour; beside the runs a darker one.
        color: if model.settings.plot.runs.each() {
            mean_color(si, channel)
        } else {
            curve_color(si, channel, 0)
        },
        curve: s.mean(channel)?,
        fits: None,
        unit: &spec.unit,
        k2: k * k,
        shown_unit: shown.label(),
    })
}

/// The y-axis label for `curves`: the quantity and the units they are drawn in.
pub fn y_label(curves: &[PlotCurve<'_>], quantity: Plotted) -> String {
    let units: Vec<&str> = curves.iter().map(|c| c.shown_unit).collect();
    quantity.axis_title(&units)
}

pub fn plot_style<'a>(
    model: &Model,
    curves: &[PlotCurve<'_>],
    link: &'a str,
    reset: bool,
) -> PlotStyle<'a> {
    let p = &model.settings.plot;
    let f = &model.settings.fit;
    PlotStyle {
        quantity: p.quantity,
        method: f.method,
        max_error: f.max_error,
        tau_range: f.tau_range,
        intervals: p.show_intervals,
        terms: p.show_terms,
        tangents: p.show_tangents,
        decorated: None,
        y_label: y_label(curves, p.quantity),
        link,
        reset,
        set_limits: None,
    }
}

/// The curves shown (ticked in the data panel), in the data panel's order.
pub fn shown_ids(model: &Model) -> Vec<CurveId> {
    model
        .sources
        .iter()
        .flat_map(|s| {
            s.shown().map(|(channel, run)| CurveId {
                source: s.id,
                channel,
                run,
            })
        })
        .collect()
}

/// The curves shown with the colours they are drawn in.
pub fn curves_shown(model: &Model) -> Vec<(CurveId, egui::Color32)> {
    shown_ids(model)
        .into_iter()
        .filter_map(|id| plot_curve(model, id).map(|c| (id, c.color)))
        .collect()
}

#[derive(Default)]
pub struct CurvesView {
    /// Reset the plots' bounds on the next frame.
    pub reset: bool,
    limits: LimitsForm,
    /// Typed limits to apply on the next frame.
    apply: Option<AxisLimits>,
    /// What the plot showed last frame (prefills the limits form).
    shown: Option<AxisLimits>,
}

impl CurvesView {
    /// The view's own tools in the window's toolbar: typed axis limits.
    pub fn toolbar_ui(&mut self, ui: &mut egui::Ui, model: &Model) {
        let ids = shown_ids(model);
        let curves = drawn_curves(model, &ids);
        let y_name = y_label(&curves, model.settings.plot.quantity);
        match self.limits.ui(ui, self.shown, &y_name) {
            Some(LimitsAsk::Set(l)) => self.apply = Some(l),
            Some(LimitsAsk::WholeData) => self.reset = true,
            None => {}
        }
    }

    /// The limits the plot showed in the last frame.
    pub fn shown_limits(&self) -> Option<AxisLimits> {
        self.shown
    }

    pub fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Vec<Command> {
        let mut out = Vec::new();
        let ids = shown_ids(model);
        let curves = drawn_curves(model, &ids);
        // Typed limits are for the plot drawn now, never for a later one.
        let apply = self.apply.take();
        if curves.is_empty() {
            self.shown = None;
            ui.label("No curve shown: tick a run of a channel in the data panel, or open files (Ctrl+O).");
            return out;
        }
        // Terms and tangents belong to the chosen curve, else to the first shown.
        let decorated = model
            .selected
            .filter(|s| ids.contains(s))
            .or_else(|| ids.first().copied());
        let reset = std::mem::take(&mut self.reset);
        let mut style = plot_style(model, &curves, "curves", reset);
        style.decorated = decorated;
        style.set_limits = apply;
        let drawn = panel(&curves, &style);
        let width = ui.available_width();
        let legend_max = (0.35 * width).max(180.0);
        egui::Panel::right("legend")
            .resizable(true)
            .default_size(210.0)
            .size_range(160.0..=legend_max)
            .show(ui, |ui| {
                crate::app::widgets::hold_width(ui);
                // Wider content scrolls inside the legend instead of widening it.
                egui::ScrollArea::both()
                    .auto_shrink([false, false])
                    .show_viewport(ui, |ui, view| {
                        // Text cut or wrapped at the visible width; only what cannot be
                        // cut scrolls.
                        ui.set_max_width(view.width());
                        legend::legend_ui(ui, &curves, &drawn, &style, &mut out);
                        for note in legend::mean_notes(model, &ids) {
                            ui.add(
                                egui::Label::new(
                                    egui::RichText::new(note)
                                        .small()
                                        .color(ui.visuals().warn_fg_color),
                                )
                                .wrap(),
                            );
                        }
                    });
            });
        let h = ui.available_height();
        let plot = curves_plot(
            ui,
            "curves",
            (&curves, &drawn),
            &style,
            (h * 0.72).max(200.0),
        );
        let methods = [
            model.settings.fit.method,
            other_method(model.settings.fit.method),
        ];
        ui.label(
            egui::RichText::new(format!(
                "Residuals ln σ² − ln p² of the fitted points: {} filled circles, {} hollow squares",
                methods[0].label(),
                methods[1].label()
            ))
            .small(),
        );
        residuals_plot(ui, "curves", &drawn, ui.available_height().max(80.0), reset);
        self.shown = Some(plot.shown);
        if let Some(r) = plot.tau_range {
            out.push(Command::SetFit(FitOptions {
                tau_range: Some(r),
                ..model.settings.fit
            }));
        }
        out
    }
}
