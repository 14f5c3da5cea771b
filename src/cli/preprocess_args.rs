//! The preprocessing flags (`--trim-start`, `--trim-end`, `--outliers`, `--detrend`,
//! `--average`) shared by the subcommands that analyse runs, and the `preprocess` block of
//! their JSON: what was done to each channel ([`allan_core::preprocess`]).

use allan_core::preprocess::{Detrend, Outliers, Preprocess, PreprocessLog, Span};
use clap::Args;
use serde::Serialize;

#[derive(Debug, Clone, Default, Args)]
pub struct PreprocessArgs {
    /// Drop the start of each run: a time (600s, 10min, 1.5h) or samples (5000samples),
    /// e.g. a thermal warm-up.
    #[arg(long, value_parser = super::args::parse_from_str::<Span>)]
    pub trim_start: Option<Span>,
    /// Drop the end of each run, as --trim-start.
    #[arg(long, value_parser = super::args::parse_from_str::<Span>)]
    pub trim_end: Option<Span>,
    /// Replace outliers of the rate by their window's median: mad:FACTOR[:WINDOW], a
    /// sample further than FACTOR x 1.4826 MAD from the median of its window of WINDOW
    /// samples (default 1000), e.g. mad:6.
    #[arg(long, value_parser = super::args::parse_from_str::<Outliers>)]
    pub outliers: Option<Outliers>,
    /// Remove the least-squares linear or quadratic drift of the rate (a removed linear
    /// drift is what R would show: R then reads only what is left).
    #[arg(long, value_parser = super::args::parse_from_str::<Detrend>)]
    pub detrend: Option<Detrend>,
    /// Average groups of N samples (the sample interval becomes N dt).
    #[arg(long)]
    pub average: Option<usize>,
}

impl PreprocessArgs {
    pub fn steps(&self) -> Preprocess {
        Preprocess {
            trim_start: self.trim_start,
            trim_end: self.trim_end,
            outliers: self.outliers,
            detrend: self.detrend,
            average: self.average,
        }
    }
}

/// `preprocess` in a channel's JSON: the steps applied, and only those.
#[derive(Debug, Serialize)]
pub struct JsonPreprocess {
    samples_in: usize,
    samples_out: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    trim_start_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    trim_end_s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    outliers: Option<JsonOutliers>,
    #[serde(skip_serializing_if = "Option::is_none")]
    detrend: Option<JsonDetrend>,
    #[serde(skip_serializing_if = "Option::is_none")]
    average: Option<JsonAverage>,
}

#[derive(Debug, Serialize)]
struct JsonOutliers {
    count: usize,
    /// Sample indices in the run as read (0-based), the first 100.
    positions: Vec<usize>,
}

#[derive(Debug, Serialize)]
struct JsonDetrend {
    kind: String,
    /// `c[k]` of `t^k`, t in s from the first sample kept, in the rate unit (per s^k).
    coefficients: Vec<f64>,
}

#[derive(Debug, Serialize)]
struct JsonAverage {
    factor: usize,
    dt: f64,
    dropped: usize,
}

impl From<&PreprocessLog> for JsonPreprocess {
    fn from(l: &PreprocessLog) -> Self {
        Self {
            samples_in: l.samples_in,
            samples_out: l.samples_out,
            trim_start_s: l.trim_start_s,
            trim_end_s: l.trim_end_s,
            outliers: l.outliers.as_ref().map(|o| JsonOutliers {
                count: o.count,
                positions: o.positions.clone(),
            }),
            detrend: l.detrend.as_ref().map(|d| JsonDetrend {
                kind: d.kind.to_string(),
                coefficients: d.coefficients.clone(),
            }),
            average: l.average.map(|a| JsonAverage {
                factor: a.factor,
                dt: a.dt_s,
                dropped: a.dropped,
            }),
        }
    }
}

/// One line saying what was done, for stderr and the `#` lines of CSV and Markdown.
pub fn summary(l: &PreprocessLog) -> String {
    let mut parts = Vec::new();
    if let Some(s) = l.trim_start_s {
        parts.push(format!("first {s} s trimmed"));
    }
    if let Some(s) = l.trim_end_s {
        parts.push(format!("last {s} s trimmed"));
    }
    if let Some(o) = &l.outliers {
        let first: Vec<String> = o.positions.iter().take(5).map(usize::to_string).collect();
        let at = if first.is_empty() {
            String::new()
        } else {
            format!(
                " (samples {}{})",
                first.join(", "),
                if o.count > 5 { ", ..." } else { "" }
            )
        };
        parts.push(format!("{} outliers replaced{at}", o.count));
    }
    if let Some(d) = &l.detrend {
        let c: Vec<String> = d.coefficients.iter().map(|c| format!("{c:.6e}")).collect();
        parts.push(format!(
            "{} drift removed (c0.. = {})",
            d.kind,
            c.join(", ")
        ));
    }
    if let Some(a) = l.average {
        parts.push(format!(
            "averaged by {} (dt {} s, {} dropped)",
            a.factor, a.dt_s, a.dropped
        ));
    }
    format!(
        "{}; {} of {} samples analysed",
        parts.join("; "),
        l.samples_out,
        l.samples_in
    )
}

/// A `prefix`ed line per preprocessed channel of `results` saying what was done (none when
/// nothing was): the settings lines above a CSV.
pub fn comment_lines(results: &[super::output::ChannelResult], prefix: &str) -> String {
    results
        .iter()
        .filter_map(|r| {
            let l = r.preprocess.as_ref()?;
            Some(format!(
                "{prefix}preprocess {} '{}': {}\n",
                r.file,
                r.name,
                summary(l)
            ))
        })
        .collect()
}
