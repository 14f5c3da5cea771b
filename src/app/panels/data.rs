//! The data panel: unit → channel → run with visibility checkboxes; a run's name chooses
//! the curve the term lines, tangents and raw view belong to; each unit's sample interval
//! and where it came from; loads with their progress.

use allan_core::load::bag::is_bag;

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::model::jobs::JobKind;
use crate::app::model::keys::CurveId;
use crate::app::model::opening::names;
use crate::app::model::source::Source;
use crate::app::plot::colors::curve_color;
use crate::app::widgets::{elided, format_value};

#[derive(Default)]
pub struct DataPanel {
    /// Only channels whose name contains this (any case) are listed.
    filter: String,
    /// A followed unit's state and targets.
    follow: crate::app::panels::follow::FollowStrip,
}

impl DataPanel {
    pub fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Vec<Command> {
        let mut out = Vec::new();
        if model.sources.is_empty() {
            ui.label("Nothing open: File > Open (Ctrl+O), or drop files here.");
        } else {
            ui.horizontal(|ui| {
                let l = ui.label("filter");
                ui.add(
                    egui::TextEdit::singleline(&mut self.filter)
                        .hint_text("channel name")
                        .desired_width(140.0),
                )
                .labelled_by(l.id)
                .on_hover_text("List only the channels whose name contains this");
            });
            out.extend(bias_judge_ui(ui, model));
        }
        let wanted = self.filter.trim().to_lowercase();
        for (si, s) in model.sources.iter().enumerate() {
            let header = s.name().to_owned();
            collapsing(ui, header, ("source", s.id), true, |ui| {
                let all = |on| {
                    let mut v = Vec::new();
                    for channel in 0..s.channels() {
                        for run in 0..s.runs() {
                            v.push((
                                CurveId {
                                    source: s.id,
                                    channel,
                                    run,
                                },
                                on,
                            ));
                        }
                    }
                    Command::SetVisible(v)
                };
                ui.horizontal(|ui| {
                        if ui
                            .small_button("show all")
                            .on_hover_text("Show every run of every channel")
                            .clicked()
                        {
                            out.push(all(true));
                        }
                        if ui
                            .small_button("hide all")
                            .on_hover_text("Hide every curve of this unit")
                            .clicked()
                        {
                            out.push(all(false));
                        }
                        if s.import.is_some()
                            && ui
                                .small_button("edit import")
                                .on_hover_text("Change how the files are read (interval, kinds, units, scales, limits) and analyse them again")
                                .clicked()
                        {
                            out.push(Command::EditImport(s.id));
                        }
                        if ui
                            .small_button("close")
                            .on_hover_text("Close this unit")
                            .clicked()
                        {
                            out.push(Command::Close(s.id));
                        }
                    });
                if let Some(dt) = interval_text(s) {
                    ui.add(egui::Label::new(egui::RichText::new(dt).weak()).wrap())
                        .on_hover_text("The sample interval of the runs and where it came from");
                }
                self.follow.ui(ui, model, s, &mut out);
                for (c, spec) in s.unit.spec.channels.iter().enumerate() {
                    if !spec.name.to_lowercase().contains(&wanted) {
                        continue;
                    }
                    let kind = spec.sensor.name();
                    let shown = s.visible[c].iter().filter(|v| **v).count();
                    let label =
                        format!("{} ({kind}, {}) {shown}/{}", spec.name, spec.unit, s.runs());
                    collapsing(ui, label, ("channel", s.id, c), si == 0 && c == 0, |ui| {
                        for r in 0..s.runs() {
                            let id = CurveId {
                                source: s.id,
                                channel: c,
                                run: r,
                            };
                            run_row(ui, model, s, (si, id), &mut out);
                        }
                    });
                }
            });
        }
        for (id, j) in model.jobs.iter() {
            if let JobKind::Open { paths, .. } = &j.kind {
                ui.separator();
                ui.horizontal(|ui| {
                    if ui
                        .small_button("cancel")
                        .on_hover_text("Stop reading and analysing these files")
                        .clicked()
                    {
                        out.push(Command::CancelJob(id));
                    }
                    elided(ui, names(paths));
                });
                ui.add(
                    egui::ProgressBar::new(j.fraction)
                        .show_percentage()
                        .text(j.stage.clone()),
                );
            }
        }
        out
    }
}

