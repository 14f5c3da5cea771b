//! The report tables as files: the paper's layout (rows = characteristics, columns =
//! channels x methods, one table per sensor kind) and the long layout (one row per channel
//! x run x method x characteristic, then the mean and the spread), in Markdown or CSV
//! (written with the `csv` crate; `;` and decimal commas for spreadsheets in locales that
//! write 0,5). The CLI's `report` and the window's export both write through here.

use allan_core::report::{Entry, Report, Verdict};
use allan_core::units::to_report;

/// How a report table is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Markdown tables, numbers rounded to their uncertainty.
    Markdown,
    /// CSV, numbers in full.
    Csv {
        /// Decimal commas, fields separated by `;`.
        decimal_comma: bool,
    },
    /// HTML tables (for the one-file report), numbers rounded as in Markdown.
    Html,
}

impl Style {
    /// Numbers rounded to their uncertainty in a shared scale (for people), or in full.
    pub(super) fn rounded(self) -> bool {
        !matches!(self, Self::Csv { .. })
    }

    /// A value in the files: 5 significant digits in exponent form (a decimal comma when
    /// asked), so that no digit of the report is lost to a spreadsheet.
    pub(super) fn number(self, v: f64) -> String {
        let s = format!("{v:.4e}");
        match self {
            Self::Csv {
                decimal_comma: true,
            } => s.replace('.', ","),
            _ => s,
        }
    }
}

/// The settings at the head of a file: `# ` comment lines in CSV, a list in Markdown (one
/// item per setting, run and channel: preprocessing and stationarity lines stay readable).
pub(super) fn settings_head(style: Style, settings: &[String]) -> String {
    match style {
        Style::Csv { .. } => super::with_comments(settings, ""),
        Style::Markdown | Style::Html if settings.is_empty() => String::new(),
        Style::Markdown => {
            let items: Vec<String> = settings.iter().map(|l| format!("- {l}\n")).collect();
            format!("Settings:\n\n{}\n", items.concat())
        }
        Style::Html => format!("<p>Settings: {}.</p>\n", escape(&settings.join("; "))),
    }
}

/// Rows of cells, written as a Markdown table (header rule after the first row) or CSV.
pub(super) fn write_rows(style: Style, rows: &[Vec<String>]) -> String {
    match style {
        Style::Markdown => {
            let mut s = String::new();
            for (i, row) in rows.iter().enumerate() {
                s.push_str(&format!("| {} |\n", row.join(" | ")));
                if i == 0 {
                    s.push_str(&format!("|{}\n", "---|".repeat(row.len())));
                }
            }
            s
        }
        Style::Html => {
            let mut s = String::from("<table>\n");
            for (i, row) in rows.iter().enumerate() {
                let tag = if i == 0 { "th" } else { "td" };
                s.push_str("<tr>");
                for c in row {
                    s.push_str(&format!("<{tag}>{}</{tag}>", escape(c)));
                }
                s.push_str("</tr>\n");
            }
            s.push_str("</table>\n");
            s
        }
        Style::Csv { decimal_comma } => {
            let mut w = csv::WriterBuilder::new()
                .delimiter(if decimal_comma { b';' } else { b',' })
                .from_writer(Vec::new());
            for row in rows {
                // Writing into memory cannot fail.
                w.write_record(row).expect("CSV into memory");
            }
            String::from_utf8(w.into_inner().expect("CSV into memory")).expect("UTF-8 cells")
        }
    }
}

/// `text` with the HTML special characters escaped.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The entry of `channel`, `term` and `method`.
pub fn find(
    r: &Report,
    channel: usize,
    term: allan_core::Term,
    method: allan_core::FitMethod,
) -> Option<&Entry> {
    r.entries
        .iter()
        .find(|e| e.channel == channel && e.term == term && e.method == method)
}

/// One row per channel x run x method x characteristic, then the mean of the runs and the
/// spread between them. A run whose fit set the term to zero says "not resolved".
pub fn long(r: &Report, style: Style, settings: &[String]) -> String {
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
        "uncertainty_part",
        "fit_misfit",
    ]
    .map(String::from)
    .to_vec();
    let mut rows = vec![head];
    for e in &r.entries {
        let ch = &r.unit.channels[e.channel];
        let limit = e.limit.map_or(String::new(), |l| style.number(l));
        let mi = r.methods.iter().position(|&m| m == e.method).unwrap_or(0);
        let fit_u = |run: usize| {
            r.fits[run][e.channel][mi]
                .uncertainty
                .and_then(|u| u[e.term.index()])
                .map(|u| to_report(&ch.unit, e.term, u).value)
        };
        let runs = e.per_run.iter().enumerate().map(|(i, v)| {
            let note = if !e.estimable {
                Verdict::NotEstimable.as_str()
            } else if e.resolved[i] {
                ""
            } else {
                Verdict::NotResolved.as_str()
            };
            let misfit = e.misfit.get(i).map(|&m| style.number(m));
            (
                r.unit.runs[i].display().to_string(),
                *v,
                fit_u(i),
                note,
                String::new(),
                misfit.unwrap_or_default(),
            )
        });
        let part = e.budget.map_or("", |b| b.dominant.as_str()).to_owned();
        let summary = [
            (
                "mean".to_owned(),
                e.mean,
                e.uncertainty,
                e.verdict().as_str(),
                part,
                String::new(),
            ),
            (
                "spread".to_owned(),
                e.spread,
                None,
                "",
                String::new(),
                String::new(),
            ),
        ];
        let value = |v: f64| {
            if v.is_finite() {
                style.number(v)
            } else {
                String::new()
            }
        };
        for (run, v, u, verdict, part, misfit) in runs.chain(summary) {
            rows.push(vec![
                r.unit.name.clone(),
                ch.name.clone(),
                ch.sensor.name().to_owned(),
                run,
                e.method.as_str().to_owned(),
                e.term.to_string(),
                value(v),
                u.map_or(String::new(), |u| style.number(u)),
                e.unit.to_owned(),
                limit.clone(),
                verdict.to_owned(),
                part,
                misfit,
            ]);
        }
    }
    let mut s = settings_head(style, settings);
    s.push_str(&write_rows(style, &rows));
    s
}
