//! The results table: per channel and characteristic, in report units with one scale per
//! row (`10^-6 m/s`), the chosen method's mean over the runs ± its bootstrap uncertainty,
//! each run, the spread between runs, the other method's mean, the limit and the verdict.
//! A term the fit set to zero reads "not resolved" (never "pass"); a switched-off term
//! with a limit keeps its row, marked. The header stays while the rows scroll.

use allan_core::Term;
use allan_core::report::{Entry, Report, Verdict};
use egui::{Color32, RichText};
use egui_extras::{Column, TableBuilder};

use super::command::Command;
use super::model::Model;
use super::numfmt::RowScale;
use super::source::Source;
use crate::export::tables::find;

const PASS: Color32 = Color32::from_rgb(0x3c, 0xa0, 0x50);
const FAIL: Color32 = Color32::from_rgb(0xe0, 0x40, 0x40);

/// What a cell says of a characteristic.
enum Row<'a> {
    Fitted {
        entry: &'a Entry,
        other: Option<&'a Entry>,
    },
    /// Switched off, but the unit file has a limit for it.
    Off { limit: f64, unit: &'static str },
}

#[derive(Default)]
pub struct ResultsPanel {
    /// Only the characteristics that have a datasheet limit.
    limits_only: bool,
}

impl ResultsPanel {
    pub fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Vec<Command> {
        let key = model.report_key();
        ui.horizontal(|ui| {
            ui.heading("Results");
            ui.add_space(12.0);
            ui.checkbox(&mut self.limits_only, "only characteristics with a limit")
                .on_hover_text(
                    "Hide the rows without a datasheet limit (what the verdict is about)",
                );
        });
        let n = model.sources.len().max(1);
        for s in &model.sources {
            // One line of fixed height: the table's state (no jump when it changes).
            ui.horizontal(|ui| {
                ui.set_min_height(20.0);
                ui.strong(s.name());
                match &s.report {
                    Some((_, k)) if *k == key => {
                        ui.label(
                            RichText::new(
                                "up to date · * not resolved in some runs (hover the value)",
                            )
                            .weak(),
                        );
                    }
                    _ => {
                        ui.spinner();
                        ui.label(RichText::new("computing for the current settings…").weak());
                    }
                }
            });
            let height = (ui.available_height() / n as f32).max(80.0);
            match &s.report {
                None => {}
                Some((Err(e), _)) => {
                    ui.colored_label(ui.visuals().error_fg_color, e);
                }
                Some((Ok(r), _)) => {
                    ui.push_id(s.id, |ui| table_ui(ui, s, r, height, self.limits_only));
                }
            }
        }
        Vec::new()
    }
}

fn rows(r: &Report, channel: usize) -> Vec<(Term, Row<'_>)> {
    let (Some(&first), second) = (r.methods.first(), r.methods.get(1).copied()) else {
        return Vec::new();
    };
    let spec = &r.unit.channels[channel];
    Term::ALL
        .into_iter()
        .filter_map(|t| {
            if let Some(entry) = find(r, channel, t, first) {
                let other = second.and_then(|m| find(r, channel, t, m));
                return Some((t, Row::Fitted { entry, other }));
            }
            let limit = spec.limits[t.index()]?;
            let unit = allan_core::units::report_unit(spec.sensor, t).0;
            Some((t, Row::Off { limit, unit }))
        })
        .collect()
}

