//! The stationarity view: the chosen run's overlapping Allan deviation over a sliding window
//! as a time × τ map, each cell coloured by its deviation over the median of the windows at
//! that τ (a warm-up or a change of regime stands out in colour), and the run's two halves
//! compared point by point with the verdict. Computed on the worker when first looked at.

use egui::Color32;
use egui_plot::{Plot, PlotPoints, Polygon};

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::plot::axes::{decade_label, decade_marks_y};
use allan_worker::Stationarity;

/// Cells of a window's curve whose eq. (1) error passes this are left out (too few
/// averages for a colour to mean anything).
const MAX_ERROR: f64 = 0.25;
/// The colour scale's end: this many times the median (and its inverse).
const SCALE: f64 = 4.0;

#[derive(Default)]
pub struct StationarityView;

impl StationarityView {
    #[allow(
        clippy::unused_self,
        clippy::needless_pass_by_ref_mut,
        reason = "one signature for every panel, stateless or not"
    )]
    pub fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Vec<Command> {
        let (id, s, ch) = match super::chosen(model) {
            Ok(c) => c,
            Err(why) => {
                ui.label(why);
                return Vec::new();
            }
        };
        let spec = &s.unit.spec.channels[id.channel];
        let Some(result) = ch.stationarity.get() else {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(format!(
                    "{} {}: the Allan deviation over a sliding window is being computed…",
                    spec.name,
                    s.run_name(id.run)
                ));
            });
            return vec![Command::Stationarity(id)];
        };
        let st = match result {
            Ok(st) => st,
            Err(e) => {
                ui.colored_label(ui.visuals().warn_fg_color, format!("No map: {e}"));
                return Vec::new();
            }
        };
        let minutes = |s: f64| {
            format!("{:.3}", s / 60.0)
                .trim_end_matches('0')
                .trim_end_matches('.')
                .to_owned()
        };
        crate::app::widgets::elided(ui, format!("{} {}", spec.name, s.run_name(id.run)));
        ui.add(
            egui::Label::new(format!(
                "Allan deviation over windows of {} min moved by {} min, of the rate as read ({}; the parts trimmed shaded); colour: σ over the median of the windows at that τ",
                minutes(st.window_s),
                minutes(st.step_s),
                spec.unit
            ))
            .wrap(),
        );
        let verdict = st.halves.verdict();
        let differ = st.halves.differing().next().is_some();
        let color = if differ {
            ui.visuals().warn_fg_color
        } else {
            ui.visuals().text_color()
        };
        let log = ch.curve.preprocess.as_ref();
        let of = if log.is_some_and(|l| l.trim_start_s.is_some() || l.trim_end_s.is_some()) {
            "Halves of the part kept"
        } else {
            "Halves"
        };
        ui.add(
            egui::Label::new(egui::RichText::new(format!("{of}: {verdict}")).color(color)).wrap(),
        );
        legend_ui(ui);
        let trimmed = (
            log.and_then(|l| l.trim_start_s).unwrap_or(0.0),
            log.and_then(|l| l.trim_end_s).unwrap_or(0.0),
        );
        map_plot(ui, st, trimmed, ch.envelope.duration_s());
        Vec::new()
    }
}

/// The colour of a deviation `ratio` times the median: blue below, white at 1, red above,
/// saturated at [`SCALE`] (and its inverse).
fn ratio_color(ratio: f64) -> Color32 {
    let x = (ratio.log2() / SCALE.log2()).clamp(-1.0, 1.0) as f32;
    let (r, g, b) = if x >= 0.0 {
        (1.0, 1.0 - 0.85 * x, 1.0 - 0.9 * x)
    } else {
        (1.0 + 0.85 * x, 1.0 + 0.6 * x, 1.0)
    };
    Color32::from_rgb((255.0 * r) as u8, (255.0 * g) as u8, (255.0 * b) as u8)
}

