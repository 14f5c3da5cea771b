//! The spectrum view: the Welch PSD of the chosen channel's rate on log-log axes, in the
//! unit the curves are drawn in, with the white level read over the band where the fitted
//! N leads the other terms tenfold, the fit's own 2 N^2 beside it, and the level as noise
//! densities in datasheet units.

use allan_core::spectrum::{Psd, WhiteReading, read_white};
use allan_core::units::{RateUnit, SensorKind};
use allan_core::{Coefficients, Term};
use egui_plot::{Corner, HoverPosition, Legend, Line, LineStyle, Plot, PlotPoints};

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::plot::axes::log_log;
use crate::app::plot::colors::term_color;
use allan_report::figure::number;

#[derive(Default)]
pub struct SpectrumView;

/// What the view shows of one channel: the spectrum and the reading, in `shown` units.
pub struct Shown<'a> {
    pub psd: &'a Psd,
    /// PSD in the channel's unit times this is PSD in the shown unit.
    pub k2: f64,
    pub shown: RateUnit,
    pub reading: Option<WhiteReading>,
    /// The fit's N in the channel's unit / sqrt(Hz).
    pub fit_n: Option<f64>,
}

/// The selected channel's spectrum as shown, or why there is none.
pub struct Selected<'a> {
    pub view: Shown<'a>,
    /// Channel, run and the Welch settings, one line.
    pub title: String,
    pub coefficients: Option<Coefficients>,
    pub method: &'static str,
}

fn selected(model: &Model) -> Result<Selected<'_>, String> {
    let (id, s, ch) = super::chosen(model)?;
    let psd = match ch.spectrum() {
        None => return Err("Computing the spectrum (after the fits and the table)…".into()),
        Some(Err(e)) => return Err(format!("No spectrum: {e}")),
        Some(Ok(p)) => p,
    };
    let spec = &s.unit.spec.channels[id.channel];
    let shown = model.settings.plot.unit(spec.unit.sensor);
    let k = spec.unit.to_base / shown.to_base;
    let method = model.settings.fit.method;
    let coefficients = s.fit(id.run, id.channel, method).map(|f| f.coefficients);
    // The spectrum is of the run as read, at its own interval (an averaged curve has
    // another).
    let dt = s.unit.runs.get(id.run).map_or(ch.curve.dt_s, |r| r.dt_s);
    let as_read = if ch
        .curve
        .preprocess
        .as_ref()
        .is_some_and(|l| l.changes_samples())
    {
        " as read (not preprocessed)"
    } else {
        ""
    };
    let title = format!(
        "{} {} {} — Welch PSD of the rate{as_read}, one-sided: {} segments of {} samples (Hann, half overlap), resolution {} Hz",
        s.name(),
        spec.name,
        s.run_name(id.run),
        psd.segments,
        psd.segment_len,
        number(psd.freq_hz[1]),
    );
    Ok(Selected {
        view: Shown {
            psd,
            k2: k * k,
            shown,
            reading: coefficients.and_then(|c| read_white(psd, &c, dt)),
            fit_n: coefficients.and_then(|c| c.get(Term::N)),
        },
        title,
        coefficients,
        method: method.label(),
    })
}

impl SpectrumView {
    #[allow(
        clippy::unused_self,
        clippy::needless_pass_by_ref_mut,
        reason = "one signature for every panel, stateless or not"
    )]
    pub fn ui(&mut self, ui: &mut egui::Ui, model: &Model) -> Vec<Command> {
        match selected(model) {
            Err(why) => {
                ui.label(why);
            }
            Ok(sel) => {
                ui.label(&sel.title);
                for line in reading_lines(&sel.view, sel.coefficients.as_ref(), sel.method) {
                    ui.label(line);
                }
                plot(ui, &sel.view);
            }
        }
        Vec::new()
    }
}

/// The selected channel's spectrum as CSV, the reading in its `#` lines.
pub fn export_text(model: &Model) -> Result<String, String> {
    let sel = selected(model).map_err(|why| format!("Export spectrum: {why}"))?;
    let mut notes = vec![sel.title.clone()];
    notes.extend(reading_lines(
        &sel.view,
        sel.coefficients.as_ref(),
        sel.method,
    ));
    let psd: Vec<f64> = sel.view.psd.psd.iter().map(|s| s * sel.view.k2).collect();
    Ok(allan_report::spectrum::spectrum_csv(
        &sel.view.psd.freq_hz,
        &psd,
        &sel.view.shown.label,
        &notes,
    ))
}

