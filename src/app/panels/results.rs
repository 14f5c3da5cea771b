//! The results table: per channel and characteristic, in report units with one scale per
//! row (`10^-6 m/s`), the chosen method's mean over the runs ± its bootstrap uncertainty,
//! each run, the spread between runs, the other method's mean, the limit and the verdict.
//! A term the fit set to zero reads "not resolved" (never "pass"); a switched-off term
//! with a limit keeps its row, marked. The header stays while the rows scroll.

use allan_core::Term;
use allan_core::report::{Entry, Report, Verdict};
use egui::{Color32, RichText};
use egui_extras::{Column, TableBuilder};

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::model::source::Source;
use allan_report::RowScale;
use allan_report::tables::find;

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
        // Each unit's share of the panel, less its state line and the table's header: the
        // tables fill the panel without growing it.
        let gap = ui.spacing().item_spacing.y;
        let height = (ui.available_height() / n as f32 - 2.0 * (LINE_H + gap) - gap).max(80.0);
        for s in &model.sources {
            // One line of fixed height: the table's state (no jump when it changes).
            ui.horizontal(|ui| {
                ui.set_min_height(LINE_H);
                ui.strong(s.name());
                crate::app::panels::results_state::state_ui(ui, model, s, &key);
                crate::app::panels::left_out::contamination_ui(ui, s);
                crate::app::panels::left_out::ui(ui, s, model.settings.fit.method);
            });
            match &s.report {
                None => {}
                Some((Err(e), _)) => {
                    ui.colored_label(ui.visuals().error_fg_color, e);
                }
                Some((Ok(r), k)) => {
                    let targets = model.follows.get(&s.id).map(|f| &f.targets);
                    // A table of other settings than those in force is greyed (its state
                    // line names them): never read as the current one.
                    let current = *k == key && !model.jobs.analysing(s.id);
                    ui.push_id(s.id, |ui| {
                        ui.add_enabled_ui(current, |ui| {
                            table_ui(ui, s, r, height, self.limits_only, targets);
                        });
                    });
                }
            }
        }
        // The panel keeps its height whatever it shows, so the plots above do not jump when
        // a table arrives.
        ui.allocate_space(ui.available_size());
        Vec::new()
    }
}

/// Height of a unit's state line and of the table's header row.
const LINE_H: f32 = 20.0;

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

/// The table of `s`; with `targets` (a followed unit's, by channel) a last column marks
/// each target met or says what it still needs.
fn table_ui(
    ui: &mut egui::Ui,
    s: &Source,
    r: &Report,
    height: f32,
    limits_only: bool,
    targets: Option<&std::collections::HashMap<usize, Vec<allan_core::plan::TargetStatus>>>,
) {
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
    // The verdict beside the mean (read first), the runs last; wider than the panel, the
    // table scrolls sideways.
    egui::ScrollArea::horizontal().show(ui, |ui| {
    let mut table = TableBuilder::new(ui)
        .striped(true)
        .resizable(true)
        .min_scrolled_height(height)
        .max_scroll_height(height)
        .column(Column::auto().at_least(60.0))
        .column(Column::auto().at_least(150.0))
        .column(Column::auto().at_least(110.0))
        .column(Column::auto().at_least(110.0))
                        .columns(Column::auto().at_least(150.0), usize::from(targets.is_some()))
        .column(Column::auto().at_least(60.0))
        .column(Column::auto().at_least(90.0))
        .column(Column::auto().at_least(70.0))
        .column(Column::auto().at_least(60.0))
                .columns(Column::auto().at_least(60.0), runs.saturating_sub(1));
        table = table.column(Column::remainder().at_least(60.0));
    let dt_s = s.unit.runs.first().map_or(f64::NAN, |run| run.dt_s);
    table
        .header(LINE_H, |mut h| {
            let head = |h: &mut egui_extras::TableRow<'_, '_>, text: String, tip: &str| {
                h.col(|ui| {
                    ui.strong(text).on_hover_text(tip);
                });
            };
            head(&mut h, "channel".into(), "Channel of the unit");
            head(&mut h, "characteristic".into(), "Noise term");
            head(&mut h, "unit".into(), "Report unit of the row, with the scale every number of the row is given in");
            let with_u = s.provisional || r.entries.iter().any(|e| e.uncertainty.is_some());
            if with_u {
                head(&mut h, format!("{} mean ± 68 %", m(0)), "Mean over the runs ± the half-width of its 68 % interval: the larger of the runs' own (bootstrap) uncertainty and their scatter s/sqrt(n), with Student's t; hover a value for which part dominates. ! = the fit misses its points");
            } else {
                head(&mut h, format!("{} mean", m(0)), "Mean over the runs (no bootstrap: Settings, bootstrap refits)");
            }
            if targets.is_some() {
                head(&mut h, "target".into(), "The relative uncertainty wanted of the term: met, or the uncertainty predicted now and the time still needed (from the MPO fit of the record so far)");
            }
            head(&mut h, "limit".into(), "Datasheet limit (not more than), from the unit file");
                                    head(&mut h, "verdict".into(), "The chosen method's mean against the limit");
            head(&mut h, format!("{} mean", m(1)), "The other method's mean over the runs (* not resolved in some runs, ! its fit misses its points)");
            head(&mut h, "spread".into(), "Standard deviation between the runs");
            // Where the run files' names differ stays in view.
            let names: Vec<String> = (0..runs).map(|run| s.run_name(run)).collect();
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            for (name, short) in names.iter().zip(crate::app::widgets::distinct_tails(&refs)) {
                // A header no wider than its numbers need (the whole name on hover).
                let mut short_head: String = short.chars().take(16).collect();
                if short.chars().count() > 16 {
                    short_head.push('…');
                }
                let short = short_head;
                                head(&mut h, format!("{} {short}", m(0)), &format!("{name}: this run's fitted value"));
            }
                    })
        .body(|mut tb| {
            for (c, t, row) in &body {
                tb.row(18.0, |mut ui_row| {
                    let name = RichText::new(&r.unit.channels[*c].name);
                    let term = RichText::new(format!("{} ({})", t.letter(), t.name()));
                    let cells = reorder(match row {
                        Row::Fitted { entry, other } => fitted_cells(entry, *other, s.provisional),
                        Row::Off { limit, unit } => off_cells(*limit, unit, runs),
                    });
                                        let target = targets.map(|by_channel| {
                        by_channel
                            .get(c)
                            .and_then(|ts| ts.iter().find(|x| x.term == *t))
                            .map_or((RichText::new(""), None), |x| {
                                crate::app::panels::follow::target_cell(x, dt_s)
                            })
                    });
                                                            // The target beside the mean (in view in the narrowest window).
                    let mut cells = cells;
                    if let Some(t) = target {
                        cells.insert(cells.len().min(2), t);
                    }
                    for (text, tip) in [(name, None), (term, None)].into_iter().chain(cells) {
                        ui_row.col(|ui| {
                            let l = ui.label(text);
                            if let Some(tip) = tip {
                                l.on_hover_text(tip);
                            }
                        });
                    }
                });
            }
        });
    });
}

