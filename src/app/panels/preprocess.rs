//! The preprocessing panel: the steps in force for the chosen curve's unit (the unit
//! file's, and those typed here over them, as the CLI's flags take them: `10min`,
//! `mad:6`), and what was done to the chosen run of the channel (the log). Applying
//! analyses the unit again.

use std::collections::HashMap;

use allan_core::preprocess::{Preprocess, Step, StepsText};

use crate::app::model::steps::WindowSteps;
use crate::app::panels::steps_form::StepsForm;

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::widgets::elided;

/// The fields of one unit, as typed (kept while the unit is re-analysed), and the steps
/// they were filled from (the unit's, when they were).
#[derive(Debug, Clone, Default, PartialEq)]
struct Draft {
    form: StepsForm,
    from: StepsText,
}

impl Draft {
    fn of(s: &StepsText) -> Self {
        Self {
            form: StepsForm::of(s),
            from: s.clone(),
        }
    }

    /// Whether the fields are as they were filled.
    fn untouched(&self) -> bool {
        self.form == StepsForm::of(&self.from)
    }
}

/// What the window asks for when the fields `form` are applied over the steps
/// `in_force` (which hold `before`'s): each step changed in the fields is typed (each run's
/// own steps of the others stay), one emptied is taken out (`off`, of the unit and every
/// run; it stays out until typed again), the others as `before` had them.
pub fn window_steps(
    form: &StepsText,
    in_force: &StepsText,
    before: &WindowSteps,
) -> Result<(StepsText, Vec<Step>), String> {
    let (now, shown) = (form.steps()?, in_force.steps()?);
    let mut typed = before.typed.steps()?;
    let mut off = Vec::new();
    for s in Step::ALL {
        let changed = now.only(s) != shown.only(s);
        if changed {
            typed = typed.with_step(s, &now);
        }
        let out = before.off.contains(&s) || (changed && shown.has(s));
        if out && !typed.has(s) {
            off.push(s);
        }
    }
    Ok((StepsText::of(&typed).unwrap_or_default(), off))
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
                if draft.from != in_force && draft.untouched() {
                    *draft = Draft::of(&in_force);
                }
            }
        }
        elided(ui, format!("{}: the steps in force", s.name()));
        draft.form.ui(ui, s.id);
        let form = draft.form.steps();
        let parsed = form
            .as_ref()
            .map_err(Clone::clone)
            .and_then(|t| window_steps(t, &in_force, &s.steps));
        // (Compared as steps: `mad:6` is the `mad:6:1000` in force.)
        let asked = form.as_ref().ok().and_then(|f| f.steps().ok());
        ui.horizontal(|ui| {
            let changed = parsed.is_ok() && asked.as_ref() != Some(&s.unit.spec.preprocess);
            if ui
                .add_enabled(changed, egui::Button::new("apply"))
                .on_hover_text("Analyse the unit again with these steps")
                .clicked()
                && let Ok((p, off)) = &parsed
            {
                out.push(Command::SetSteps {
                    source: s.id,
                    typed: p.clone(),
                    off: off.clone(),
                });
                if let Some(steps) = &asked {
                    self.pending.insert(s.id, steps.clone());
                }
            }
            if ui
                .add_enabled(
                    !s.steps.typed.is_empty() || !s.steps.off.is_empty(),
                    egui::Button::new("unit's own"),
                )
                .on_hover_text("Drop the steps typed here: the unit file's own (if any) are back")
                .clicked()
            {
                out.push(Command::SetSteps {
                    source: s.id,
                    typed: StepsText::default(),
                    off: Vec::new(),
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
fn log_ui(ui: &mut egui::Ui, model: &Model, id: crate::app::model::keys::CurveId) {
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
        .map(|log| allan_report::preprocess_text::steps(log, &spec.unit.label))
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
                "{} samples analysed, as a rate ({} rate samples read{})",
                log.samples_out,
                log.samples_in,
                match log.gaps.map_or(0, |g| g.filled) {
                    0 => String::new(),
                    n => format!(", {n} made up by the fill"),
                }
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
        assert_eq!(StepsForm::of(&kept).steps().unwrap(), kept);
    }

    #[test]
    fn only_the_fields_changed_are_typed_and_an_emptied_one_stays_out() {
        let text = |pairs: &[(&str, &str)]| {
            let mut t = StepsText::default();
            for (k, v) in pairs {
                let v = Some((*v).to_owned());
                match *k {
                    "trim_start" => t.trim_start = v,
                    "outliers" => t.outliers = v,
                    "trim_end" => t.trim_end = v,
                    _ => unreachable!(),
                }
            }
            t
        };
        let unit_own = text(&[("trim_start", "300s"), ("outliers", "mad:6")]);
        // Outliers changed, the trim emptied: the outliers typed, the trim out.
        let (typed, off) = window_steps(
            &text(&[("outliers", "mad:4")]),
            &unit_own,
            &WindowSteps::default(),
        )
        .unwrap();
        assert_eq!(typed, text(&[("outliers", "mad:4:1000")]));
        assert_eq!(off, vec![Step::TrimStart]);
        let before = WindowSteps {
            typed,
            off,
            as_read: false,
        };
        let in_force = text(&[("outliers", "mad:4:1000")]);
        // A trim end added, the rest left: the outliers stay typed, the trim stays out.
        let (typed2, off2) = window_steps(
            &text(&[("outliers", "mad:4"), ("trim_end", "60s")]),
            &in_force,
            &before,
        )
        .unwrap();
        assert_eq!(
            typed2,
            text(&[("outliers", "mad:4:1000"), ("trim_end", "60s")])
        );
        assert_eq!(off2, vec![Step::TrimStart]);
        // Fields as shown (same steps, another spelling): nothing typed anew.
        let (typed3, _) = window_steps(&unit_own, &unit_own, &WindowSteps::default()).unwrap();
        assert_eq!(typed3, StepsText::default());
        // The trim typed again: no longer out.
        let (typed4, off4) = window_steps(
            &text(&[("trim_start", "60s")]),
            &StepsText::default(),
            &before,
        )
        .unwrap();
        assert_eq!(typed4.trim_start.as_deref(), Some("60s"));
        assert!(off4.is_empty(), "{off4:?}");
        let bad = text(&[("trim_end", "ten")]);
        let e = window_steps(&bad, &unit_own, &WindowSteps::default()).unwrap_err();
        assert!(e.contains("trim_end"), "{e}");
    }
}
