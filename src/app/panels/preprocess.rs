//! The preprocessing panel: the steps in force for the chosen curve's unit (the unit
//! file's, and those typed here over them, as the CLI's flags take them: `10min`,
//! `mad:6`), and what was done to the chosen run of the channel (the log). Applying
//! analyses the unit again.

use std::collections::HashMap;

use allan_core::preprocess::{Detrend, GapMode, Preprocess, StepsText};

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::widgets::elided;

/// The fields of one unit, as typed (kept while the unit is re-analysed).
#[derive(Debug, Clone, Default, PartialEq)]
struct Draft {
    trim_start: String,
    trim_end: String,
    outliers: String,
    detrend: Option<Detrend>,
    average: String,
    gaps: Option<GapMode>,
    temp_comp: bool,
    /// The steps these fields were filled from (the unit's, when they were).
    from: StepsText,
}

impl Draft {
    fn of(s: &StepsText) -> Self {
        let text = |v: &Option<String>| v.clone().unwrap_or_default();
        Self {
            trim_start: text(&s.trim_start),
            trim_end: text(&s.trim_end),
            outliers: text(&s.outliers),
            detrend: s.detrend.as_deref().and_then(|d| d.parse().ok()),
            average: s.average.map(|a| a.to_string()).unwrap_or_default(),
            gaps: s.gaps.as_deref().and_then(|g| g.parse().ok()),
            temp_comp: s.temp_comp.is_some(),
            from: s.clone(),
        }
    }

    /// The steps typed, checked as a unit file's would be (the first that does not read).
    fn steps(&self) -> Result<StepsText, String> {
        let text = |v: &str| (!v.trim().is_empty()).then(|| v.trim().to_owned());
        let average = match self.average.trim() {
            "" => None,
            a => Some(
                a.parse::<usize>()
                    .map_err(|_| format!("average = {a}: give a whole number of samples"))?,
            ),
        };
        let s = StepsText {
            trim_start: text(&self.trim_start),
            trim_end: text(&self.trim_end),
            outliers: text(&self.outliers),
            detrend: self.detrend.map(|d| d.to_string()),
            average,
            gaps: self.gaps.map(|g| g.to_string()),
            temp_comp: self.temp_comp.then(|| "linear".to_owned()),
        };
        s.steps()?;
        Ok(s)
    }
}

/// `steps` with the run trimmed to the span `[keep_from_s, keep_to_s]` of a run
/// `duration_s` long (the raw view's selection).
pub fn with_kept_span(
    steps: &StepsText,
    keep_from_s: f64,
    keep_to_s: f64,
    duration_s: f64,
) -> StepsText {
    // "0s" where nothing is cut: it replaces a unit file's trim too.
    let seconds = |s: f64| Some(format!("{}s", (s * 1000.0).round() / 1000.0));
    StepsText {
        trim_start: seconds(keep_from_s.max(0.0)),
        trim_end: seconds((duration_s - keep_to_s).max(0.0)),
        ..steps.clone()
    }
}

#[derive(Default)]
pub struct PreprocessPanel {
    drafts: HashMap<u64, Draft>,
    /// The steps applied and not yet in force (the unit is being analysed again): its
    /// fields keep what was typed meanwhile, and after a failure.
    pending: HashMap<u64, Preprocess>,
}

