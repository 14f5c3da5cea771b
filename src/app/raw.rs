//! The raw view: one channel's samples in time as a min/max envelope decimated to the
//! plot's width, so millions of samples draw fast; jumps and drift show before the
//! variance is trusted.

use egui_plot::{Line, Plot};

use super::state::AppState;

impl AppState {
    pub fn raw_ui(&mut self, ui: &mut egui::Ui) {
        let Some((sid, c, r)) = self.selected else {
            ui.label("Choose a channel's \"raw\" button in the data panel.");
            return;
        };
        let Some(s) = self.source(sid) else {
            ui.label("The channel's unit was closed.");
            return;
        };
        let Some(ch) = s.unit.runs.get(r).and_then(|run| run.channels.get(c)) else {
            return;
        };
        let spec = &s.unit.spec.channels[c];
        let env = ch.envelope.clone();
        ui.label(format!(
            "{} {} — {} samples every {} s ({:.1} min), times the scale factor, in {}",
            spec.name,
            s.run_name(r),
            env.len(),
            env.dt_s,
            env.duration_s() / 60.0,
            spec.unit
        ));
        let width = ui.available_width().max(100.0) as usize;
        Plot::new("raw")
            .x_axis_label("t (s)")
            .y_axis_label(format!("rate ({})", spec.unit))
            .include_x(0.0)
            .include_x(env.duration_s())
            .show(ui, |pui| {
                let b = pui.plot_bounds();
                let (t0, t1) = (b.min()[0], b.max()[0]);
                let (t0, t1) = if t1 > t0 {
                    (t0, t1)
                } else {
                    (0.0, env.duration_s())
                };
                let pts = env.points(t0, t1, width);
                pui.line(Line::new(spec.name.clone(), pts).width(1.0));
            });
    }
}
