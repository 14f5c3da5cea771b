//! `allan-studio analyze FILE --follow`: a recording followed while a logger writes it. One
//! JSON line an update (the document of `--format json`, with each channel's targets and
//! the state of the follow), until the file has not grown for `--idle` seconds or Ctrl+C;
//! the last line is then the batch analysis of the whole file, exactly what `analyze
//! --format json` gives for it.

use std::io::Write;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use allan_core::follow::{FollowSpec, FollowedFit, Growing};
use allan_core::plan::{PlanOptions, target_status};
use allan_core::{Fit, Term};
use anyhow::bail;

use crate::analyze::{AnalyzeArgs, Format};
use crate::analyze_json::{JsonFollow, JsonTarget, json_line};
use crate::files::{Settings, analyze_file};
use crate::result::ChannelResult;

pub fn run(a: &AnalyzeArgs) -> anyhow::Result<()> {
    let [path] = &a.files[..] else {
        bail!("--follow follows one file, not {}", a.files.len());
    };
    if !matches!(a.format, None | Some(Format::Jsonl)) {
        bail!("--follow writes one JSON document a line: give --format jsonl (or no --format)");
    }
    if a.output.is_some() {
        bail!(
            "--follow writes its updates to stdout (redirect them there); --output is for a finished analysis"
        );
    }
    if a.preprocess.steps() != allan_core::preprocess::Preprocess::default() {
        bail!(
            "--follow analyses the samples as they are written: analyse the finished file with preprocessing steps"
        );
    }
    let f = &a.follow;
    for (name, v) in [("--idle", f.idle), ("--every", f.every)] {
        if !(v.is_finite() && v > 0.0) {
            bail!("{name} {v} must be a number of seconds > 0");
        }
    }
    let targets: Vec<(Term, f64)> = if f.targets.is_empty() {
        allan_core::plan::DEFAULT_TARGETS.to_vec()
    } else {
        f.targets.clone()
    };
    for &(t, u) in &targets {
        allan_core::plan::check_target(t, u)?;
    }
    let settings = Settings::of(a)?;
    let spec = FollowSpec {
        format: crate::args::input_format(path, a.topic.as_deref(), a.binary)?,
        text: settings.text.clone(),
        columns: a.columns.clone(),
        kind: a.input,
        scales: vec![a.scale],
        dt_s: a.dt,
        fallback_dt_s: None,
        analysis: settings.analysis.clone(),
    };
    let mut growing = Growing::open(path, spec)?;
    // Ctrl+C (or a TERM) ends the follow after a final update; a second one at once.
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(signal, 130, Arc::clone(&stop))?;
        signal_hook::flag::register(signal, Arc::clone(&stop))?;
    }
    let file = path.display().to_string();
    let mut state = FollowState {
        file: file.clone(),
        update: 0,
        restarts: Vec::new(),
    };
    let mut fits: Vec<FollowedFit> = Vec::new();
    let mut last_growth = Instant::now();
    let mut last_bytes = 0;
    let mut waiting_said = false;
    let stopped_by = loop {
        let u = growing.poll(false)?;
        for why in &u.restarted {
            eprintln!("allan-studio: {file}: {why}");
            state.restarts.push(why.to_string());
        }
        // Growth is counted in bytes: a slow logger's first rows come before any sample.
        if growing.bytes_read() != last_bytes || !u.restarted.is_empty() {
            last_growth = Instant::now();
            last_bytes = growing.bytes_read();
        }
        if !u.restarted.is_empty() {
            fits.clear();
        }
        if u.added > 0 {
            match results_now(&mut growing, &mut fits, a, &settings) {
                Ok(results) => {
                    let (samples, dt) = (growing.samples(), growing.dt_s().unwrap_or(f64::NAN));
                    let status = fits
                        .iter_mut()
                        .zip(&results)
                        .map(|(f, r)| {
                            f.targets(&targets, samples, &plan_options(r))
                                .iter()
                                .map(|s| JsonTarget::new(s, dt))
                                .collect()
                        })
                        .collect();
                    let fitted = fits.iter().map(FollowedFit::fitted_samples).collect();
                    let doc = state.line(
                        &results,
                        status,
                        fitted,
                        "following",
                        samples,
                        dt,
                        growing.bytes_read(),
                    )?;
                    emit(&doc)?;
                }
                Err(why) if !waiting_said => {
                    eprintln!("allan-studio: {file}: waiting for more samples: {why:#}");
                    waiting_said = true;
                }
                Err(_) => {}
            }
        }
        if stop.load(Ordering::Relaxed) {
            break "stopped";
        }
        if last_growth.elapsed().as_secs_f64() >= f.idle {
            break "it has not grown for the idle time";
        }
        pause(f.every, &stop);
    };
    // The last update: the whole file, read and analysed as `analyze --format json` does
    // (to its last whole line: stopped while the logger writes, the last may be cut).
    let bytes = growing.bytes_read();
    drop(growing);
    let settings = Settings {
        whole_lines: !ends_a_line(path),
        ..settings
    };
    let results = analyze_file(path, &settings, false, &crate::notes::to_stderr)?;
    let samples = results.first().map_or(0, |r| r.samples);
    let dt = results.first().map_or(f64::NAN, |r| r.curve.dt_s);
    let status = results
        .iter()
        .map(|r| {
            target_status(&r.fit.coefficients, r.samples, &targets, &plan_options(r))
                .iter()
                .map(|s| JsonTarget::new(s, r.curve.dt_s))
                .collect()
        })
        .collect();
    let fitted = results.iter().map(|r| r.samples).collect();
    emit(&state.line(&results, status, fitted, "final", samples, dt, bytes)?)?;
    eprintln!(
        "allan-studio: {file}: no longer followed ({stopped_by}); the last line is the analysis of the whole file"
    );
    Ok(())
}

