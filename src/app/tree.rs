//! The data panel: unit → channel → run with visibility checkboxes, the jobs running with
//! their progress, and recent files.

use super::Command;
use super::state::{AppState, JobKind};

impl AppState {
    pub fn tree_ui(&mut self, ui: &mut egui::Ui) {
        let mut commands = Vec::new();
        let mut select = None;
        for s in &mut self.sources {
            let id = s.id;
            let header = if s.unit.assumed {
                format!(
                    "{} (units assumed: {})",
                    s.unit.spec.name, s.unit.spec.channels[0].unit
                )
            } else {
                s.unit.spec.name.clone()
            };
            egui::CollapsingHeader::new(header)
                .id_salt(("source", id))
                .default_open(true)
                .show(ui, |ui| {
                    ui.horizontal(|ui| {
                        if ui
                            .small_button("show all")
                            .on_hover_text("Show every channel of every run")
                            .clicked()
                        {
                            s.visible.iter_mut().flatten().for_each(|v| *v = true);
                        }
                        if ui
                            .small_button("hide all")
                            .on_hover_text("Hide every curve of this unit")
                            .clicked()
                        {
                            s.visible.iter_mut().flatten().for_each(|v| *v = false);
                        }
                        if ui
                            .small_button("close")
                            .on_hover_text("Close this unit")
                            .clicked()
                        {
                            commands.push(Command::Close(id));
                        }
                    });
                    let runs: Vec<String> = (0..s.unit.runs.len()).map(|r| s.run_name(r)).collect();
                    for (c, spec) in s.unit.spec.channels.iter().enumerate() {
                        let label = format!("{} ({}, {})", spec.name, kind(spec.sensor), spec.unit);
                        egui::CollapsingHeader::new(label)
                            .id_salt(("channel", id, c))
                            .default_open(false)
                            .show(ui, |ui| {
                                for (r, run) in runs.iter().enumerate() {
                                    ui.horizontal(|ui| {
                                        let n = s.unit.runs[r].channels[c].curve.points.len();
                                        ui.checkbox(&mut s.visible[c][r], run.as_str())
                                            .on_hover_text(format!(
                                                "Show {} of {run} on the curves plot ({n} taus)",
                                                spec.name
                                            ));
                                        if ui
                                            .small_button("raw")
                                            .on_hover_text(
                                                "Show this channel's samples in time (Raw view)",
                                            )
                                            .clicked()
                                        {
                                            select = Some((id, c, r));
                                        }
                                        if let Some(Err(e)) = s.fits.get(&(r, c)) {
                                            ui.colored_label(
                                                ui.visuals().warn_fg_color,
                                                "fit failed",
                                            )
                                            .on_hover_text(e);
                                        }
                                    });
                                }
                            });
                    }
                });
        }
        if let Some(sel) = select {
            self.selected = Some(sel);
            self.settings.view = super::View::Raw;
        }
        self.commands.extend(commands);
        let mut jobs: Vec<_> = self.jobs.values().collect();
        jobs.sort_by_key(|j| j.handle.id);
        let loads: Vec<_> = jobs
            .iter()
            .filter(|j| matches!(j.kind, JobKind::Open(_)))
            .collect();
        let fits = jobs.len() - loads.len();
        if !jobs.is_empty() {
            ui.separator();
        }
        for j in loads {
            let JobKind::Open(paths) = &j.kind else {
                continue;
            };
            ui.label(super::logic::names(paths));
            ui.add(
                egui::ProgressBar::new(j.fraction)
                    .show_percentage()
                    .text(j.stage.clone()),
            );
        }
        if fits > 0 {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label(format!("fitting: {fits} jobs"));
            });
        }
    }
}

fn kind(k: allan_core::units::SensorKind) -> &'static str {
    match k {
        allan_core::units::SensorKind::Gyro => "gyro",
        allan_core::units::SensorKind::Accelerometer => "accelerometer",
    }
}
