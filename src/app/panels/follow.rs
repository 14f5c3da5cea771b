//! What a followed recording shows: in the data panel its state (recorded length, rate,
//! "following"), the button that stops it and the targets field; in the results table the
//! cell of each target (met, or the uncertainty now and the time still needed).

use allan_core::plan::TargetStatus;
use egui::RichText;

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::model::follow::{Followed, target_label};
use crate::app::model::source::Source;

/// The data panel's part for a followed unit; owns the targets field as typed.
#[derive(Default)]
pub struct FollowStrip {
    /// The targets as typed (kept while they do not read).
    typed: Option<String>,
}

impl FollowStrip {
    pub fn ui(&mut self, ui: &mut egui::Ui, model: &Model, s: &Source, out: &mut Vec<Command>) {
        let Some(f) = model.follows.get(&s.id) else {
            return;
        };
        ui.horizontal(|ui| {
            // No animation: a followed file is looked at every 2 s, and the window draws
            // then (an idle follow costs no frames in between).
            ui.label(RichText::new("following").strong().color(ui.visuals().warn_fg_color))
                .on_hover_text("The file is read where it has grown every 2 s (every 10 s once it has not grown for 6 s); the curves, fits, spectrum and table are of the record so far");
            if ui
                .small_button("stop following")
                                .on_hover_text("Stop reading the file as it grows, and analyse every whole row written so far once more, as opening the file does")
                .clicked()
            {
                out.push(Command::StopFollowing(s.id));
            }
        });
        ui.add(egui::Label::new(RichText::new(state_text(f)).weak()).wrap())
            .on_hover_text("The length recorded so far, at the sample rate the time column (or the import) gives");
        ui.horizontal(|ui| {
            let l = ui.label("targets");
            let typed = self
                .typed
                .get_or_insert_with(|| model.settings.follow_targets.clone());
            let parsed = allan_core::plan::parse_targets(typed);
            let mut edit = egui::TextEdit::singleline(typed)
                .desired_width(120.0)
                .hint_text("B=10% K=20%");
            if parsed.is_err() {
                edit = edit.text_color(ui.visuals().error_fg_color);
            }
                        let r = ui.add(edit).labelled_by(l.id);
            let r = match &parsed {
                Ok(_) => r.on_hover_text("The relative uncertainty wanted of each coefficient: TERM=U, e.g. B=10% K=20%; the table says when each is met, or the time still needed"),
                Err(e) => r.on_hover_text(e.to_string()),
            };
            if r.changed()
                && allan_core::plan::parse_targets(typed).is_ok()
                && *typed != model.settings.follow_targets
            {
                out.push(Command::SetTargets(typed.clone()));
            }
        });
    }
}

/// "2 h 13 min recorded at 250 Hz (dt 4 ms), 2700000 samples a channel", how long since
/// the file last grew when it has stopped for a while, or that nothing is in yet.
fn state_text(f: &Followed) -> String {
    let quiet = f.last_growth.elapsed().as_secs_f64();
    let stopped = if quiet > 3.0 * crate::app::model::follow::FOLLOW_EVERY.as_secs_f64() {
        format!(" · no new rows for {}", duration_text(quiet))
    } else {
        String::new()
    };
    match &f.status {
        None => format!("waiting for the first rows{stopped}"),
        Some(st) => {
            let hz = 1.0 / st.dt_s;
            let rate = if (hz - hz.round()).abs() < 1e-6 * hz {
                format!("{hz:.0} Hz")
            } else {
                format!("{hz:.4} Hz")
            };
            format!(
                "{} recorded at {rate} (dt {} ms), {} samples a channel{stopped}",
                duration_text(st.recorded_s()),
                crate::app::widgets::format_value(st.dt_s * 1e3),
                st.samples
            )
        }
    }
}