/// The colour scale, as a strip with its values.
fn legend_ui(ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        ui.label(egui::RichText::new(format!("1/{SCALE}×")).small());
        let (rect, _) = ui.allocate_exact_size(egui::vec2(160.0, 10.0), egui::Sense::hover());
        let steps = 32;
        for k in 0..steps {
            let f = k as f32 / (steps - 1) as f32;
            let ratio = SCALE.powf(2.0 * f64::from(f) - 1.0);
            let x0 = rect.left() + rect.width() * k as f32 / steps as f32;
            let cell = egui::Rect::from_min_max(
                egui::pos2(x0, rect.top()),
                egui::pos2(x0 + rect.width() / steps as f32 + 0.5, rect.bottom()),
            );
            ui.painter().rect_filled(cell, 0.0, ratio_color(ratio));
        }
        ui.label(egui::RichText::new(format!("{SCALE}× the median at that τ (points with an eq. (1) error over {:.0} % left out)", 100.0 * MAX_ERROR)).small());
    });
}

/// The map: a cell per window and τ, at the window's centre time, one step wide; the
/// parts of the run trimmed (`trimmed`: s at the start and the end of `duration_s`) shaded.
fn map_plot(ui: &mut egui::Ui, st: &Stationarity, trimmed: (f64, f64), duration_s: f64) {
    let shade = ui.visuals().extreme_bg_color.gamma_multiply(0.75);
    let Some(first) = st.windows.first() else {
        return;
    };
    let taus: Vec<f64> = first.curve.points.iter().map(|p| p.tau_s).collect();
    // The median deviation at each tau over the windows.
    let medians: Vec<f64> = (0..taus.len())
        .map(|k| {
            let mut v: Vec<f64> = st
                .windows
                .iter()
                .filter_map(|w| w.curve.points.get(k))
                .filter(|p| p.rel_error <= MAX_ERROR)
                .map(|p| p.adev())
                .collect();
            v.sort_by(f64::total_cmp);
            v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
        })
        .collect();
    let half_height = |k: usize| {
        let l = taus[k].log10();
        let next = taus.get(k + 1).map_or(l + 0.15, |t| t.log10());
        let prev = if k > 0 { taus[k - 1].log10() } else { l - 0.15 };
        ((l - prev) / 2.0, (next - l) / 2.0)
    };
    Plot::new("stationarity")
        .x_axis_label("t (s), window centre")
        .y_axis_label("τ (s)")
        .y_grid_spacer(decade_marks_y)
        .y_axis_formatter(|m, _| decade_label(m))
        .allow_scroll(false)
        .allow_boxed_zoom(false)
        .show(ui, |pui| {
            crate::app::plot::axes::zoom_on_wheel(pui);
            for w in &st.windows {
                let centre = w.start_s + st.window_s / 2.0;
                let (x0, x1) = (centre - st.step_s / 2.0, centre + st.step_s / 2.0);
                for (k, p) in w.curve.points.iter().enumerate() {
                    let Some(median) = medians.get(k).filter(|m| m.is_finite()) else {
                        continue;
                    };
                    if p.rel_error > MAX_ERROR {
                        continue;
                    }
                    let (below, above) = half_height(k);
                    let l = p.tau_s.log10();
                    let corners = vec![
                        [x0, l - below],
                        [x1, l - below],
                        [x1, l + above],
                        [x0, l + above],
                    ];
                    pui.polygon(
                        Polygon::new("", PlotPoints::from(corners))
                            .fill_color(ratio_color(p.adev() / median))
                            .stroke(egui::Stroke::NONE)
                            .allow_hover(false),
                    );
                }
            }
            let (Some(lo), Some(hi)) = (taus.first(), taus.last()) else {
                return;
            };
            // The cells' own extent: the shade adds nothing to the plot's bounds.
            let (y0, y1) = (
                lo.log10() - half_height(0).0,
                hi.log10() + half_height(taus.len() - 1).1,
            );
            for (a, z) in [(0.0, trimmed.0), (duration_s - trimmed.1, duration_s)] {
                if z > a {
                    let corners = vec![[a, y0], [z, y0], [z, y1], [a, y1]];
                    pui.polygon(
                        Polygon::new("", PlotPoints::from(corners))
                            .fill_color(shade)
                            .stroke(egui::Stroke::NONE)
                            .allow_hover(false),
                    );
                }
            }
        });
}