/// The reading in words: the band, the level, N and the datasheet densities, and the fit.
pub fn reading_lines(view: &Shown<'_>, fit: Option<&Coefficients>, method: &str) -> Vec<String> {
    let u = &view.shown.label;
    let k = view.k2.sqrt();
    let Some(r) = view.reading else {
        return vec![match fit {
            None => "No fit yet: the white band is read where the fitted N leads.".to_owned(),
            Some(_) => format!(
                "No band where the {method} fit's white noise N leads the other terms tenfold: no level read."
            ),
        }];
    };
    let level = r.level * view.k2;
    let n = r.n() * k;
    let mut lines = vec![format!(
        "White level over {}–{} Hz ({} bins: where the {method} fit's N leads the other terms tenfold and the PSD is flat, 10 log bins a decade, less the fit's other terms): S = {} ({u})²/Hz ± {:.1} % (statistical)",
        number(r.lo_hz),
        number(r.hi_hz),
        r.bins,
        number(level),
        100.0 * r.rel_error,
    )];
    lines.push(format!(
        "N = √(S/2) = {} {u}/√Hz (the Allan white-noise coefficient, Kalibr's noise density){}",
        number(n),
        view.fit_n.map_or(String::new(), |f| format!(
            "; the {method} fit's N = {} {u}/√Hz",
            number(f * k)
        )),
    ));
    lines.push(datasheet_line(
        view.shown.sensor,
        r.n() * k * view.shown.to_base,
    ));
    lines
}

/// The density in datasheet units from `n_base`, N in the sensor's base unit (deg/s or
/// m/s^2) per sqrt(Hz); the one-sided density sqrt(S) = sqrt(2) N beside it.
fn datasheet_line(sensor: SensorKind, n_base: f64) -> String {
    let root2 = std::f64::consts::SQRT_2;
    match sensor {
        SensorKind::Gyro => format!(
            "Datasheet units: N = {} deg/s/√Hz = {} deg/h/√Hz (ARW {} deg/√h); one-sided density √S = {} deg/s/√Hz",
            number(n_base),
            number(n_base * 3600.0),
            number(n_base * 60.0),
            number(n_base * root2),
        ),
        SensorKind::Accelerometer => format!(
            "Datasheet units: N = {} µg/√Hz = {} m/s²/√Hz (VRW {} m/s/√h); one-sided density √S = {} µg/√Hz",
            number(n_base / 9.806_65e-6),
            number(n_base),
            number(n_base * 60.0),
            number(n_base * root2 / 9.806_65e-6),
        ),
    }
}

fn plot(ui: &mut egui::Ui, view: &Shown<'_>) {
    let neutral = term_color(ui.visuals());
    let unit = view.shown.label.clone();
    let points: Vec<[f64; 2]> = view
        .psd
        .freq_hz
        .iter()
        .zip(&view.psd.psd)
        .filter(|(f, s)| **f > 0.0 && **s > 0.0)
        .map(|(f, s)| [f.log10(), (s * view.k2).log10()])
        .collect();
    // At least two decades of S, so that two decade labels show on a flat spectrum.
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p[1]), b.max(p[1]))
        });
    let mid = 0.5 * (lo + hi);
    let half = (0.5 * (hi - lo) + 0.2).max(1.0);
    let strong = ui.visuals().strong_text_color();
    let y_label = format!("S ({})²/Hz", view.shown.label);
    log_log(Plot::new("spectrum"), "f (Hz)", y_label)
        .include_y(mid - half)
        .include_y(mid + half)
        .legend(Legend::default().position(Corner::LeftBottom))
        .label_formatter(move |pos| {
            let p = match pos {
                HoverPosition::NearDataPoint { position, .. } => position,
                HoverPosition::Elsewhere { position } => position,
            };
            Some(format!(
                "f = {} Hz\nS = {} ({unit})²/Hz",
                number(10f64.powf(p.x)),
                number(10f64.powf(p.y))
            ))
        })
        .show(ui, |pui| {
            crate::app::plot::axes::zoom_on_wheel(pui);
            pui.line(Line::new("PSD", PlotPoints::from(points)).width(1.0));
            if let Some(r) = view.reading {
                let y = (r.level * view.k2).log10();
                pui.line(
                    Line::new(
                        "white level",
                        PlotPoints::from(vec![[r.lo_hz.log10(), y], [r.hi_hz.log10(), y]]),
                    )
                    .color(strong)
                    .width(3.0),
                );
            }
            if let (Some(n), Some(first), Some(last)) =
                (view.fit_n, view.psd.freq_hz.get(1), view.psd.freq_hz.last())
            {
                let y = (2.0 * n * n * view.k2).log10();
                pui.line(
                    Line::new(
                        "fit: 2 N²",
                        PlotPoints::from(vec![[first.log10(), y], [last.log10(), y]]),
                    )
                    .color(neutral.gamma_multiply(0.6))
                    .style(LineStyle::dashed_loose()),
                );
            }
        });
}
