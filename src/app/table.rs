//! The results table: per channel and characteristic, the chosen method's run mean ± its
//! bootstrap uncertainty and each run, the other method beside it, the datasheet limit
//! and the verdict, in report units.

use allan_core::fit::FitMethod;
use allan_core::report::{Entry, Report};
use egui::{Color32, RichText};

use super::axes::number;
use super::state::AppState;

const PASS: Color32 = Color32::from_rgb(0x3c, 0xa0, 0x50);
const FAIL: Color32 = Color32::from_rgb(0xe0, 0x40, 0x40);

impl AppState {
    pub fn table_ui(&mut self, ui: &mut egui::Ui) {
        let current = self.settings.fit.clone();
        egui::ScrollArea::both()
            .auto_shrink([false, false])
            .show(ui, |ui| {
                for s in &self.sources {
                    ui.strong(s.name());
                    match &s.report {
                        None => {
                            ui.horizontal(|ui| {
                                ui.spinner();
                                ui.label("computing the table…");
                            });
                        }
                        Some(Err(e)) => {
                            ui.colored_label(ui.visuals().error_fg_color, e);
                        }
                        Some(Ok(r)) => {
                            if s.report_for.as_ref() != Some(&current) {
                                ui.label(
                                    RichText::new("(updating for the new fit settings…)").weak(),
                                );
                            }
                            let runs: Vec<String> =
                                (0..s.unit.runs.len()).map(|i| s.run_name(i)).collect();
                            report_grid_ui(ui, r, &runs, s.id);
                        }
                    }
                    ui.add_space(6.0);
                }
            });
    }
}

fn report_grid_ui(ui: &mut egui::Ui, r: &Report, runs: &[String], id: u64) {
    let (Some(&first), second) = (r.methods.first(), r.methods.get(1).copied()) else {
        return;
    };
    let m = |x: FitMethod| x.as_str().to_uppercase();
    egui::Grid::new(("report", id)).striped(true).num_columns(6 + runs.len()).show(ui, |ui| {
        ui.strong("channel");
        ui.strong("characteristic");
        ui.strong("unit");
        ui.strong(format!("{} mean ± u", m(first)))
            .on_hover_text("Mean over runs ± its standard uncertainty from the parametric bootstrap of each run's fit (68 %)");
        for run in runs {
            ui.strong(format!("{} {run}", m(first)));
        }
        if let Some(s) = second {
            ui.strong(format!("{} mean", m(s)));
        }
        ui.strong("limit").on_hover_text("Datasheet limit (not more than), from the unit file");
        ui.strong("verdict").on_hover_text(format!("The {} mean against the limit", m(first)));
        ui.end_row();
        for (ci, spec) in r.unit.channels.iter().enumerate() {
            for term in r.terms.iter() {
                let find = |method| {
                    r.entries
                        .iter()
                        .find(|e: &&Entry| e.channel == ci && e.term == term && e.method == method)
                };
                let Some(e) = find(first) else { continue };
                ui.label(&spec.name);
                ui.label(format!("{} ({})", term.letter(), term.name()));
                ui.label(e.unit);
                let mean = match e.uncertainty {
                    Some(u) => format!("{} ± {}", number(e.mean), number(u)),
                    None => number(e.mean),
                };
                ui.label(mean).on_hover_text(format!(
                    "spread between runs {}",
                    number(e.spread)
                ));
                for v in &e.per_run {
                    ui.label(number(*v));
                }
                if let Some(other) = second.and_then(find) {
                    ui.label(number(other.mean));
                }
                ui.label(e.limit.map(number).unwrap_or_default());
                match e.pass {
                    Some(true) => ui.colored_label(PASS, "pass"),
                    Some(false) => ui.colored_label(FAIL, "FAIL"),
                    None => ui.label(""),
                };
                ui.end_row();
            }
        }
    });
}
