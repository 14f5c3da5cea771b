//! The fit and analysis controls: method, noise terms, the eq. (1) bound, the tau range,
//! what the plots show; the estimator and tau grid (these re-analyse the open units).
//! Every change goes out as a command; nothing here changes the model.

use allan_core::Family;
use allan_core::{Estimator, Term};

use crate::app::model::Model;
use crate::app::model::command::{Command, UICommand};
use crate::app::model::settings::{GridDensity, Rate};
use crate::app::widgets::NumberField;
use allan_core::fit::FitOptions;
use allan_core::units::SensorKind;
use allan_report::figure::Plotted;

#[derive(Default)]
pub struct FitPanel;

impl FitPanel {
    #[allow(
        clippy::unused_self,
        clippy::needless_pass_by_ref_mut,
        reason = "one signature for every panel, stateless or not"
    )]
    pub fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Vec<Command> {
        let mut out = Vec::new();
        let f = model.settings.fit;
        method_ui(ui, f, &mut out);
        terms_ui(ui, f, &mut out);
        bound_ui(ui, model, f, &mut out);
        tau_range_ui(ui, model, f, &mut out);
        band_limited_ui(ui, f, &mut out);
        ui.separator();
        plot_ui(ui, model, &mut out);
        ui.separator();
        analysis_ui(ui, model, &mut out);
        out
    }
}

/// The method drawn and judged: one button a method.
fn method_ui(ui: &mut egui::Ui, f: FitOptions, out: &mut Vec<Command>) {
    ui.label("Method (drawn, and judged against the limits)");
    ui.horizontal(|ui| {
        for c in [
            UICommand::MethodMpo,
            UICommand::MethodLs,
            UICommand::MethodWls,
        ] {
            let m = c.method().expect("a method command");
            if ui
                .selectable_label(f.method == m, c.label())
                .on_hover_text(c.tooltip_with_shortcut(ui.ctx()))
                .clicked()
            {
                out.push(Command::SetMethod(m));
            }
        }
    });
}

/// The noise terms fitted: a check box a term.
fn terms_ui(ui: &mut egui::Ui, f: FitOptions, out: &mut Vec<Command>) {
    ui.label("Noise terms fitted");
    ui.horizontal(|ui| {
        for t in Term::ALL {
            let mut on = f.terms.contains(t);
            let tip = format!(
                "{} {}: slope {:+} of σ² on log-log axes. Unchecked: not fitted (its table row stays, marked).",
                t.letter(),
                t.name(),
                t.exponent()
            );
            if ui.checkbox(&mut on, t.letter().to_string()).on_hover_text(tip).changed() {
                let terms = if on { f.terms.with(t) } else { f.terms.without(t) };
                out.push(Command::SetFit(FitOptions { terms, ..f }));
            }
        }
    });
}

/// The bound on a point's relative error (eq. (1) for the Allan family, the EDF's for
/// the others) above which it is left out of the fit.
fn bound_ui(ui: &mut egui::Ui, model: &Model, f: FitOptions, out: &mut Vec<Command>) {
    let allan = model.settings.analysis.estimator.family() == Family::Allan;
    let (label, tip) = if allan {
        (
            "eq. (1) bound",
            "Points whose relative error 1/sqrt(2(L/m − 1)) (eq. (1), L samples, m per average) exceeds this bound are left out of the fit (drawn hollow) and of the tangents. Enter or leaving the field applies it.",
        )
    } else {
        (
            "EDF bound",
            "Points whose relative error 1/sqrt(2 EDF) (eq. (1) generalised: the point's equivalent degrees of freedom for its noise type) exceeds this bound are left out of the fit (drawn hollow) and of the tangents. Enter or leaving the field applies it.",
        )
    };
    let bound = NumberField::new(label, f.max_error, 0.001..=10.0)
        .display_factor(100.0)
        .unit("%")
        .tooltip(tip)
        .width(50.0);
    if let Some(v) = bound.show(ui) {
        out.push(Command::SetFit(FitOptions { max_error: v, ..f }));
    }
}

/// Whether the fit is limited to a τ range, and the range's ends when it is.
fn tau_range_ui(ui: &mut egui::Ui, model: &Model, f: FitOptions, out: &mut Vec<Command>) {
    let mut limited = f.tau_range.is_some();
    if ui
        .checkbox(&mut limited, "limit the τ range")
        .on_hover_text("Fit only the points with tau in this range; or drag across the curves plot with the right mouse button.")
        .changed()
    {
        // Starts from the curves' own extent: ticking it leaves out no point.
        let tau_range = limited.then(|| crate::app::model::source::tau_extent(&model.sources).unwrap_or((1e-2, 1e4)));
        out.push(Command::SetFit(FitOptions { tau_range, ..f }));
    }
    if let Some((lo, hi)) = f.tau_range {
        let from = NumberField::new("τ from", lo, 1e-9..=hi)
            .unit("s")
            .tooltip("Smallest tau of the points fitted (Enter applies)")
            .width(60.0);
        if let Some(v) = from.show(ui) {
            out.push(Command::SetFit(FitOptions {
                tau_range: Some((v, hi)),
                ..f
            }));
        }
        let to = NumberField::new("τ to", hi, lo..=1e12)
            .unit("s")
            .tooltip("Largest tau of the points fitted (Enter applies)")
            .width(60.0);
        if let Some(v) = to.show(ui) {
            out.push(Command::SetFit(FitOptions {
                tau_range: Some((lo, v)),
                ..f
            }));
        }
    }
}

