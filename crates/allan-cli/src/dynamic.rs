//! `allan-studio dynamic`: whether a run is stationary. The Allan deviation over a window
//! sliding along each channel's rate (a time x tau map, [`allan_core::dynamic`]) and the
//! run's two halves compared point by point. The same options as `analyze` (the
//! preprocessing too); JSON or CSV.

use allan_core::dynamic::{Halves, Window, default_window, dynamic, halves};
use allan_core::preprocess::Span;
use anyhow::{Context, bail};
use clap::Args;
use serde::Serialize;

use crate::analyze::{AnalyzeArgs, Format, analyze_files};
use crate::result::ChannelResult;

#[derive(Debug, Args)]
pub struct DynamicArgs {
    /// Length of the sliding window: a time (30min, 600s) or samples (50000samples);
    /// default an eighth of the run.
    #[arg(long, value_parser = crate::args::parse_from_str::<Span>)]
    pub window: Option<Span>,
    /// How far the window moves each time, as --window; default a quarter of the window.
    #[arg(long, value_parser = crate::args::parse_from_str::<Span>)]
    pub step: Option<Span>,
    #[command(flatten)]
    pub analyze: AnalyzeArgs,
}

#[derive(Serialize)]
struct JsonChannel<'a> {
    file: &'a str,
    name: &'a str,
    dt: f64,
    rate_unit: String,
    window_s: f64,
    step_s: f64,
    /// Each window's start (s from the start of the run as analysed) and its Allan
    /// deviation (rate unit) at its taus (s).
    windows: Vec<JsonWindow>,
    halves: JsonHalves,
    #[serde(skip_serializing_if = "Option::is_none")]
    preprocess: Option<crate::preprocess_args::JsonPreprocess>,
}

#[derive(Serialize)]
struct JsonWindow {
    start_s: f64,
    tau: Vec<f64>,
    adev: Vec<f64>,
}

#[derive(Serialize)]
struct JsonHalves {
    verdict: String,
    /// |z| above which a tau counts as different.
    limit: f64,
    tau: Vec<f64>,
    /// sigma^2 of the first half over the second's.
    ratio: Vec<f64>,
    /// ln ratio in standard errors.
    z: Vec<f64>,
}

/// One channel's map and halves check.
struct Map {
    window: usize,
    step: usize,
    windows: Vec<Window>,
    halves: Halves,
}

pub fn run(a: &DynamicArgs) -> anyhow::Result<()> {
    let args = &a.analyze;
    let format = args.format.unwrap_or(Format::Json);
    if !matches!(format, Format::Json | Format::Csv) {
        bail!("dynamic writes --format json or csv");
    }
    let results = analyze_files(args, true, &crate::notes::to_stderr)?;
    let options = allan_core::AnalysisOptions {
        estimator: args.estimator,
        grid: args.taus.clone(),
        confidence: Some(args.confidence),
    };
    let maps: Vec<Map> = results
        .iter()
        .map(|r| {
            let rate = r.rate.as_deref().unwrap_or_default();
            let dt = r.curve.dt_s;
            let window = a
                .window
                .map_or(default_window(rate.len()).0, |w| w.samples(dt));
            let step = a.step.map_or((window / 4).max(1), |s| s.samples(dt));
            let where_ = || format!("{}: column '{}'", r.file, r.name);
            Ok(Map {
                window,
                step,
                windows: dynamic(rate, dt, window, step, &options).with_context(where_)?,
                halves: halves(rate, dt, &options).with_context(where_)?,
            })
        })
        .collect::<anyhow::Result<_>>()?;
    for (r, m) in results.iter().zip(&maps) {
        eprintln!(
            "allan-studio: {}: column '{}': {}",
            r.file,
            r.name,
            m.halves.verdict()
        );
    }
    let text = match format {
        Format::Csv => csv(&results, &maps),
        _ => json(&results, &maps)?,
    };
    crate::args::emit(text.as_bytes(), args.output.as_deref(), &args.files)
}

fn json(results: &[ChannelResult], maps: &[Map]) -> anyhow::Result<String> {
    let channels = results
        .iter()
        .zip(maps)
        .map(|(r, m)| {
            let dt = r.curve.dt_s;
            let h = &m.halves;
            JsonChannel {
                file: &r.file,
                name: &r.name,
                dt,
                rate_unit: crate::result::rate_label(r.unit.as_ref()),
                window_s: m.window as f64 * dt,
                step_s: m.step as f64 * dt,
                windows: m
                    .windows
                    .iter()
                    .map(|w| JsonWindow {
                        start_s: w.start_s,
                        tau: w.curve.points.iter().map(|p| p.tau_s).collect(),
                        adev: w.curve.points.iter().map(|p| p.adev()).collect(),
                    })
                    .collect(),
                halves: JsonHalves {
                    verdict: h.verdict(),
                    limit: h.limit,
                    tau: h.points.iter().map(|p| p.tau_s).collect(),
                    ratio: h.points.iter().map(|p| p.ratio).collect(),
                    z: h.points.iter().map(|p| p.z).collect(),
                },
                preprocess: r.preprocess.as_ref().map(Into::into),
            }
        })
        .collect();
    Ok(crate::analyze_json::channels_json(channels)?)
}

fn csv(results: &[ChannelResult], maps: &[Map]) -> String {
    let mut s = crate::result::comment_lines(results, "# ");
    for (r, m) in results.iter().zip(maps) {
        s.push_str(&format!(
            "# {} '{}': {}\n",
            r.file,
            r.name,
            m.halves.verdict()
        ));
    }
    s.push_str("file,name,start_s,tau_s,adev\n");
    for (r, m) in results.iter().zip(maps) {
        for w in &m.windows {
            for p in &w.curve.points {
                s.push_str(&format!(
                    "{},{},{},{:e},{:.9e}\n",
                    r.file,
                    r.name,
                    w.start_s,
                    p.tau_s,
                    p.adev()
                ));
            }
        }
    }
    s
}
