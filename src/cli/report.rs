//! `allan-studio report UNIT.toml`: the paper's tables for a unit — each characteristic per
//! channel, averaged over runs, MPO beside LS, against the datasheet limit.

use std::path::PathBuf;

use allan_core::report::{Report, ReportOptions, build_report};
use allan_core::unit::read_unit;
use allan_core::units::SensorKind;
use allan_core::{AnalysisOptions, FitOptions, TauGrid, TermSet};
use clap::{Args, ValueEnum};
use serde_json::json;

use crate::export::tables::settings_lines;
use crate::export::{Style, long, paper};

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
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The unit description (TOML).
    unit: PathBuf,
    /// Noise terms to fit, letters of QNBKR.
    #[arg(long, default_value = "QNBKR", value_parser = super::args::parse_from_str::<TermSet>)]
    terms: TermSet,
    /// Eq. (1) relative-error bound of the points the fits use.
    #[arg(long, default_value_t = 0.1)]
    max_error: f64,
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
    /// Write there (atomically) instead of stdout.
    #[arg(long, short)]
    output: Option<PathBuf>,
}

pub fn run(a: &ReportArgs) -> anyhow::Result<()> {
    let unit = read_unit(&a.unit)?;
    let options = ReportOptions {
        analysis: AnalysisOptions {
            grid: a.taus.clone(),
            ..Default::default()
        },
        fit: FitOptions {
            terms: a.terms,
            max_error: a.max_error,
            ..Default::default()
        },
        bootstrap: a.bootstrap,
        ..Default::default()
    };
    let report = build_report(&unit, &options)?;
    let settings = settings_lines(&options);
    let text = match (a.format, a.layout) {
        (ReportFormat::Json, _) => serde_json::to_string_pretty(&to_json(&report))? + "\n",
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
    super::args::emit(&text, a.output.as_deref(), &inputs)
}

fn to_json(r: &Report) -> serde_json::Value {
    json!({
        "unit": r.unit.name,
        "runs": r.unit.runs.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
        "entries": r.entries.iter().map(|e| json!({
            "channel": r.unit.channels[e.channel].name,
            "kind": if r.unit.channels[e.channel].sensor == SensorKind::Gyro { "gyro" } else { "accelerometer" },
            "term": e.term.to_string(),
            "method": e.method.as_str(),
            "unit": e.unit,
            "per_run": e.per_run,
            "mean": e.mean,
            "uncertainty": e.uncertainty,
            "spread": e.spread,
            "limit": e.limit,
            "pass": e.pass,
            "resolved": e.resolved,
            "verdict": e.verdict().as_str(),
        })).collect::<Vec<_>>(),
    })
}
