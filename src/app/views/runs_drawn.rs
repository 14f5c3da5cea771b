//! The toolbar's choice of what a channel with several runs is drawn as: each run, the
//! runs' mean, or both.

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::model::settings::{PlotSettings, RunsDrawn};

/// The choice of drawing each run, the runs' mean, or both.
pub fn runs_drawn_ui(ui: &mut egui::Ui, model: &Model) -> Option<Command> {
    let plot = &model.settings.plot;
    let mut runs = plot.runs;
    egui::ComboBox::from_id_salt("runs-drawn")
        .selected_text(runs.label())
        .show_ui(ui, |ui| {
            for r in <RunsDrawn as strum::IntoEnumIterator>::iter() {
                ui.selectable_value(&mut runs, r, r.label());
            }
        })
        .response
        .on_hover_text(
            "A channel's runs, or their mean curve with its interval (the runs' noise and \
             their scatter), or both",
        );
    (runs != plot.runs).then(|| {
        Command::SetPlot(PlotSettings {
            runs,
            ..plot.clone()
        })
    })
}
