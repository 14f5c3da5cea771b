//! A unit's report as one file, in any of its formats: the paper's tables (rows =
//! characteristics, columns = channels) or the long layout, as Markdown, CSV or JSON; the
//! one-file HTML report; the curves figure as SVG or PNG. The command line's `report`
//! and Python's `report()`/`figure()` both call [`unit_report`].

use allan_core::AllanVariance;
use allan_core::prepare::ReportError;
use allan_core::report::{Report, ReportOptions, analyze_unit_checked, report_from_curves};
use allan_core::unit::UnitSpec;
use serde_json::json;

use crate::figure::{Figure, FigureError, FigureOptions, Plotted, channel_panel, png, svg};
use crate::html::{HtmlOptions, ReadError, RunFile, html_report};
use crate::provenance::Provenance;
use crate::{Style, long, paper};

/// How the tables are laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum Layout {
    /// Rows = characteristics, columns = channels (the paper's tables).
    #[default]
    Paper,
    /// One row per channel x run x method x characteristic (for spreadsheets).
    Long,
}

/// The file a report is written as.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
pub enum ReportFormat {
    /// The tables as Markdown (the default).
    #[default]
    Md,
    /// The tables as CSV (`,`, or `;` with decimal commas), settings as `# ` lines.
    Csv,
    /// The report as one JSON document.
    Json,
    /// One self-contained HTML file: runs, settings, tables, methods, figures (inline SVG).
    Html,
    /// The curves figure (every channel, or those asked for) as SVG.
    Svg,
    /// The curves figure as PNG of the figure options' size and resolution.
    Png,
}

impl ReportFormat {
    /// Whether the report's head compares each run's two halves (stationarity).
    fn compares_halves(self) -> bool {
        matches!(self, Self::Md | Self::Csv | Self::Html)
    }
}

/// Everything a unit's report is made with, besides the unit.
#[derive(Debug, Clone, Default)]
pub struct UnitReportOptions {
    /// Analysis, fits (the bound of the points they use) and bootstrap.
    pub report: ReportOptions,
    /// How the tables are laid out (paper or long).
    pub layout: Layout,
    /// The file written.
    pub format: ReportFormat,
    /// CSV with decimal commas (fields then separated by semicolons).
    pub decimal_comma: bool,
    /// Channels of the SVG/PNG figure, by name (empty: every channel).
    pub channels: Vec<String>,
    /// Size, resolution and residual panel of the SVG/PNG figure and of the HTML report's
    /// figures.
    pub figure: FigureOptions,
}

