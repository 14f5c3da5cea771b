//! `allan-studio report UNIT.toml`: the paper's tables for a unit — each characteristic per
//! channel, averaged over runs, MPO beside LS, against the datasheet limit.

use std::path::PathBuf;

use allan_core::report::{Report, ReportOptions, analyze_unit_checked, report_from_curves};
use allan_core::unit::read_unit;
use allan_core::{AnalysisOptions, FitOptions, TauGrid, TermSet};
use clap::{Args, ValueEnum};
use serde_json::json;

use anyhow::Context;

use crate::export::html::{HtmlOptions, RunFile, html_report};
use crate::export::provenance::Provenance;
use crate::export::{Style, long, paper};
use crate::figure::{Figure, FigureOptions, Quantity, channel_panel, png, svg};
use allan_core::AllanVariance;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Layout {
    /// Rows = characteristics, columns = channels (the paper's tables).
    Paper,
    /// One row per channel x run x method x characteristic (for spreadsheets).
    Long,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReportFormat {
    Md,
    Csv,
    Json,
    /// One self-contained HTML file: runs, settings, tables, methods, figures (inline SVG).
    Html,
    /// The curves figure (every channel, or those of --channel) as SVG.
    Svg,
    /// The curves figure as PNG of --width-mm x --height-mm at --dpi.
    Png,
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The unit description (TOML).
    unit: PathBuf,
    /// Noise terms to fit, letters of QNBKR.
    #[arg(long, default_value = "QNBKR", value_parser = super::args::parse_from_str::<TermSet>)]
    terms: TermSet,
    /// Relative-error bound of the points the fits use: eq. (1) for the Allan family, 1/sqrt(2 EDF) for the total and Theo estimators.
    #[arg(long, default_value_t = 0.1)]
    max_error: f64,
    /// Fit the band-limited points too (the short-tau points a sensor's filter pulls below
    /// the fit; left out by default).
    #[arg(long)]
    include_band_limited: bool,
    /// Tau grid of the analysis.
    #[arg(long, default_value = "octave", value_parser = super::args::parse_from_str::<TauGrid>)]
    taus: TauGrid,
    #[arg(long, value_enum, default_value_t = Layout::Paper)]
    layout: Layout,
    #[arg(long, value_enum, default_value_t = ReportFormat::Md)]
    format: ReportFormat,
    /// Bootstrap refits per fit for the coefficient uncertainty (0: none).
    #[arg(long, default_value_t = 40)]
    bootstrap: usize,
    /// CSV with decimal commas (fields are then separated by semicolons).
    #[arg(long)]
    decimal_comma: bool,
    /// Channels of the SVG/PNG figure (by name; repeatable; default: every channel).
    #[arg(long)]
    channel: Vec<String>,
    /// Figure width (mm).
    #[arg(long, default_value_t = FigureOptions::default().width_mm)]
    width_mm: f64,
    /// Figure height (mm).
    #[arg(long, default_value_t = FigureOptions::default().height_mm)]
    height_mm: f64,
    /// PNG resolution (pixels per inch).
    #[arg(long, default_value_t = FigureOptions::default().dpi)]
    dpi: f64,
    /// Leave out the residual panels.
    #[arg(long)]
    no_residuals: bool,
    /// Write there (atomically) instead of stdout.
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// Preprocessing over the unit file's `[preprocess]` (each flag given replaces the
    /// unit's and each run's own).
    #[command(flatten)]
    preprocess: super::preprocess_args::PreprocessArgs,
}

pub fn run(a: &ReportArgs) -> anyhow::Result<()> {
    let mut unit = read_unit(&a.unit)?;
    a.preprocess.apply_to(&mut unit);
    let options = ReportOptions {
        analysis: AnalysisOptions {
            grid: a.taus.clone(),
            ..Default::default()
        },
        fit: FitOptions {
            terms: a.terms,
            max_error: a.max_error,
            skip_band_limited: !a.include_band_limited,
            ..Default::default()
        },
        bootstrap: a.bootstrap,
        ..Default::default()
    };
    // The halves are compared for the formats whose head says so.
    let halves = matches!(
        a.format,
        ReportFormat::Md | ReportFormat::Csv | ReportFormat::Html
    );
    let (curves, checks): (Vec<Vec<_>>, Vec<Vec<_>>) =
        analyze_unit_checked(&unit, &options.analysis, halves)?
            .into_iter()
            .map(|row| row.into_iter().unzip())
            .unzip();
    let report = report_from_curves(&unit, &curves, &options)?;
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
        .extend(crate::export::preprocess::stationarity_lines(
            &unit, &checks,
        ));
    let settings = provenance.lines().map_err(anyhow::Error::msg)?;
    let figure = FigureOptions {
        width_mm: a.width_mm,
        height_mm: a.height_mm,
        dpi: a.dpi,
        residuals: !a.no_residuals,
    };
    let text = match (a.format, a.layout) {
        (ReportFormat::Html, _) => {
            let files = unit
                .runs
                .iter()
                .map(|p| RunFile::read(p).with_context(|| format!("cannot read {}", p.display())))
                .collect::<anyhow::Result<Vec<_>>>()?;
            let options = HtmlOptions {
                quantity: Quantity::Variance,
                max_error: a.max_error,
                figure,
            };
            html_report(&report, &curves, &files, &settings, &options)?
        }
        (ReportFormat::Svg | ReportFormat::Png, _) => {
            let mut fig = unit_figure(&report, &curves, &a.channel, a.max_error)?;
            fig.caption = provenance
                .caption_with_files()
                .map_err(anyhow::Error::msg)?;
            fig.metadata = settings.clone();
            if a.format == ReportFormat::Svg {
                svg(&fig, &figure)?
            } else {
                let mut inputs = unit.runs.clone();
                inputs.push(a.unit.clone());
                let bytes = png(&fig, &figure)?;
                return super::args::emit(&bytes, a.output.as_deref(), &inputs);
            }
        }
        (ReportFormat::Json, _) => {
            format!("{}\n", serde_json::to_string_pretty(&to_json(&report))?)
        }
        (ReportFormat::Md, Layout::Paper) => paper(&report, Style::Markdown, &settings),
        (ReportFormat::Csv, Layout::Paper) => paper(
            &report,
            Style::Csv {
                decimal_comma: a.decimal_comma,
            },
            &settings,
        ),
        (ReportFormat::Md, Layout::Long) => long(&report, Style::Markdown, &settings),
        (ReportFormat::Csv, Layout::Long) => long(
            &report,
            Style::Csv {
                decimal_comma: a.decimal_comma,
            },
            &settings,
        ),
    };
    let mut inputs = unit.runs.clone();
    inputs.push(a.unit.clone());
    super::args::emit(text.as_bytes(), a.output.as_deref(), &inputs)
}

/// The figure of the channels named in `names` (every channel when empty), MPO fits.
fn unit_figure(
    report: &Report,
    curves: &[Vec<AllanVariance>],
    names: &[String],
    max_error: f64,
) -> anyhow::Result<Figure> {
    let channels = &report.unit.channels;
    for n in names {
        if !channels.iter().any(|c| &c.name == n) {
            let known: Vec<&str> = channels.iter().map(|c| c.name.as_str()).collect();
            anyhow::bail!(
                "no channel {n} in {}: it has {}",
                report.unit.name,
                known.join(", ")
            );
        }
    }
    let panels = (0..channels.len())
        .filter(|&c| names.is_empty() || names.contains(&channels[c].name))
        .map(|c| channel_panel(report, curves, c, 0, Quantity::Variance, max_error))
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
