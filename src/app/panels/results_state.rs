//! The state line of a unit's results table: loading, analysing again (how many curves),
//! computing for other settings (what the greyed values are of), following, the bootstrap
//! under way, or up to date.

use egui::RichText;

use crate::app::model::Model;
use crate::app::model::keys::ReportKey;
use crate::app::model::source::Source;

/// What the table of `s` is, against the settings in force `key`.
pub fn state_ui(ui: &mut egui::Ui, model: &Model, s: &Source, key: &ReportKey) {
    let key = *key;
    match &s.report {
        _ if s.report.is_none() && s.is_loading() => {
            crate::app::widgets::busy(ui);
            let (done, all) = (s.curves_in(), s.runs() * s.channels());
            ui.label(
                RichText::new(format!(
                    "the table follows once every curve is analysed ({done} of {all})"
                ))
                .weak(),
            );
        }
        Some((_, k)) if *k == key && model.jobs.analysing(s.id) => {
            crate::app::widgets::busy(ui);
            crate::app::widgets::elided(
                ui,
                RichText::new(format!(
                    "analysing again (new steps or files){} · the greyed values are those before",
                    curves_done(model, s)
                ))
                .weak(),
            );
        }
        Some((_, k)) if *k == key && model.follows.contains_key(&s.id) => {
            let left: Vec<String> = model.follows[&s.id]
                .unresolved
                .iter()
                .filter(|(_, t)| !t.is_empty())
                .filter_map(|(&c, t)| {
                    let name = &s.unit.spec.channels.get(c)?.name;
                    Some(format!("{name} without {t}"))
                })
                .collect();
            let targets = if left.is_empty() {
                "targets from each channel's MPO fit".to_owned()
            } else {
                format!(
                    "targets from each channel's MPO fit less the terms it does not resolve ({})",
                    left.join(", ")
                )
            };
            crate::app::widgets::elided(
                ui,
                RichText::new(format!(
                    "following · the fits of the record so far, made again as it grows · {targets}"
                ))
                .weak(),
            );
        }
        Some((_, k)) if *k == key && s.provisional => {
            crate::app::widgets::busy(ui);
            ui.label(
                RichText::new("values in · the uncertainties (±) follow from the bootstrap").weak(),
            );
        }
        Some((_, k)) if *k == key => {
            ui.label(
                RichText::new("up to date · * not resolved in some runs (hover the value)").weak(),
            );
        }
        Some((_, k)) => {
            crate::app::widgets::busy(ui);
            let done = curves_done(model, s);
            crate::app::widgets::elided(
                ui,
                RichText::new(stale_text(k, &key).replacen("…", &format!("{done}…"), 1)).weak(),
            );
        }
        None => {
            crate::app::widgets::busy(ui);
            ui.label(RichText::new("computing for the current settings…").weak());
        }
    }
}

/// The state line of a table made for other settings than those in force (`now`): what is
/// being computed, and what the greyed values below are of.
fn stale_text(table: &ReportKey, now: &ReportKey) -> String {
    let label = crate::app::panels::fit_panel::estimator_label;
    if table.analysis.estimator != now.analysis.estimator {
        format!(
            "computing the {} curves… · the greyed values are of the {} curves",
            label(now.analysis.estimator),
            label(table.analysis.estimator)
        )
    } else if table.analysis != now.analysis {
        format!(
            "computing the curves on the {} grid… · the greyed values are of the {} grid",
            now.analysis.grid.label(),
            table.analysis.grid.label()
        )
    } else {
        "computing for the current settings… · the greyed values are of the settings before"
            .to_owned()
    }
}

/// How far the analysis running for `s` is: ` (5 of 16 curves)`, or nothing.
fn curves_done(model: &Model, s: &Source) -> String {
    model.jobs.analysis_of(s.id).map_or(String::new(), |j| {
        format!(" ({} of {} curves)", j.curves, s.runs() * s.channels())
    })
}
