//! The frame's panels, drawn by [`Studio::frame`]: the menu and status bars, the side
//! panel, the results table, and the view under the row of its tabs.

use egui::Panel;

use crate::app::model::command::{Command, UICommand};
use crate::app::model::settings::View;
use crate::app::studio::Studio;

impl Studio {
    /// The menu bar, the status bar, the side panel, the results table and the view, each
    /// adding its actions and commands.
    pub(super) fn panels_ui(
        &mut self,
        ui: &mut egui::Ui,
        actions: &mut Vec<UICommand>,
        commands: &mut Vec<Command>,
    ) {
        let model = &self.model;
        Panel::top("menu").show(ui, |ui| {
            let (a, c) = self.menu.ui(ui, model);
            actions.extend(a);
            commands.extend(c);
        });
        Panel::bottom("status").show(ui, |ui| commands.extend(self.status.ui(ui, model)));
        // Side and bottom panels stay within bounds whatever their text (long lines are
        // elided), so the views and the table always keep room.
        let full = ui.available_size();
        self.side_panel_ui(ui, (0.4 * full.x).clamp(260.0, 520.0), commands);
        let model = &self.model;
        Panel::bottom("results")
            .resizable(true)
            .default_size(250.0)
            .size_range(140.0..=(0.55 * full.y).max(160.0))
            .show(ui, |ui| {
                commands.extend(self.results.ui(ui, model));
            });
        egui::CentralPanel::default().show(ui, |ui| {
            self.view_bar_ui(ui, actions, commands);
            let model = &self.model;
            commands.extend(match model.settings.view {
                View::Curves => self.curves.ui(ui, model),
                View::Compare => self.compare.ui(ui, model),
                View::Raw => self.raw.ui(ui, model),
                View::Stationarity => self.stationarity.ui(ui, model),
                View::Spectrum => self.spectrum.ui(ui, model),
            });
        });
    }

    /// The side panel (at most `side_max` wide): the fit controls, the data, the
    /// preprocessing.
    fn side_panel_ui(&mut self, ui: &mut egui::Ui, side_max: f32, commands: &mut Vec<Command>) {
        let model = &self.model;
        Panel::left("side")
            .resizable(true)
            .default_size(310.0)
            .size_range(240.0..=side_max)
            .show(ui, |ui| {
                // No text sizes the panel: its content gets the width it has (egui would
                // let it grow to the maximum), and what does not fit is cut ("…").
                crate::app::widgets::hold_width(ui);
                // Wider content scrolls sideways inside the panel instead of widening it.
                let scroll = egui::ScrollArea::both().auto_shrink([false, false]);
                scroll.show_viewport(ui, |ui, view| {
                    // Text cut at the visible width; only what cannot be cut scrolls.
                    ui.set_max_width(view.width());
                    // The fit controls first: their place never moves under the pointer.
                    ui.heading("Fit");
                    commands.extend(self.fit.ui(ui, model));
                    ui.separator();
                    ui.heading("Data");
                    commands.extend(self.data.ui(ui, model));
                    ui.separator();
                    ui.heading("Preprocessing");
                    commands.extend(self.preprocess.ui(ui, model));
                });
            });
    }

    /// The row above the view: its tabs, Reset view, the curves' toolbar, the runs drawn
    /// and the hint of what the pointer does.
    fn view_bar_ui(
        &mut self,
        ui: &mut egui::Ui,
        actions: &mut Vec<UICommand>,
        commands: &mut Vec<Command>,
    ) {
        let model = &self.model;
        ui.horizontal(|ui| {
            ui.set_max_width(ui.available_width());
            for (c, v) in [
                (UICommand::ViewCurves, View::Curves),
                (UICommand::ViewCompare, View::Compare),
                (UICommand::ViewRaw, View::Raw),
                (UICommand::ViewStationarity, View::Stationarity),
                (UICommand::ViewSpectrum, View::Spectrum),
            ] {
                if ui
                    .selectable_label(model.settings.view == v, c.label())
                    .on_hover_text(c.tooltip_with_shortcut(ui.ctx()))
                    .clicked()
                {
                    commands.push(Command::SetView(v));
                }
            }
            ui.separator();
            if ui
                .button(UICommand::ResetPlot.label())
                .on_hover_text(UICommand::ResetPlot.tooltip_with_shortcut(ui.ctx()))
                .clicked()
            {
                actions.push(UICommand::ResetPlot);
            }
            if model.settings.view == View::Curves {
                self.curves.toolbar_ui(ui, model);
            }
            if matches!(model.settings.view, View::Curves | View::Compare) {
                commands.extend(crate::app::views::runs_drawn::runs_drawn_ui(ui, model));
            }
            // Cut to the width left, so that the row never widens the views.
            let hint = match model.settings.view {
                View::Curves | View::Compare => {
                    "scroll: zoom · drag: pan · right-drag: fit τ range"
                }
                View::Raw => "scroll: zoom · drag: pan · right-drag: the part kept",
                View::Stationarity | View::Spectrum => "scroll: zoom · drag: pan",
            };
            crate::app::widgets::elided(ui, egui::RichText::new(hint).weak());
        });
    }
}
