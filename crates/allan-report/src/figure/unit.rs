//! The figures of a unit's report: per channel its runs overlaid, with the fit of one
//! method, the first run's term lines and tangents, and the residuals of both methods.

use std::borrow::Borrow;
use std::path::Path;

use allan_core::AllanVariance;
use allan_core::report::Report;

use super::colors::curve_rgb;
use super::input::{CurveInput, PanelStyle, Plotted};
use super::page::FigurePanel;
use super::plot::Panel;

/// A run's short name: its file name without the data extensions.
pub fn run_label(path: &Path, run: usize) -> String {
    let mut name = path.file_name().map_or_else(
        || format!("run {}", run + 1),
        |s| s.to_string_lossy().into_owned(),
    );
    for ext in [".gz", ".csv", ".txt", ".dat"] {
        if name.len() > ext.len() && name.to_ascii_lowercase().ends_with(ext) {
            name.truncate(name.len() - ext.len());
        }
    }
    name
}

/// The panel of channel `channel` of `report` (curves `curves[run][channel]`), fitted by
/// the report's method `method` (an index into `report.methods`).
pub fn channel_panel<C: Borrow<AllanVariance>>(
    report: &Report,
    curves: &[Vec<C>],
    channel: usize,
    method: usize,
    quantity: Plotted,
    max_error: f64,
) -> FigurePanel {
    let spec = &report.unit.channels[channel];
    let other = (method + 1) % report.methods.len().max(1);
    let inputs: Vec<CurveInput<'_>> = curves
        .iter()
        .enumerate()
        .map(|(run, c)| {
            let fits = &report.fits[run][channel];
            CurveInput {
                name: run_label(&report.unit.runs[run], run),
                rgb: curve_rgb(0, channel, run),
                curve: c[channel].borrow(),
                fits: [method, other].map(|m| fits.get(m).map(|f| &f.fit)),
                unit: &spec.unit,
                k2: 1.0,
            }
        })
        .collect();
    let style = PanelStyle {
        quantity,
        max_error,
        intervals: true,
        terms: true,
        tangents: true,
        decorated: Some(0),
    };
    let names = [method, other].map(|m| {
        report
            .methods
            .get(m)
            .map_or(String::new(), |m| m.label().to_owned())
    });
    FigurePanel {
        title: format!("{}: {} fit", spec.name, names[0]),
        y_label: quantity.axis_title(&[spec.unit.label.as_str()]),
        panel: Panel::build(&inputs, &style),
        methods: names,
    }
}