/// Whether the band-limited short-τ points are left out of the fit.
fn band_limited_ui(ui: &mut egui::Ui, f: FitOptions, out: &mut Vec<Command>) {
    let mut skip = f.skip_band_limited;
    if ui
        .checkbox(&mut skip, "leave out band-limited points")
        .on_hover_text("Leave out of the fit the short-tau points that a sensor's low-pass filter pulls below the fitted curve (each below it by more than its standard error, from the shortest tau on). Tangents never use them.")
        .changed()
    {
        out.push(Command::SetFit(FitOptions {
            skip_band_limited: skip,
            ..f
        }));
    }
}

/// What the plots show: σ² or σ, the gyro and accelerometer units, intervals, terms and
/// tangents.
fn plot_ui(ui: &mut egui::Ui, model: &Model, out: &mut Vec<Command>) {
    let mut p = model.settings.plot.clone();
    ui.horizontal(|ui| {
        ui.label("plot");
        ui.selectable_value(&mut p.quantity, Plotted::Variance, "σ²")
            .on_hover_text("Allan variance; slopes −2 .. +2");
        ui.selectable_value(&mut p.quantity, Plotted::Deviation, "σ")
            .on_hover_text("Allan deviation; slopes −1 .. +1");
    });
    ui.horizontal(|ui| {
        ui.label("in");
        unit_combo(
            ui,
            "gyro-unit",
            &mut p.gyro_unit,
            SensorKind::Gyro,
            "Rate unit of the gyro curves",
        );
        unit_combo(
            ui,
            "accel-unit",
            &mut p.accel_unit,
            SensorKind::Accelerometer,
            "Rate unit of the accelerometer curves",
        );
    });
    ui.horizontal(|ui| {
        ui.checkbox(&mut p.show_intervals, "intervals").on_hover_text("Confidence interval of each point (68 %)");
        ui.checkbox(&mut p.show_terms, "terms").on_hover_text("Each fitted term's own line for the chosen curve, labelled with its slope");
        ui.checkbox(&mut p.show_tangents, "tangents").on_hover_text("Lines of the characteristic slopes touching the chosen curve from below (points within the eq. (1) bound), with the coefficient read off (IEEE 952): an upper bound of each term");
    });
    if p != model.settings.plot {
        out.push(Command::SetPlot(p));
    }
}

/// The estimator and the τ grid (a change re-analyses the open units).
fn analysis_ui(ui: &mut egui::Ui, model: &Model, out: &mut Vec<Command>) {
    let mut a = model.settings.analysis;
    ui.horizontal(|ui| {
        ui.label("estimator");
        egui::ComboBox::from_id_salt("estimator")
            .selected_text(estimator_label(a.estimator))
            .height(400.0)
            .show_ui(ui, |ui| {
                for e in Estimator::ALL {
                    ui.selectable_value(&mut a.estimator, e, estimator_label(e));
                }
            })
            .response
            .on_hover_text("The variance computed (re-analyses the open units)");
    });
    ui.horizontal(|ui| {
        ui.label("τ grid");
        egui::ComboBox::from_id_salt("grid")
            .selected_text(a.grid.label())
            .show_ui(ui, |ui| {
                for g in [
                    GridDensity::Octave,
                    GridDensity::Decade,
                    GridDensity::PerDecade(5),
                    GridDensity::PerDecade(10),
                    GridDensity::PerDecade(20),
                ] {
                    ui.selectable_value(&mut a.grid, g, g.label());
                }
            })
            .response
            .on_hover_text("Averaging factors m of the curve (re-analyses the open units)");
    });
    if a != model.settings.analysis {
        out.push(Command::SetAnalysis(a));
    }
}

fn unit_combo(ui: &mut egui::Ui, id: &str, value: &mut Rate, sensor: SensorKind, tip: &str) {
    egui::ComboBox::from_id_salt(id)
        .width(70.0)
        .selected_text(value.label())
        .show_ui(ui, |ui| {
            for r in Rate::of(sensor) {
                ui.selectable_value(value, r, r.label());
            }
        })
        .response
        .on_hover_text(tip);
}

pub fn estimator_label(e: Estimator) -> &'static str {
    match e {
        Estimator::Overlapping => "overlapping Allan (OAVAR)",
        Estimator::NonOverlapping => "Allan (AVAR)",
        Estimator::Modified => "modified Allan (MVAR)",
        Estimator::OverlappingHadamard => "overlapping Hadamard (OHVAR)",
        Estimator::Hadamard => "Hadamard (HVAR)",
        Estimator::Total => "total (TOTVAR)",
        Estimator::ModifiedTotal => "modified total (MTOT)",
        Estimator::HadamardTotal => "Hadamard total (HTOT)",
        Estimator::Theo1 => "Theo1 (tau = 0.75 m dt)",
        Estimator::TheoBr => "TheoBR (bias-removed Theo1)",
        Estimator::TheoH => "TheoH (OAVAR, then TheoBR)",
    }
}