fn table_ui(ui: &mut egui::Ui, s: &Source, r: &Report, height: f32, limits_only: bool) {
    let runs = s.runs();
    let m = |i: usize| r.methods.get(i).map_or("", |m| m.label());
    let body: Vec<(usize, Term, Row<'_>)> = (0..r.unit.channels.len())
        .flat_map(|c| rows(r, c).into_iter().map(move |(t, row)| (c, t, row)))
        .filter(|(_, _, row)| {
            !limits_only
                || match row {
                    Row::Fitted { entry, .. } => entry.limit.is_some(),
                    Row::Off { .. } => true,
                }
        })
        .collect();
    ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Extend);
    TableBuilder::new(ui)
        .striped(true)
        .resizable(true)
        .max_scroll_height(height)
        .column(Column::auto().at_least(60.0))
        .column(Column::auto().at_least(150.0))
        .column(Column::auto().at_least(110.0))
        .column(Column::auto().at_least(110.0))
        .columns(Column::auto().at_least(60.0), runs)
        .column(Column::auto().at_least(60.0))
        .column(Column::auto().at_least(70.0))
        .column(Column::auto().at_least(60.0))
        .column(Column::remainder().at_least(90.0))
        .header(20.0, |mut h| {
            let head = |h: &mut egui_extras::TableRow<'_, '_>, text: String, tip: &str| {
                h.col(|ui| {
                    ui.strong(text).on_hover_text(tip);
                });
            };
            head(&mut h, "channel".into(), "Channel of the unit");
            head(&mut h, "characteristic".into(), "Noise term");
            head(&mut h, "unit".into(), "Report unit of the row, with the scale every number of the row is given in");
            let with_u = r.entries.iter().any(|e| e.uncertainty.is_some());
            if with_u {
                head(&mut h, format!("{} mean ± u", m(0)), "Mean over the runs ± its standard uncertainty from the parametric bootstrap of each run's fit (68 %)");
            } else {
                head(&mut h, format!("{} mean", m(0)), "Mean over the runs (no bootstrap: Settings, bootstrap refits)");
            }
            for run in 0..runs {
                head(&mut h, format!("{} {}", m(0), s.run_name(run)), "This run's fitted value");
            }
            head(&mut h, "spread".into(), "Standard deviation between the runs");
            head(&mut h, format!("{} mean", m(1)), "The other method's mean over the runs");
            head(&mut h, "limit".into(), "Datasheet limit (not more than), from the unit file");
            head(&mut h, "verdict".into(), "The chosen method's mean against the limit");
        })
        .body(|mut tb| {
            for (c, t, row) in &body_rows(&body) {
                tb.row(18.0, |mut ui_row| {
                    let name = &r.unit.channels[*c].name;
                    let mut cell = |text: RichText, tip: Option<String>| {
                        ui_row.col(|ui| {
                            let l = ui.label(text);
                            if let Some(tip) = tip {
                                l.on_hover_text(tip);
                            }
                        });
                    };
                    cell(RichText::new(name), None);
                    cell(RichText::new(format!("{} ({})", t.letter(), t.name())), None);
                    match row {
                        Row::Fitted { entry: e, other } => {
                            // The scale of the measured values; the limit is given in it too.
                            let reference = e.per_run.iter().fold(e.mean.abs(), |a, v| a.max(v.abs()));
                            let sc = RowScale::new(reference, e.mean, e.uncertainty);
                            cell(RichText::new(sc.unit(e.unit)), None);
                            let all_off = !e.resolved.iter().any(|&x| x);
                            let mean = if all_off {
                                RichText::new("not resolved").weak()
                            } else {
                                let mut m = match e.uncertainty {
                                    Some(u) => format!("{} ± {}", sc.format(e.mean), sc.format(u)),
                                    None => sc.format(e.mean),
                                };
                                if !e.all_resolved() {
                                    m.push_str(" *");
                                }
                                RichText::new(m)
                            };
                            let k = e.resolved.iter().filter(|x| !**x).count();
                            let tip = (k > 0).then(|| format!("not resolved in {k} of {} runs: the fit set the term to zero (an upper bound only)", e.resolved.len()));
                            cell(mean, tip);
                            for (v, ok) in e.per_run.iter().zip(&e.resolved) {
                                cell(if *ok { RichText::new(sc.format(*v)) } else { RichText::new("not resolved").weak() }, None);
                            }
                            cell(RichText::new(if all_off { String::new() } else { sc.format(e.spread) }), None);
                            let o = other.map_or(String::new(), |o| if o.all_resolved() { sc.format(o.mean) } else if o.resolved.iter().any(|x| *x) { format!("{} *", sc.format(o.mean)) } else { "not resolved".into() });
                            cell(RichText::new(o), None);
                            cell(RichText::new(e.limit.map_or(String::new(), |l| sc.format_short(l))), None);
                            let v = e.verdict();
                            let text = match v {
                                Verdict::Pass => RichText::new("pass").color(PASS),
                                Verdict::Fail => RichText::new("FAIL").color(FAIL).strong(),
                                Verdict::NotResolved if e.limit.is_some() => RichText::new("not resolved").color(Color32::GRAY),
                                _ => RichText::new(""),
                            };
                            cell(text, None);
                        }
                        Row::Off { limit, unit } => {
                            let sc = RowScale::new(*limit, *limit, None);
                            cell(RichText::new(sc.unit(unit)), None);
                            cell(RichText::new("term off: not fitted").weak(), Some("Switch the term on in the fit panel to judge it".into()));
                            for _ in 0..runs {
                                cell(RichText::new(""), None);
                            }
                            cell(RichText::new(""), None);
                            cell(RichText::new(""), None);
                            cell(RichText::new(sc.format_short(*limit)), None);
                            cell(RichText::new("not checked").color(Color32::GRAY), None);
                        }
                    }
                });
            }
        });
}

fn body_rows<'a>(b: &'a [(usize, Term, Row<'a>)]) -> Vec<(usize, Term, &'a Row<'a>)> {
    b.iter().map(|(c, t, r)| (*c, *t, r)).collect()
}