/// A duration in words, to the minute from an hour on, else to the second: "2 h 13 min",
/// "13 min 5 s", "42 s".
pub fn duration_text(seconds: f64) -> String {
    let s = seconds.max(0.0).round() as u64;
    let (h, m, sec) = (s / 3600, (s % 3600) / 60, s % 60);
    match (h, m) {
        (0, 0) => format!("{sec} s"),
        (0, _) => format!("{m} min {sec} s"),
        _ => {
            // To the minute: the seconds rounded into it.
            let minutes = (seconds / 60.0).round() as u64;
            format!("{} h {} min", minutes / 60, minutes % 60)
        }
    }
}

/// A predicted duration to two significant figures (the prediction is known to some
/// 30 %, docs/method.md's planner): "25 s", "4.5 min", "45 min", "1 h 50 min", "250 h".
pub fn about_text(seconds: f64) -> String {
    let two = |x: f64| {
        let p = 10f64.powf(x.abs().log10().floor() - 1.0);
        (x / p).round() * p
    };
    match seconds {
        s if s < 60.0 => format!("{:.0} s", two(s.max(1.0))),
        s if s < 600.0 => format!("{:.1} min", two(s / 60.0)),
        s if s < 3600.0 => format!("{:.0} min", two(s / 60.0)),
        s if s < 36_000.0 => {
            let tens = (s / 600.0).round() as u64; // tens of minutes
            match tens % 6 {
                0 => format!("{} h", tens / 6),
                m => format!("{} h {} min", tens / 6, 10 * m),
            }
        }
        s => format!("{:.0} h", two(s / 3600.0)),
    }
}

/// The table cell of a target: met (with the uncertainty predicted now), or the
/// uncertainty now and the time still needed, or not resolved yet.
pub fn target_cell(t: &TargetStatus, dt_s: f64) -> (RichText, Option<String>) {
    // A tenth of a per cent below 100 % (so a value just over its target does not read
    // as equal to it); the target as it was typed.
    let pct = |u: f64| {
        let p = 100.0 * u;
        if p < 99.95 {
            format!("{p:.1} %")
        } else {
            format!("{p:.0} %")
        }
    };
    let want = target_label(t.term, t.target)
        .split_once(' ')
        .map_or_else(String::new, |(_, p)| p.to_owned());
    let tip = format!(
        "Target {}: the relative uncertainty the planner predicts for this coefficient from the channel's MPO fit of the record so far (its fitted levels), and the recording still needed to bring it within the target",
        target_label(t.term, t.target)
    );
    match (t.now, t.samples_needed) {
        (Some(u), Some(0)) => (
            RichText::new(format!("✔ met: {} ≤ {want}", pct(u)))
                .color(egui::Color32::from_rgb(90, 170, 90)),
            Some(tip),
        ),
        (Some(u), Some(n)) => (
            RichText::new(format!(
                "{} > {want}: ≈ {} more",
                pct(u),
                about_text(n as f64 * dt_s)
            )),
            Some(tip),
        ),
        (Some(u), None) => (
            RichText::new(format!(
                "{} > {want}: needs more than {} (the planner's reach)",
                pct(u),
                about_text(allan_core::plan::MAX_SAMPLES as f64 * dt_s)
            )),
            Some(tip),
        ),
        (None, _) => (
            RichText::new(format!("{want}: not resolved yet")).weak(),
            Some(format!(
                "{tip}. The fit of the record so far has no level for this term yet."
            )),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_read_as_they_are_known() {
        // Recorded (exact): to the second below an hour, to the minute above.
        assert_eq!(duration_text(42.4), "42 s");
        assert_eq!(duration_text(785.0), "13 min 5 s");
        assert_eq!(
            duration_text(2.0 * 3600.0 + 13.0 * 60.0 + 29.0),
            "2 h 13 min"
        );
        // Predicted (about 30 %): two significant figures.
        assert_eq!(about_text(24.6), "25 s");
        assert_eq!(about_text(270.0), "4.5 min");
        assert_eq!(about_text(2710.0), "45 min");
        assert_eq!(about_text(6660.0), "1 h 50 min");
        assert_eq!(about_text(7190.0), "2 h");
        assert_eq!(about_text(251.8 * 3600.0), "250 h");
    }
}