/// A collapsing section whose header is cut to the panel's width (egui's own header
/// never wraps nor cuts, so a long unit name would widen the panel).
fn collapsing(
    ui: &mut egui::Ui,
    header: String,
    id: impl std::hash::Hash + std::fmt::Debug,
    default_open: bool,
    body: impl FnOnce(&mut egui::Ui),
) {
    let id = ui.make_persistent_id(id);
    egui::collapsing_header::CollapsingState::load_with_default_open(ui.ctx(), id, default_open)
        .show_header(ui, |ui| {
            elided(ui, header);
        })
        .body(body);
}

/// The runs' sample interval and where it came from: the time column, typed in the import
/// dialog, the default of Settings (confirmed there), the unit file, a bag's stamps.
fn interval_text(s: &Source) -> Option<String> {
    let origin = match (&s.import, s.unit.spec.dt_s) {
        (Some(i), _) => i.interval.origin(),
        (None, Some(_)) => "given in the unit file",
        (None, None) if s.opened.iter().all(|p| is_bag(p)) => "from the message stamps",
        (None, None) => "from the time column",
    };
    let dt = |dt_s: f64| format!("{} s ({} Hz)", format_value(dt_s), format_value(1.0 / dt_s));
    let runs: Vec<f64> = s.unit.runs.iter().map(|r| r.dt_s).collect();
    let shown = match (runs.first(), s.unit.spec.dt_s) {
        (None, None) => return None,
        (None, Some(d)) => dt(d),
        (Some(first), _) if runs.iter().all(|d| d == first) => dt(*first),
        _ => runs
            .iter()
            .enumerate()
            .map(|(r, d)| format!("{}: {}", s.run_name(r), dt(*d)))
            .collect::<Vec<_>>()
            .join(", "),
    };
    Some(format!("dt {shown}, {origin}"))
}

/// One run of a channel: its colour, visibility box, name (chooses it) and fit state.
fn run_row(
    ui: &mut egui::Ui,
    model: &Model,
    s: &Source,
    (index, id): (usize, CurveId),
    out: &mut Vec<Command>,
) {
    let (c, r) = (id.channel, id.run);
    ui.horizontal(|ui| {
        let mut on = s.visible[c][r];
        let (rect, _) = ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
        ui.painter()
            .rect_filled(rect, 2.0, curve_color(index, c, r));
        if ui
            .checkbox(&mut on, "")
            .on_hover_text("Show this curve")
            .changed()
        {
            out.push(Command::SetVisible(vec![(id, on)]));
        }
        let name = &s.unit.spec.channels[c].name;
        let tip = match s.curve(r, c) {
            Some(curve) => format!(
                "Term lines, tangents and the raw view for {name} of this run ({} taus)",
                curve.points.len()
            ),
            None => format!("{name} of this run: still being analysed"),
        };
        let name = egui::Button::selectable(model.selected == Some(id), s.run_name(r)).truncate();
        if ui.add(name).on_hover_text(tip).clicked() {
            out.push(Command::Select(id));
            if !on {
                out.push(Command::SetVisible(vec![(id, true)]));
            }
        }
        if s.curve(r, c).is_none() {
            ui.label(egui::RichText::new("analysing…").weak());
        } else if let Some(Err(e)) = s.fits.get(&(r, c)) {
            ui.colored_label(ui.visuals().warn_fg_color, "fit failed")
                .on_hover_text(e);
        }
    });
}

/// What the tables judge B limits against: datasheets often give the Allan deviation's
/// minimum as "bias stability", IEEE 952's B is the flicker coefficient.
fn bias_judge_ui(ui: &mut egui::Ui, model: &Model) -> Option<Command> {
    use crate::app::model::settings::BiasJudge;
    let now = model.settings.bias_judge;
    let mut new = now;
    ui.horizontal(|ui| {
        let l = ui.label("B limits judged on");
        egui::ComboBox::from_id_salt("bias-judge")
            .selected_text(new.label())
            .show_ui(ui, |ui| {
                for j in <BiasJudge as strum::IntoEnumIterator>::iter() {
                    ui.selectable_value(&mut new, j, j.label());
                }
            })
            .response
            .labelled_by(l.id)
            .on_hover_text(
                "What a bias-instability limit is compared with: the fitted flicker \
                 coefficient B (IEEE 952), or the Allan deviation's minimum (what \
                 datasheets often call in-run bias stability); \"as the unit says\": its \
                 B_definition, else the coefficient",
            );
    });
    (new != now).then_some(Command::SetBiasJudge(new))
}
