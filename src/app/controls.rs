//! The fit controls: method, noise terms, the eq. (1) bound and the tau range. Every
//! change re-fits live.

use allan_core::Term;
use allan_core::fit::FitMethod;

use super::Command;
use super::state::AppState;

impl AppState {
    pub fn controls_ui(&mut self, ui: &mut egui::Ui) {
        let mut refit = false;
        let f = &mut self.settings.fit;
        ui.label("Fit method (drawn, and judged against the limits)");
        ui.horizontal(|ui| {
            let current = f.method();
            for (m, tip) in [
                (FitMethod::Mpo, "Multi-parameter optimisation: minimises the squared ln residuals of sigma^2 weighted by eq. (1) (the method's own fit). Ctrl+1"),
                (FitMethod::Ls, "IEEE 952 least squares on sigma^2 with non-negative coefficients. Ctrl+2"),
                (FitMethod::Wls, "Weighted least squares on sigma^2, weights from the eq. (1) error of each point. Ctrl+3"),
            ] {
                if ui
                    .selectable_label(current == m, m.as_str().to_uppercase())
                    .on_hover_text(tip)
                    .clicked()
                    && current != m
                {
                    self.commands.push(Command::SetMethod(m));
                }
            }
        });
        ui.label("Noise terms");
        ui.horizontal(|ui| {
            let mut terms = f.terms();
            for t in Term::ALL {
                let mut on = terms.contains(t);
                let tip = format!(
                    "{} {}: slope {:+} of sigma^2 in log-log. Unchecked: the term is not fitted.",
                    t.letter(),
                    t.name(),
                    t.exponent()
                );
                if ui
                    .checkbox(&mut on, t.letter().to_string())
                    .on_hover_text(tip)
                    .changed()
                {
                    terms = if on { terms.with(t) } else { terms.without(t) };
                    refit = true;
                }
            }
            f.terms = terms.to_string();
        });
        ui.horizontal(|ui| {
            ui.label("eq. (1) bound");
            let r = ui
                .add(
                    egui::Slider::new(&mut f.max_error, 0.01..=1.0)
                        .logarithmic(true)
                        .custom_formatter(|v, _| format!("{:.0} %", 100.0 * v)),
                )
                .on_hover_text("Points whose relative error 1/sqrt(2(N/m - 1)) (eq. 1) exceeds this bound are left out of the fit (drawn hollow).");
            refit |= r.drag_stopped() || (r.changed() && !r.dragged());
        });
        let mut limited = f.tau_range.is_some();
        if ui
            .checkbox(&mut limited, "limit the tau range")
            .on_hover_text("Fit only the points with tau in this range; or drag across the curves plot with the right mouse button.")
            .changed()
        {
            f.tau_range = limited.then_some((1e-2, 1e4));
            refit = true;
        }
        if let Some((lo, hi)) = &mut f.tau_range {
            ui.horizontal(|ui| {
                ui.label("τ from");
                let a = ui
                    .add(
                        egui::DragValue::new(lo)
                            .speed(0.01)
                            .range(1e-6..=*hi)
                            .suffix(" s"),
                    )
                    .on_hover_text("Smallest tau of the points fitted");
                ui.label("to");
                let b = ui
                    .add(
                        egui::DragValue::new(hi)
                            .speed(1.0)
                            .range(*lo..=1e9)
                            .suffix(" s"),
                    )
                    .on_hover_text("Largest tau of the points fitted");
                refit |= a.changed() || b.changed();
            });
        }
        if refit {
            self.commands.push(Command::Refit);
        }
        ui.separator();
        ui.checkbox(&mut self.settings.sigma, "plot σ instead of σ²")
            .on_hover_text("Allan deviation instead of variance; the slopes halve.");
        ui.checkbox(&mut self.settings.show_terms, "term lines")
            .on_hover_text(
                "Each fitted term's own line (first visible curve), labelled with its slope.",
            );
        ui.checkbox(&mut self.settings.show_tangents, "tangents")
            .on_hover_text("Lines of the characteristic slopes touching the measured curve from below, with the coefficient read off (IEEE 952): an upper bound of each term.");
    }
}