/// Why a unit's report was not made.
#[derive(Debug, thiserror::Error)]
pub enum UnitReportError {
    /// A run could not be loaded, analysed or fitted.
    #[error(transparent)]
    Analysis(#[from] ReportError),
    /// A run file could not be read to list its size and SHA-256 (the message names it).
    #[error(transparent)]
    Read(#[from] ReadError),
    /// A figure channel asked for by name is not in the unit.
    #[error("no channel {name} in {unit}: it has {known}")]
    NoChannel {
        /// The name asked for.
        name: String,
        /// The unit's name.
        unit: String,
        /// The unit's channel names, comma-separated.
        known: String,
    },
    /// The figure could not be drawn or encoded.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// The JSON could not be written.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
}

/// The report of `unit` in `o.format`: UTF-8 text for every format but PNG. Its
/// provenance names and hashes the runs and the unit file (`unit.path`, when a TOML).
pub fn unit_report(unit: &UnitSpec, o: &UnitReportOptions) -> Result<Vec<u8>, UnitReportError> {
    let options = &o.report;
    let (curves, checks): (Vec<Vec<_>>, Vec<Vec<_>>) =
        analyze_unit_checked(unit, &options.analysis, o.format.compares_halves())?
            .into_iter()
            .map(|row| row.into_iter().unzip())
            .unzip();
    let report = report_from_curves(unit, &curves, options)?;
    let mut provenance = Provenance::of_report(
        &report,
        &curves,
        options.analysis.clone(),
        options.fit,
        options.bootstrap,
        None,
    );
    provenance
        .notes
        .extend(crate::preprocess_text::stationarity_lines(unit, &checks));
    let settings = provenance.lines()?;
    let max_error = options.fit.max_error;
    let csv = Style::Csv {
        decimal_comma: o.decimal_comma,
    };
    let text = match (o.format, o.layout) {
        (ReportFormat::Html, _) => {
            let files = unit
                .runs
                .iter()
                .map(|p| RunFile::read(p))
                .collect::<Result<Vec<_>, _>>()?;
            let html = HtmlOptions {
                quantity: Plotted::Variance,
                max_error,
                figure: o.figure,
            };
            html_report(&report, &curves, &files, &settings, &html)?
        }
        (ReportFormat::Svg | ReportFormat::Png, _) => {
            let mut fig = unit_figure(&report, &curves, &o.channels, max_error)?;
            fig.caption = provenance.caption_with_files()?;
            fig.metadata = settings;
            if o.format == ReportFormat::Png {
                return Ok(png(&fig, &o.figure)?);
            }
            svg(&fig, &o.figure)?
        }
        (ReportFormat::Json, _) => {
            format!("{}\n", serde_json::to_string_pretty(&to_json(&report))?)
        }
        (ReportFormat::Md, Layout::Paper) => paper(&report, Style::Markdown, &settings),
        (ReportFormat::Csv, Layout::Paper) => paper(&report, csv, &settings),
        (ReportFormat::Md, Layout::Long) => long(&report, Style::Markdown, &settings),
        (ReportFormat::Csv, Layout::Long) => long(&report, csv, &settings),
    };
    Ok(text.into_bytes())
}

/// The figure of the channels named in `names` (every channel when empty), MPO fits.
fn unit_figure(
    report: &Report,
    curves: &[Vec<AllanVariance>],
    names: &[String],
    max_error: f64,
) -> Result<Figure, UnitReportError> {
    let channels = &report.unit.channels;
    if let Some(n) = names
        .iter()
        .find(|n| !channels.iter().any(|c| &c.name == *n))
    {
        let known: Vec<&str> = channels.iter().map(|c| c.name.as_str()).collect();
        return Err(UnitReportError::NoChannel {
            name: n.clone(),
            unit: report.unit.name.clone(),
            known: known.join(", "),
        });
    }
    let panels = (0..channels.len())
        .filter(|&c| names.is_empty() || names.contains(&channels[c].name))
        .map(|c| channel_panel(report, curves, c, 0, Plotted::Variance, max_error))
        .collect();
    let runs = report.unit.runs.len();
    Ok(Figure {
        title: format!(
            "{}: {runs} run{}",
            report.unit.name,
            if runs == 1 { "" } else { "s" }
        ),
        panels,
        caption: String::new(),
        metadata: Vec::new(),
    })
}

fn to_json(r: &Report) -> serde_json::Value {
    json!({
        "unit": r.unit.name,
        "runs": r.unit.runs.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "entries": r.entries.iter().map(|e| json!({
            "channel": r.unit.channels[e.channel].name,
            "kind": r.unit.channels[e.channel].sensor.name(),
            "term": e.term.to_string(),
            "method": e.method.as_str(),
            "unit": e.unit,
            "per_run": e.per_run,
            "mean": e.mean,
            // The half-width of the mean's 68 % interval, and what it is made of.
            "uncertainty": e.uncertainty,
            "uncertainty_budget": e.budget.map(|b| json!({
                "within_run": b.within,
                "between_runs": b.between,
                "combined": b.combined,
                "coverage_factor": b.coverage_factor,
                "dominant": b.dominant.as_str(),
            })),
            "spread": e.spread,
            "limit": e.limit,
            "limit_of": e.limit_basis.as_str(),
            "judged": e.judged,
            "pass": e.pass,
            "resolved": e.resolved,
            "estimable": e.estimable,
            "misfit": e.misfit,
            "misses_points": e.misses_points(),
            "verdict": e.verdict().as_str(),
        })).collect::<Vec<_>>(),
    })
}
