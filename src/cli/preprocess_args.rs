//! The preprocessing flags (`--trim-start`, `--trim-end`, `--outliers`, `--detrend`,
//! `--average`) shared by the subcommands that analyse runs, and the `preprocess` block of
//! their JSON: what was done to each channel ([`allan_core::preprocess`]).

use allan_core::SampleKind;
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

/// What preprocessing did to one channel, with what it started from.
#[derive(Debug, Clone)]
pub struct Preprocessed {
    pub log: PreprocessLog,
    /// The file's sample kind (the preprocessed rate is analysed as a rate).
    pub input: SampleKind,
    /// The file's sample interval (s).
    pub dt_in_s: f64,
    /// The samples read from the file.
    pub samples_read: usize,
    /// The rate unit's label (`u/s` without `--unit`).
    pub rate_unit: String,
}

/// Says where R stands once a linear drift is removed.
pub const DRIFT_NOTE: &str = "the drift removed is what R would show; R reads only what is left";

/// `preprocess` in a channel's JSON: what the file gave, and the steps applied (only
/// those).
#[derive(Debug, Serialize)]
pub struct JsonPreprocess {
    input_in: &'static str,
    dt_in: f64,
    samples_read: usize,
    /// The rate samples the steps started from (one less than read for angle data).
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
    coefficient_units: Vec<String>,
    note: &'static str,
}

#[derive(Debug, Serialize)]
struct JsonAverage {
    factor: usize,
    dt: f64,
    dropped: usize,
}

/// The units of the drift's coefficients `c[k]`: the rate unit per s^k.
fn drift_units(rate_unit: &str, n: usize) -> Vec<String> {
    (0..n)
        .map(|k| match k {
            0 => rate_unit.to_owned(),
            1 => format!("{rate_unit} per s"),
            k => format!("{rate_unit} per s^{k}"),
        })
        .collect()
}

impl From<&Preprocessed> for JsonPreprocess {
    fn from(p: &Preprocessed) -> Self {
        let l = &p.log;
        Self {
            input_in: p.input.as_str(),
            dt_in: p.dt_in_s,
            samples_read: p.samples_read,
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
                coefficient_units: drift_units(&p.rate_unit, d.coefficients.len()),
                note: DRIFT_NOTE,
            }),
            average: l.average.map(|a| JsonAverage {
                factor: a.factor,
                dt: a.dt_s,
                dropped: a.dropped,
            }),
        }
    }
}

/// `x` in plain notation to nine significant digits at most (`0.3`, not
/// `0.30000000000000004`).
fn plain(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (8 - x.abs().log10().floor() as i32).clamp(0, 17) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// One line saying what was done, for stderr, the text and Markdown headers and the `#`
/// lines of CSV.
pub fn summary(p: &Preprocessed) -> String {
    let l = &p.log;
    let mut parts = Vec::new();
    if let Some(s) = l.trim_start_s {
        parts.push(format!("first {} s trimmed", plain(s)));
    }
    if let Some(s) = l.trim_end_s {
        parts.push(format!("last {} s trimmed", plain(s)));
    }
    if let Some(o) = &l.outliers {
        let first: Vec<String> = o.positions.iter().take(5).map(usize::to_string).collect();
        let at = if first.is_empty() {
            String::new()
        } else {
            let more = if o.count > 5 { ", ..." } else { "" };
            format!(" (samples {}{more})", first.join(", "))
        };
        parts.push(format!("{} outliers replaced{at}", o.count));
    }
    if let Some(d) = &l.detrend {
        let units = drift_units(&p.rate_unit, d.coefficients.len());
        let c: Vec<String> = d
            .coefficients
            .iter()
            .zip(&units)
            .enumerate()
            .map(|(k, (c, u))| format!("c{k} = {c:.6e} {u}"))
            .collect();
        parts.push(format!(
            "{} drift removed ({}, t from the first sample kept; {DRIFT_NOTE})",
            d.kind,
            c.join(", ")
        ));
    }
    if let Some(a) = l.average {
        parts.push(format!(
            "averaged by {} (dt {} s, {} samples dropped)",
            a.factor,
            plain(a.dt_s),
            a.dropped
        ));
    }
    format!(
        "{}; {} of {} samples analysed, as a rate ({} at dt {} s read)",
        parts.join("; "),
        l.samples_out,
        p.samples_read,
        p.input.as_str(),
        plain(p.dt_in_s)
    )
}

/// A `prefix`ed line per preprocessed channel of `results` saying what was done (none when
/// nothing was): the settings lines above a CSV.
pub fn comment_lines(results: &[super::output::ChannelResult], prefix: &str) -> String {
    results
        .iter()
        .filter_map(|r| {
            let p = r.preprocess.as_ref()?;
            Some(format!(
                "{prefix}preprocess {} '{}': {}\n",
                r.file,
                r.name,
                summary(p)
            ))
        })
        .collect()
}
