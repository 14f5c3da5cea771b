//! `allan-studio report UNIT.toml`: the paper's tables for a unit — each characteristic per
//! channel, averaged over runs, MPO beside LS, against the datasheet limit.

use std::fmt::Write;
use std::path::PathBuf;

use allan_core::report::{Entry, Report, ReportOptions, build_report};
use allan_core::unit::read_unit;
use allan_core::units::{SensorKind, to_report};
use allan_core::{AnalysisOptions, FitOptions, TauGrid, TermSet};
use clap::{Args, ValueEnum};
use serde_json::json;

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
    #[arg(long, default_value = "QNBKR", value_parser = super::analyze::parse_from_str::<TermSet>)]
    terms: TermSet,
    /// Eq. (1) relative-error bound of the points the fits use.
    #[arg(long, default_value_t = 0.1)]
    max_error: f64,
    /// Tau grid of the analysis.
    #[arg(long, default_value = "octave", value_parser = super::analyze::parse_from_str::<TauGrid>)]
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
    let text = match (a.format, a.layout) {
        (ReportFormat::Json, _) => serde_json::to_string_pretty(&to_json(&report))? + "\n",
        (ReportFormat::Md, Layout::Paper) => paper(&report, Style::Markdown),
        (ReportFormat::Csv, Layout::Paper) => paper(
            &report,
            Style::Csv {
                decimal_comma: a.decimal_comma,
            },
        ),
        (ReportFormat::Md, Layout::Long) => long(&report, Style::Markdown),
        (ReportFormat::Csv, Layout::Long) => long(
            &report,
            Style::Csv {
                decimal_comma: a.decimal_comma,
            },
        ),
    };
    let mut inputs = unit.runs.clone();
    inputs.push(a.unit.clone());
    super::emit(&text, a.output.as_deref(), &inputs)
}

/// How a report table is written.
#[derive(Clone, Copy)]
pub enum Style {
    Markdown,
    Csv { decimal_comma: bool },
}

impl Style {
    fn number(self, v: f64) -> String {
        let s = format!("{v:.4e}");
        match self {
            Style::Csv {
                decimal_comma: true,
            } => s.replace('.', ","),
            _ => s,
        }
    }
    fn row(self, cells: &[String]) -> String {
        match self {
            Style::Markdown => format!("| {} |\n", cells.join(" | ")),
            Style::Csv { decimal_comma } => {
                let sep = if decimal_comma { ";" } else { "," };
                let quoted: Vec<String> = cells
                    .iter()
                    .map(|c| {
                        if c.contains(sep) || c.contains('"') {
                            format!("\"{}\"", c.replace('"', "\"\""))
                        } else {
                            c.clone()
                        }
                    })
                    .collect();
                format!("{}\n", quoted.join(sep))
            }
        }
    }
    fn rule(self, n: usize) -> String {
        match self {
            Style::Markdown => format!("|{}\n", "---|".repeat(n)),
            Style::Csv { .. } => String::new(),
        }
    }
}

fn verdict(e: &Entry) -> &'static str {
    match e.pass {
        Some(true) => "pass",
        Some(false) => "FAIL",
        None => "",
    }
}

/// Rows = characteristics, columns = channels x methods, one table per sensor kind.
pub fn paper(r: &Report, style: Style) -> String {
    let mut s = String::new();
    if let Style::Markdown = style {
        let _ = writeln!(
            s,
            "# {}\n\nRuns: {}; each cell: mean over the runs ± its standard uncertainty (parametric bootstrap), then the spread (standard deviation) between the runs; FAIL = mean over the datasheet limit.\n",
            r.unit.name,
            r.unit.runs.len()
        );
    }
    let methods = &r.methods;
    for (sensor, title) in [
        (SensorKind::Accelerometer, "Accelerometers"),
        (SensorKind::Gyro, "Gyros"),
    ] {
        let chans: Vec<usize> = (0..r.unit.channels.len())
            .filter(|&c| r.unit.channels[c].sensor == sensor)
            .collect();
        if chans.is_empty() {
            continue;
        }
        if let Style::Markdown = style {
            let _ = writeln!(s, "## {title}\n");
        }
        let mut head = vec!["characteristic".to_string(), "unit".to_string()];
        for &c in &chans {
            for m in methods {
                head.push(format!(
                    "{} {}",
                    r.unit.channels[c].name,
                    m.as_str().to_uppercase()
                ));
            }
        }
        s.push_str(&style.row(&head));
        s.push_str(&style.rule(head.len()));
        for term in r.terms.iter() {
            let any = r
                .entries
                .iter()
                .find(|e| e.term == term && chans.contains(&e.channel))
                .expect("entry");
            let mut row = vec![term.name().to_string(), any.unit.to_string()];
            for &c in &chans {
                for &m in methods.iter() {
                    let e = r
                        .entries
                        .iter()
                        .find(|e| e.channel == c && e.term == term && e.method == m)
                        .expect("entry");
                    let mut cell = match e.uncertainty {
                        Some(u) => format!("{} ± {}", style.number(e.mean), style.number(u)),
                        None => style.number(e.mean),
                    };
                    let _ = write!(cell, "; spread {}", style.number(e.spread));
                    if let Some(l) = e.limit {
                        let _ = write!(cell, " (limit {}, {})", style.number(l), verdict(e));
                    }
                    row.push(cell);
                }
            }
            s.push_str(&style.row(&row));
        }
        s.push('\n');
    }
    s
}

/// One row per channel x run x method x characteristic, then the mean of the runs.
pub fn long(r: &Report, style: Style) -> String {
    let head: Vec<String> = [
        "unit",
        "channel",
        "kind",
        "run",
        "method",
        "term",
        "value",
        "uncertainty",
        "report_unit",
        "limit",
        "verdict",
    ]
    .map(String::from)
    .to_vec();
    let mut s = style.row(&head);
    s.push_str(&style.rule(head.len()));
    for e in &r.entries {
        let ch = &r.unit.channels[e.channel];
        let kind = if ch.sensor == SensorKind::Gyro {
            "gyro"
        } else {
            "accelerometer"
        };
        let limit = e.limit.map_or(String::new(), |l| style.number(l));
        let mi = r.methods.iter().position(|&m| m == e.method).unwrap_or(0);
        let fit_u = |run: usize| {
            r.fits[run][e.channel][mi]
                .uncertainty
                .and_then(|u| u[e.term.index()])
                .map(|u| to_report(&ch.unit, e.term, u).value)
        };
        let runs = e
            .per_run
            .iter()
            .enumerate()
            .map(|(i, v)| (r.unit.runs[i].display().to_string(), *v, fit_u(i), ""));
        let summary = [
            ("mean".to_string(), e.mean, e.uncertainty, verdict(e)),
            ("spread".to_string(), e.spread, None, ""),
        ];
        for (run, value, u, verdict_text) in runs.chain(summary) {
            s.push_str(&style.row(&[
                r.unit.name.clone(),
                ch.name.clone(),
                kind.to_string(),
                run,
                e.method.as_str().to_string(),
                e.term.to_string(),
                style.number(value),
                u.map_or(String::new(), |u| style.number(u)),
                e.unit.to_string(),
                limit.clone(),
                verdict_text.to_string(),
            ]));
        }
    }
    s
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
        })).collect::<Vec<_>>(),
    })
}