/// The updates written so far, and the restarts not yet reported in one.
struct FollowState {
    file: String,
    update: u64,
    restarts: Vec<String>,
}

impl FollowState {
    /// The next update's line: the channels' `results`, each one's targets `status` and the
    /// record length its fit was made on.
    #[allow(clippy::too_many_arguments)]
    fn line(
        &mut self,
        results: &[ChannelResult],
        status: Vec<Vec<JsonTarget>>,
        fit_samples: Vec<usize>,
        state: &'static str,
        samples: usize,
        dt_s: f64,
        bytes_read: u64,
    ) -> anyhow::Result<String> {
        self.update += 1;
        let follow = JsonFollow {
            file: self.file.clone(),
            state,
            update: self.update,
            samples,
            recorded_s: samples as f64 * dt_s,
            bytes_read,
            restarts: std::mem::take(&mut self.restarts),
            fit_samples,
        };
        Ok(json_line(results, Some((status, follow)))?)
    }
}

/// Each channel of the recording so far with its fit (made again where it could have
/// changed, [`FollowedFit`]); an error while it is too short.
fn results_now(
    growing: &mut Growing,
    fits: &mut Vec<FollowedFit>,
    a: &AnalyzeArgs,
    settings: &Settings,
) -> anyhow::Result<Vec<ChannelResult>> {
    let samples = growing.samples();
    let names = growing.names().to_vec();
    let file = growing.path().display().to_string();
    fits.resize_with(names.len(), FollowedFit::default);
    growing
        .curves()
        .into_iter()
        .zip(names)
        .zip(fits.iter_mut())
        .map(|((curve, name), followed)| {
            let curve = curve?;
            let fit: Fit = followed.fit(&curve, &settings.fit, samples)?.clone();
            Ok(ChannelResult {
                model: None,
                file: file.clone(),
                topic: None,
                name,
                samples,
                curve,
                fit,
                unit: a.unit.clone(),
                fit_options: settings.fit,
                rate: None,
                preprocess: None,
            })
        })
        .collect()
}

/// The plan of the analysis of `r` (its interval, estimator, bound and fit method).
fn plan_options(r: &ChannelResult) -> PlanOptions {
    PlanOptions {
        dt_s: r.curve.dt_s,
        estimator: r.curve.estimator,
        max_error: r.fit_options.max_error,
        method: r.fit.method,
    }
}

/// Whether the file's last byte ends a line (or it is empty): then it is read as any file.
fn ends_a_line(path: &std::path::Path) -> bool {
    use std::io::{Read, Seek, SeekFrom};
    let Ok(mut f) = std::fs::File::open(path) else {
        return true;
    };
    let mut last = [0u8; 1];
    f.seek(SeekFrom::End(-1)).is_err() || (f.read_exact(&mut last).is_ok() && last[0] == b'\n')
}

fn emit(line: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(line.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// Sleeps `seconds`, waking early when `stop` is set.
fn pause(seconds: f64, stop: &AtomicBool) {
    let end = Instant::now() + Duration::from_secs_f64(seconds);
    while !stop.load(Ordering::Relaxed) {
        let left = end.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return;
        }
        std::thread::sleep(left.min(Duration::from_millis(50)));
    }
}