/// The cells `[unit, mean, runs.., spread, other mean, limit, verdict]` in the table's
/// order `[unit, mean, limit, verdict, other mean, spread, runs..]`.
fn reorder(mut cells: Vec<Cell>) -> Vec<Cell> {
    let tail = cells.split_off(cells.len().saturating_sub(4));
    let runs = cells.split_off(cells.len().min(2));
    let [spread, other, limit, verdict]: [Cell; 4] = match tail.try_into() {
        Ok(t) => t,
        Err(t) => return cells.into_iter().chain(runs).chain(t).collect(),
    };
    cells.extend([limit, verdict, other, spread]);
    cells.extend(runs);
    cells
}

/// A table cell: its text and tooltip.
type Cell = (RichText, Option<String>);

fn plain(text: impl Into<String>) -> Cell {
    (RichText::new(text.into()), None)
}

fn weak(text: &str) -> Cell {
    (RichText::new(text).weak(), None)
}

/// The cells after the characteristic of a fitted term: unit with the row's scale, mean ±
/// u, each run, spread, the other method's mean, limit, verdict.
fn fitted_cells(e: &Entry, other: Option<&Entry>, provisional: bool) -> Vec<Cell> {
    // The row's scale puts its mean between 0.1 and 999 (plain units where it already
    // reads so); the runs, the spread and the limit (with its own digits) share it.
    // A mean that is not a number or 0 (no run resolved) gives no scale: the other method's
    // mean, else the largest run's, does.
    let reference = [Some(e.mean), other.map(|o| o.mean)]
        .into_iter()
        .flatten()
        .chain(e.per_run.iter().copied())
        .find(|v| v.is_finite() && *v > 0.0)
        .unwrap_or(0.0);
    let sc = RowScale::new(reference, e.mean, e.uncertainty);
    let unresolved = e.resolved.iter().filter(|r| !**r).count();
    let none = unresolved == e.resolved.len();
    let mut cells = vec![plain(sc.unit(e.unit))];
    if !e.estimable {
        cells.push((
            RichText::new("not estimable").weak(),
            Some("The estimator cannot see this term (a Hadamard variance cancels a rate ramp): choose OAVAR for it".into()),
        ));
        cells.extend((0..e.per_run.len() + 2).map(|_| plain("")));
        cells.push(plain(e.limit.map_or(String::new(), |l| sc.format_short(l))));
        cells.push((RichText::new("not estimable").color(Color32::GRAY), None));
        return cells;
    }
    cells.push(if none {
        weak("not resolved")
    } else {
        let mut tips: Vec<String> = Vec::new();
        let mut m = match e.uncertainty {
            Some(u) => format!("{} ± {}", sc.format(e.mean), sc.format(u)),
            None if provisional => {
                tips.push("the bootstrap uncertainty is being computed".into());
                format!("{} ± …", sc.format(e.mean))
            }
            None => sc.format(e.mean),
        };
        if let Some(b) = e.budget {
            tips.push(uncertainty_tip(&b, &sc, e.per_run.len()));
        }
        if unresolved > 0 {
            m.push_str(" *");
            tips.push(format!(
                "not resolved in {unresolved} of {} runs: the fit set the term to zero (an upper bound only)",
                e.resolved.len()
            ));
        }
        let mut text = RichText::new(m);
        if e.misses_points() {
            text = RichText::new(format!("{} !", text.text())).color(FAIL);
            let worst = e.misfit.iter().fold(0.0f64, |a, &b| a.max(b));
            tips.push(format!(
                "the fit misses its points: a used point lies {worst:.1} standard errors from the fitted curve (more than 3): the value is suspect; look at the residuals"
            ));
        }
        (text, (!tips.is_empty()).then(|| tips.join("\n")))
    });
    for (v, ok) in e.per_run.iter().zip(&e.resolved) {
        cells.push(if *ok {
            plain(sc.format_run(*v))
        } else {
            weak("not resolved")
        });
    }
    // No spread of a single run, nor of a term no run resolved.
    cells.push(plain(if none || e.per_run.len() < 2 {
        String::new()
    } else {
        sc.format(e.spread)
    }));
    // The other method's mean, marked like the chosen one's: * some runs not resolved,
    // ! its fit misses its points.
    let miss = |o: &Entry| if o.misses_points() { " !" } else { "" };
    cells.push(match other {
        Some(o) if !o.estimable => weak("not estimable"),
        Some(o) if o.all_resolved() => plain(format!("{}{}", sc.format(o.mean), miss(o))),
        Some(o) if o.resolved.iter().any(|r| *r) => {
            plain(format!("{} *{}", sc.format(o.mean), miss(o)))
        }
        Some(_) => weak("not resolved"),
        None => plain(""),
    });
    cells.push(match (e.limit, e.judged) {
        (Some(l), Some(j)) => (
            RichText::new(format!("{} vs σ min {}", sc.format_short(l), sc.format(j))),
            Some(format!(
                "This limit is a bias stability as datasheets give it, the Allan deviation's \
                 minimum (the unit file's B_definition = \"adev_min\", or \"B limits judged on: \
                 the σ minimum\" in the data panel): the runs' measured minimum, {} {} on \
                 average, is judged against it, not the fitted B of the mean column",
                sc.format(j),
                sc.unit(e.unit)
            )),
        ),
        (l, _) => plain(l.map_or(String::new(), |l| sc.format_short(l))),
    });
    cells.push(match e.verdict() {
        Verdict::Pass => (RichText::new("pass").color(PASS), None),
        Verdict::Fail => (RichText::new("FAIL").color(FAIL).strong(), None),
        Verdict::NotResolved if e.limit.is_some() => (
            RichText::new("not resolved").color(Color32::GRAY),
            Some(
                "a run's fit set the term to zero: only an upper bound is known, nothing is judged"
                    .into(),
            ),
        ),
        _ => plain(""),
    });
    cells
}

/// What the ± of a mean is made of, in the row's scale.
fn uncertainty_tip(b: &allan_core::report::MeanUncertainty, sc: &RowScale, runs: usize) -> String {
    let between = b.between.map_or("one run: no scatter".to_owned(), |v| {
        format!("scatter of the {runs} runs s/sqrt(n) {}", sc.format(v))
    });
    format!(
        "68 % interval: k u = {:.2} x {}; within-run (bootstrap) {}, {between}; {} dominates",
        b.coverage_factor,
        sc.format(b.combined),
        sc.format(b.within),
        b.dominant.as_str()
    )
}

/// The cells of a switched-off term that has a limit: marked, the limit, not checked.
fn off_cells(limit: f64, unit: &str, runs: usize) -> Vec<Cell> {
    let sc = RowScale::new(limit, limit, None);
    let mut cells = vec![
        plain(sc.unit(unit)),
        (
            RichText::new("term off: not fitted").weak(),
            Some("Switch the term on in the fit panel to judge it".into()),
        ),
    ];
    cells.extend((0..runs + 2).map(|_| plain("")));
    cells.push(plain(sc.format_short(limit)));
    cells.push((RichText::new("not checked").color(Color32::GRAY), None));
    cells
}
