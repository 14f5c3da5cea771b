//! `report(unit_file, ...)` and `figure(unit_file, ...)`: a unit's report and its curves
//! figure, made by `allan_report::unit_report` as `allan-studio report` makes them.

use allan_core::report::ReportOptions;
use allan_core::unit::read_unit;
use allan_core::{AnalysisOptions, FitOptions, TauGrid, TermSet};
use allan_report::figure::FigureOptions;
use allan_report::unit_report::{Layout, ReportFormat, UnitReportOptions, unit_report};
use clap::ValueEnum;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyString};

use crate::args::path_of;
use crate::errors::{data_error, parse, value_error};

/// A value of a closed list (`format`, `layout`), case-insensitive, or a `ValueError`
/// listing what it accepts.
fn choice<T: ValueEnum>(what: &str, text: &str) -> PyResult<T> {
    T::from_str(text, true).map_err(|_| {
        let known: Vec<String> = T::value_variants()
            .iter()
            .filter_map(|v| v.to_possible_value().map(|p| p.get_name().to_owned()))
            .collect();
        value_error(format!("{what}={text:?}: one of {}", known.join(", ")))
    })
}

/// The analysis and fits of a report (the CLI's defaults).
fn report_options(
    terms: &str,
    max_error: f64,
    taus: &str,
    bootstrap: usize,
    include_band_limited: bool,
) -> PyResult<ReportOptions> {
    if !(max_error.is_finite() && max_error > 0.0) {
        return Err(value_error(format!(
            "max_error={max_error}: a positive number (0.1 is eq. (1)'s bound)"
        )));
    }
    Ok(ReportOptions {
        analysis: AnalysisOptions {
            grid: parse::<TauGrid>("taus", taus)?,
            ..Default::default()
        },
        fit: FitOptions {
            terms: parse::<TermSet>("terms", terms)?,
            max_error,
            skip_band_limited: !include_band_limited,
            ..Default::default()
        },
        bootstrap,
        ..Default::default()
    })
}

/// Reads the unit and makes its report with `o`, the GIL released.
fn made(py: Python<'_>, unit_file: &Bound<'_, PyAny>, o: &UnitReportOptions) -> PyResult<Vec<u8>> {
    let path = path_of(unit_file)?;
    let unit = py.detach(|| read_unit(&path)).map_err(|e| data_error(&e))?;
    py.detach(|| unit_report(&unit, o))
        .map_err(|e| data_error(&e))
}

/// The report of a unit file (TOML), as `allan-studio report` writes it with the same
/// options: each characteristic per channel averaged over the runs, MPO beside LS, against
/// the datasheet limits, with what produced it (files and their SHA-256, settings, steps).
///
/// format: 'md', 'csv', 'json' or 'html' (one self-contained file with its figures); a
/// str. layout: 'paper' (rows = characteristics) or 'long' (one row per channel, run,
/// method and characteristic). terms: letters of QNBKR; max_error: the bound of the points
/// the fits use (eq. (1)); taus: the tau grid ('octave', 'decade', '7/decade', ...);
/// bootstrap: refits per fit for the coefficients' uncertainty (0: none). Raises
/// ValueError for options, DataError for files.
#[pyfunction]
#[pyo3(signature = (unit_file, format="md", *, layout="paper", terms="QNBKR", max_error=0.1, taus="octave", bootstrap=40, include_band_limited=false, decimal_comma=false))]
#[allow(clippy::too_many_arguments, clippy::fn_params_excessive_bools)] // Python keywords
pub fn report(
    py: Python<'_>,
    unit_file: &Bound<'_, PyAny>,
    format: &str,
    layout: &str,
    terms: &str,
    max_error: f64,
    taus: &str,
    bootstrap: usize,
    include_band_limited: bool,
    decimal_comma: bool,
) -> PyResult<String> {
    let format: ReportFormat = choice("format", format)?;
    if matches!(format, ReportFormat::Svg | ReportFormat::Png) {
        return Err(value_error(
            "format: 'md', 'csv', 'json' or 'html' (figure() writes SVG and PNG)",
        ));
    }
    let o = UnitReportOptions {
        report: report_options(terms, max_error, taus, bootstrap, include_band_limited)?,
        layout: choice::<Layout>("layout", layout)?,
        format,
        decimal_comma,
        ..Default::default()
    };
    let bytes = made(py, unit_file, &o)?;
    String::from_utf8(bytes).map_err(value_error)
}

/// The curves figure of a unit file (TOML), as `allan-studio report --format svg|png`
/// draws it: one log-log panel per channel with every run's variance, its intervals, the
/// MPO fit and its terms, residuals below, and a caption naming the files.
///
/// format: 'svg' (a str) or 'png' (bytes at dpi pixels per inch). channels: names of the
/// channels to draw (None: every channel). width_mm, height_mm: the figure's size;
/// residuals: the residual panels. terms, max_error, taus, bootstrap: as report() (the
/// bootstrap is named in the SVG's metadata, as the CLI's). Raises ValueError
/// for options, DataError for files.
#[pyfunction]
#[pyo3(signature = (unit_file, format="svg", *, channels=None, width_mm=None, height_mm=None, dpi=None, residuals=true, terms="QNBKR", max_error=0.1, taus="octave", bootstrap=40))]
#[allow(clippy::too_many_arguments)] // Python keywords
pub fn figure<'py>(
    py: Python<'py>,
    unit_file: &Bound<'py, PyAny>,
    format: &str,
    channels: Option<Vec<String>>,
    width_mm: Option<f64>,
    height_mm: Option<f64>,
    dpi: Option<f64>,
    residuals: bool,
    terms: &str,
    max_error: f64,
    taus: &str,
    bootstrap: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let format: ReportFormat = choice("format", format)?;
    if !matches!(format, ReportFormat::Svg | ReportFormat::Png) {
        return Err(value_error(
            "format: 'svg' or 'png' (report() writes tables)",
        ));
    }
    let defaults = FigureOptions::default();
    let figure = FigureOptions {
        width_mm: width_mm.unwrap_or(defaults.width_mm),
        height_mm: height_mm.unwrap_or(defaults.height_mm),
        dpi: dpi.unwrap_or(defaults.dpi),
        residuals,
    };
    for (name, v) in [
        ("width_mm", figure.width_mm),
        ("height_mm", figure.height_mm),
        ("dpi", figure.dpi),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(value_error(format!("{name}={v}: a positive number")));
        }
    }
    let o = UnitReportOptions {
        report: report_options(terms, max_error, taus, bootstrap, false)?,
        format,
        channels: channels.unwrap_or_default(),
        figure,
        ..Default::default()
    };
    let bytes = made(py, unit_file, &o)?;
    Ok(if format == ReportFormat::Png {
        PyBytes::new(py, &bytes).into_any()
    } else {
        PyString::new(py, &String::from_utf8(bytes).map_err(value_error)?).into_any()
    })
}