impl PreprocessPanel {
    pub fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Vec<Command> {
        let mut out = Vec::new();
        let Some(id) = model.selected else {
            ui.label(egui::RichText::new("Choose a run of a channel in the data panel.").weak());
            return out;
        };
        let Some(s) = model.source(id.source) else {
            return out;
        };
        // The steps in force: the unit file's with the window's over them.
        let in_force = StepsText::of(&s.unit.spec.preprocess).unwrap_or_default();
        let draft = self
            .drafts
            .entry(s.id)
            .or_insert_with(|| Draft::of(&in_force));
        match self.pending.get(&s.id) {
            // In force now: the fields stay as typed.
            Some(p) if *p == s.unit.spec.preprocess => {
                self.pending.remove(&s.id);
                draft.from = in_force.clone();
            }
            Some(_) => {}
            // Steps applied elsewhere (the raw view) fill the fields, unless edited.
            None => {
                if draft.from != in_force && *draft == Draft::of(&draft.from) {
                    *draft = Draft::of(&in_force);
                }
            }
        }
        elided(ui, format!("{}: the steps in force", s.name()));
        egui::Grid::new(("steps", s.id))
            .num_columns(2)
            .min_col_width(86.0)
            .spacing([6.0, 3.0])
            .show(ui, |ui| {
                let field = |ui: &mut egui::Ui, label: &str, v: &mut String, hint: &str, tip: &str| {
                    let l = ui.add(egui::Label::new(label).wrap_mode(egui::TextWrapMode::Extend));
                    ui.add(
                        egui::TextEdit::singleline(v)
                            .hint_text(hint)
                            .desired_width(100.0),
                    )
                    .labelled_by(l.id)
                    .on_hover_text(tip);
                    ui.end_row();
                };
                field(ui, "trim start", &mut draft.trim_start, "e.g. 10min", "Drop the start of each run: a time (600s, 10min, 1.5h) or samples (5000samples). Right-drag on the raw view to choose the part kept.");
                field(ui, "trim end", &mut draft.trim_end, "e.g. 600s", "Drop the end of each run, as trim start.");
                field(ui, "outliers", &mut draft.outliers, "e.g. mad:6", "mad:FACTOR[:WINDOW]: a sample further than FACTOR × 1.4826 MAD from its window's median (WINDOW samples, default 1000) is replaced by that median; mad:6:split leaves it out and splits the run there (no difference across it).");
                ui.add(egui::Label::new("drift").wrap_mode(egui::TextWrapMode::Extend));
                egui::ComboBox::from_id_salt(("drift", s.id))
                    .selected_text(draft.detrend.map_or("kept".to_owned(), |d| d.to_string()))
                    .show_ui(ui, |ui| {
                        ui.selectable_value(&mut draft.detrend, None, "kept");
                        ui.selectable_value(&mut draft.detrend, Some(Detrend::Linear), "linear");
                        ui.selectable_value(&mut draft.detrend, Some(Detrend::Quadratic), "quadratic");
                    })
                    .response
                    .on_hover_text("Remove the least-squares line or parabola of the rate (a linear drift is what R would show: R then reads only what is left).");
                ui.end_row();
                field(ui, "average", &mut draft.average, "N samples", "Average groups of N samples: the interval becomes N dt.");
                ui.add(egui::Label::new("gaps").wrap_mode(egui::TextWrapMode::Extend));
                egui::ComboBox::from_id_salt(("gaps", s.id))
                    .selected_text(draft.gaps.map_or("refused".to_owned(), |g| g.to_string()))
                    .show_ui(ui, |ui| {
                        ui.selectable_value(&mut draft.gaps, None, "refused");
                        ui.selectable_value(&mut draft.gaps, Some(GapMode::Split), "split");
                        ui.selectable_value(&mut draft.gaps, Some(GapMode::Fill), "fill");
                    })
                    .response
                    .on_hover_text("Gaps in the time column: split (the segments' sums pooled, no difference across a gap) or fill (the line between the means on each side, counted). Refused: a gap is an error unless the unit ignores gaps.");
                ui.end_row();
                ui.add(egui::Label::new("temperature").wrap_mode(egui::TextWrapMode::Extend));
                ui.checkbox(&mut draft.temp_comp, "compensate")
                    .on_hover_text("rate − k (T − T0): k the fitted slope of the rate on the temperature column, T0 its mean (both logged).");
                ui.end_row();
            });
        let parsed = draft.steps();
        ui.horizontal(|ui| {
            let changed = parsed.as_ref().is_ok_and(|p| *p != in_force);
            if ui
                .add_enabled(changed, egui::Button::new("apply"))
                .on_hover_text("Analyse the unit again with these steps")
                .clicked()
                && let Ok(p) = &parsed
            {
                out.push(Command::SetSteps {
                    source: s.id,
                    steps: p.clone(),
                });
                if let Ok(steps) = p.steps() {
                    self.pending.insert(s.id, steps);
                }
            }
            if ui
                .add_enabled(
                    s.steps.typed != StepsText::default(),
                    egui::Button::new("unit's own"),
                )
                .on_hover_text("Drop the steps typed here: the unit file's own (if any) stay")
                .clicked()
            {
                out.push(Command::SetSteps {
                    source: s.id,
                    steps: StepsText::default(),
                });
            }
        });
        if ui
            .add_enabled(
                !s.steps.as_read && in_force != StepsText::default(),
                egui::Button::new("overlay as read"),
            )
            .on_hover_text("Open the same runs beside this unit with none of its steps: the curves before and after preprocessing overlaid")
            .clicked()
        {
            out.push(Command::OverlayAsRead(s.id));
        }
        if let Err(e) = &parsed {
            ui.add(
                egui::Label::new(egui::RichText::new(e).color(ui.visuals().warn_fg_color)).wrap(),
            );
        }
        log_ui(ui, model, id);
        out
    }
}

/// What was done to the chosen run of the channel.
fn log_ui(ui: &mut egui::Ui, model: &Model, id: crate::app::model::command::CurveId) {
    let Some(s) = model.source(id.source) else {
        return;
    };
    let Some(curve) = s.curve(id.run, id.channel) else {
        return;
    };
    let spec = &s.unit.spec.channels[id.channel];
    ui.add_space(4.0);
    elided(ui, format!("{} {}:", spec.name, s.run_name(id.run)));
    let lines = curve
        .preprocess
        .as_ref()
        .map(|log| crate::export::preprocess::steps(log, &spec.unit.label))
        .unwrap_or_default();
    if lines.is_empty() {
        ui.label(egui::RichText::new("analysed as read").weak());
        return;
    }
    for l in lines {
        ui.add(egui::Label::new(egui::RichText::new(format!("• {l}")).small()).wrap());
    }
    if let Some(log) = &curve.preprocess
        && log.changes_samples()
    {
        ui.label(
            egui::RichText::new(format!(
                "{} samples analysed (of {} rate samples read), as a rate",
                log.samples_out, log.samples_in
            ))
            .small(),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_part_kept_becomes_the_trims_and_keeps_the_other_steps() {
        let steps = StepsText {
            outliers: Some("mad:6".into()),
            trim_end: Some("1h".into()),
            ..StepsText::default()
        };
        let kept = with_kept_span(&steps, 120.25, 3000.0, 3600.0);
        assert_eq!(kept.trim_start.as_deref(), Some("120.25s"));
        assert_eq!(kept.trim_end.as_deref(), Some("600s"));
        assert_eq!(kept.outliers, steps.outliers);
        // From the very start: nothing trimmed there (over a unit file's trim too).
        assert_eq!(
            with_kept_span(&steps, 0.0, 3600.0, 3600.0)
                .trim_start
                .as_deref(),
            Some("0s")
        );
        let draft = Draft::of(&kept);
        assert_eq!(draft.steps().unwrap(), kept);
        let bad = Draft {
            average: "two".into(),
            ..draft
        };
        assert!(bad.steps().unwrap_err().contains("average = two"));
    }
}
