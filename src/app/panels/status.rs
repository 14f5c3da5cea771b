//! The foot of the window: the status line, whose job indicator always takes the same
//! space, and the error panel: a window over the foot that lists every error (each
//! dismissable), so that an error never moves the layout under the pointer.

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::model::jobs::JobKind;

#[derive(Default)]
pub struct StatusBar {
    /// How long the last frame's layout took (ms).
    pub frame_ms: f32,
}

impl StatusBar {
    #[allow(
        clippy::unused_self,
        clippy::needless_pass_by_ref_mut,
        reason = "one signature for every panel, stateless or not"
    )]
    pub fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Vec<Command> {
        let mut out = Vec::new();
        // While the import dialog is open it lists the errors itself (this window would
        // cover its buttons).
        if !model.errors.is_empty() && model.import.is_none() {
            egui::Window::new(format!("Errors ({})", model.errors.len()))
                .id(egui::Id::unique("errors"))
                .anchor(egui::Align2::LEFT_BOTTOM, [8.0, -36.0])
                .resizable(false)
                .default_width(900.0)
                .show(ui.ctx(), |ui| {
                    egui::ScrollArea::vertical()
                        .max_height(200.0)
                        .show(ui, |ui| {
                            for (i, e) in model.errors.iter().enumerate() {
                                ui.horizontal(|ui| {
                                    if ui
                                        .small_button("dismiss")
                                        .on_hover_text("Remove this message")
                                        .clicked()
                                    {
                                        out.push(Command::DismissError(i));
                                    }
                                    ui.colored_label(ui.visuals().error_fg_color, e);
                                });
                            }
                        });
                });
        }
        ui.horizontal(|ui| {
            ui.set_min_height(20.0);
            let count =
                |f: fn(&JobKind) -> bool| model.jobs.values().filter(|j| f(&j.kind)).count();
            let loads = count(|k| {
                matches!(
                    k,
                    JobKind::Open { .. } | JobKind::Preview { .. } | JobKind::Topics { .. }
                )
            });
            let exports = count(|k| matches!(k, JobKind::Export { .. }));
            let spectra = count(|k| matches!(k, JobKind::Spectra { .. }));
            let fits = model.jobs.len() - loads - exports - spectra;
            // Fixed width, so nothing beside it moves when jobs come and go.
            ui.allocate_ui(egui::vec2(190.0, 18.0), |ui| {
                ui.horizontal(|ui| {
                    if model.busy() {
                        crate::app::widgets::busy(ui);
                        let plural = |n: usize, one: &str, many: &str| {
                            format!("{n} {}", if n == 1 { one } else { many })
                        };
                        let mut parts = Vec::new();
                        if loads > 0 {
                            parts.push(plural(loads, "load", "loads"));
                        }
                        if fits > 0 {
                            parts.push(plural(fits, "fit", "fits"));
                        }
                        if spectra > 0 {
                            parts.push("spectra".to_owned());
                        }
                        if exports > 0 {
                            parts.push(plural(exports, "export", "exports"));
                        }
                        ui.label(parts.join(", "));
                    } else {
                        ui.label("ready");
                    }
                });
            });
            ui.separator();
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                ui.label(format!("frame {:.1} ms", self.frame_ms))
                    .on_hover_text("Time to lay out the last frame");
                ui.separator();
                // The rest of the line, never more: a long path is cut, whole on hover.
                ui.with_layout(egui::Layout::left_to_right(egui::Align::Center), |ui| {
                    crate::app::widgets::elided(ui, &model.status);
                });
            });
        });
        out
    }
}
