//! The recording planner window: for the selected run, the length to record for target
//! uncertainties of its fitted coefficients, and the uncertainty it already gives
//! (`allan_core::plan`: the EDF of the points the fit uses, through the fit's weights).

use allan_core::plan::{PlanOptions, duration, predicted_uncertainty, required_samples};
use allan_core::units::coefficient_unit;
use allan_core::{Coefficients, Term};

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::widgets::NumberField;
use allan_report::figure::number;

/// The window and its targets (relative standard uncertainty per term; `None`: no target).
pub struct PlannerWindow {
    pub open: bool,
    targets: [Option<f64>; 5],
}

impl Default for PlannerWindow {
    fn default() -> Self {
        Self {
            open: false,
            // B within 10 %, K within 20 %: the example, a common test-plan demand.
            targets: [None, None, Some(0.1), Some(0.2), None],
        }
    }
}

fn cells(u: &[Option<f64>; 5]) -> String {
    let c: Vec<String> = Term::ALL
        .iter()
        .filter_map(|t| u[t.index()].map(|v| format!("{} ±{:.1} %", t.letter(), 100.0 * v)))
        .collect();
    if c.is_empty() {
        "no term resolved".into()
    } else {
        c.join("   ")
    }
}

impl PlannerWindow {
    pub fn ui(&mut self, ctx: &egui::Context, model: &Model) -> Vec<Command> {
        let mut open = self.open;
        egui::Window::new("Recording planner")
            .open(&mut open)
            .resizable(false)
            .collapsible(false)
            .default_width(520.0)
            .show(ctx, |ui| self.contents(ui, model));
        self.open = open;
        Vec::new()
    }

    fn contents(&mut self, ui: &mut egui::Ui, model: &Model) {
        let selected = model.selected.and_then(|id| {
            let s = model.source(id.source)?;
            let curve = s.curve(id.run, id.channel)?;
            let fit = s.fit(id.run, id.channel, model.settings.fit.method)?;
            let spec = &s.unit.spec.channels[id.channel];
            Some((s, id, curve, fit, spec))
        });
        let Some((s, id, curve, fit, spec)) = selected else {
            ui.label(
                "Choose a fitted run of a channel in the data panel: its levels are planned from.",
            );
            return;
        };
        let levels: Coefficients = fit.coefficients;
        // A term the fit resolved (a positive level to plan from).
        let resolved = |t: Term| levels.get(t).filter(|c| *c > 0.0);
        let samples = curve.intervals;
        let dt = curve.dt_s;
        let method = model.settings.fit.method;
        ui.label(format!(
            "{} {} {}: {samples} samples at dt = {dt} s ({}), levels from its {} fit:",
            s.name(),
            spec.name,
            s.run_name(id.run),
            duration(samples, dt),
            method.label()
        ));
        let rate = spec.unit.label.clone();
        egui::Grid::new("planner-levels").striped(true).show(ui, |ui| {
            for t in Term::ALL {
                let Some(c) = resolved(t) else {
                    continue;
                };
                ui.label(format!("{} ({})", t.letter(), t.name()));
                // In report units, as the table and the datasheet give them.
                let q = allan_core::units::to_report(&spec.unit, t, c);
                ui.label(format!("{} {}", number(q.value), q.unit))
                    .on_hover_text(format!("{} {}", number(c), coefficient_unit(t, &rate)));
                let mut on = self.targets[t.index()].is_some();
                if ui
                    .checkbox(&mut on, "target")
                    .on_hover_text("Plan for this coefficient's relative standard uncertainty")
                    .changed()
                {
                    self.targets[t.index()] = on.then_some(0.2);
                }
                if let Some(u) = self.targets[t.index()] {
                    let field = NumberField::new("within", u, 0.001..=0.99)
                        .display_factor(100.0)
                        .unit("%")
                        .id_salt(t.name())
                        .tooltip("Relative standard uncertainty (one sigma) wanted for this coefficient");
                    if let Some(v) = field.show(ui) {
                        self.targets[t.index()] = Some(v);
                    }
                } else {
                    ui.label("");
                }
                ui.end_row();
            }
        });
        let opts = PlanOptions {
            dt_s: dt,
            estimator: curve.estimator,
            max_error: model.settings.fit.max_error,
            method,
        };
        let targets: Vec<(Term, f64)> = Term::ALL
            .iter()
            .filter_map(|&t| {
                self.targets[t.index()]
                    .filter(|_| resolved(t).is_some())
                    .map(|u| (t, u))
            })
            .collect();
        let unresolved: Vec<String> = Term::ALL
            .iter()
            .filter(|t| self.targets[t.index()].is_some() && resolved(**t).is_none())
            .map(|t| t.letter().to_string())
            .collect();
        if !unresolved.is_empty() {
            ui.label(format!(
                "{} not resolved by this fit: no level to plan from (a longer run, or one where the term shows, gives it).",
                unresolved.join(", ")
            ));
        }
        ui.separator();
        ui.label(format!(
            "This run gives: {}",
            cells(&predicted_uncertainty(&levels, samples, &opts))
        ));
        if targets.is_empty() {
            ui.label("Tick a target to plan a recording length.");
        } else {
            match required_samples(&levels, &targets, &opts) {
                Ok(n) => {
                    ui.strong(format!(
                        "Record at least {n} samples = {} ({} times this run)",
                        duration(n, dt),
                        number(n as f64 / samples as f64)
                    ));
                    ui.label(format!(
                        "At that length: {}",
                        cells(&predicted_uncertainty(&levels, n, &opts))
                    ));
                }
                Err(e) => {
                    ui.colored_label(ui.visuals().error_fg_color, e.to_string());
                }
            }
        }
        ui.label(
            egui::RichText::new(format!(
                "One-sigma uncertainties predicted from the EDF of the points the fit uses ({} estimator, {} weights, bound {}), the points taken as independent; against 40 simulated runs: K within 10 %, B 20-30 % on the safe side.",
                curve.estimator,
                method.label(),
                model.settings.fit.max_error
            ))
            .weak(),
        );
    }
}
