//! The jobs the GUI runs: open a unit file or imported data files (load, analyse every
//! channel of every run, keep an envelope of the samples for drawing), re-fit one curve,
//! the spectra of an opened unit, and the bootstrap uncertainties of a report table whose
//! fits are already made.

use std::path::PathBuf;
use std::sync::Arc;

use allan_core::fit::coefficient_uncertainty;
use allan_core::fit::{Fit, FitMethod, FitOptions, fit_curve};
use allan_core::load::bag::{TopicInfo, topics};
use allan_core::load::{LoadError, Preview, Progress, TextOptions, preview};
use allan_core::report::{REPORT_SEED, analyze_channel, load_run};
use allan_core::spectrum::{Psd, segment_for, welch};
use allan_core::unit::{UnitSpec, read_unit};
use allan_core::{AllanVariance, AnalysisOptions, SampleKind};

use crate::envelope::Envelope;

/// The Welch PSD of a channel's rate, segments chosen by [`segment_for`].
fn channel_spectrum(rate: &[f64], dt_s: f64) -> Result<Psd, SpectrumFailure> {
    Ok(welch(rate, dt_s, segment_for(rate.len()))?)
}
use crate::error::WorkerError;
use crate::output::{
    ChannelRun, FitOf, LoadedRun, LoadedUnit, OpenPart, PerFile, SpectrumFailure,
    StationarityError, Uncertainties,
};
use crate::worker::Context;

/// Analyses every run of a unit described elsewhere (the window's import dialog).
pub fn open_spec(
    spec: UnitSpec,
    analysis: AnalysisOptions,
) -> impl FnOnce(&Context<OpenPart>) -> Result<LoadedUnit, WorkerError> + Send + 'static {
    move |ctx| analyse(ctx, spec, &analysis)
}

/// `read` of each file of `paths` in turn, with `stage` as the progress; a file that
/// cannot be read gives its error and the others go on.
fn each_file<T>(
    ctx: &Context,
    paths: &[PathBuf],
    stage: &str,
    read: impl Fn(&PathBuf) -> Result<T, LoadError>,
) -> PerFile<T> {
    let n = paths.len().max(1) as f32;
    paths
        .iter()
        .enumerate()
        .map(|(i, p)| {
            ctx.progress(stage, i as f32 / n);
            read(p)
        })
        .collect()
}

/// Previews data files for the import dialog (each read through once).
pub fn preview_files(
    paths: Vec<PathBuf>,
    text: TextOptions,
) -> impl FnOnce(&Context) -> Result<PerFile<Preview>, WorkerError> + Send + 'static {
    move |ctx| {
        let read = |p: &PathBuf| preview(p, &text);
        Ok(each_file(ctx, &paths, "previewing", read))
    }
}

/// Previews recordings still being written (their first whole lines; a half-written last
/// line is no error) for the import dialog of a recording to follow.
pub fn preview_growing_files(
    paths: Vec<PathBuf>,
    text: TextOptions,
) -> impl FnOnce(&Context) -> Result<PerFile<Preview>, WorkerError> + Send + 'static {
    move |ctx| {
        let read = |p: &PathBuf| allan_core::load::preview_growing(p, &text);
        Ok(each_file(ctx, &paths, "previewing", read))
    }
}

/// The topics of each ROS bag of `paths` (one pass over each).
pub fn bag_topics(
    paths: Vec<PathBuf>,
) -> impl FnOnce(&Context) -> Result<PerFile<Vec<TopicInfo>>, WorkerError> + Send + 'static {
    move |ctx| {
        let read = |p: &PathBuf| topics(p);
        Ok(each_file(ctx, &paths, "listing the topics", read))
    }
}

/// Opens the unit file `path` and analyses every run.
/// `adjust` changes the unit read before it is analysed (the window's preprocessing over
/// the unit file's own).
pub fn open_unit(
    path: PathBuf,
    analysis: AnalysisOptions,
    adjust: impl FnOnce(&mut UnitSpec) + Send + 'static,
) -> impl FnOnce(&Context<OpenPart>) -> Result<LoadedUnit, WorkerError> + Send + 'static {
    move |ctx| {
        ctx.progress("reading the unit file", 0.0);
        let mut spec = read_unit(&path)?;
        adjust(&mut spec);
        analyse(ctx, spec, &analysis)
    }
}

/// The loaders' progress hook for run `run` of `runs`: reading takes the first 80 % of a
/// run's share of the job, analysing the rest.
fn read_progress<P>(
    ctx: &Context<P>,
    stage: String,
    run: usize,
    runs: usize,
) -> impl Fn(u64, u64) + Sync + '_ {
    move |read, total| {
        let f = if total == 0 {
            0.0
        } else {
            read as f32 / total as f32
        };
        ctx.progress(&stage, (run as f32 + 0.8 * f) / runs as f32);
    }
}

/// Loads and analyses every run of `spec`, with progress per run.
fn analyse(
    ctx: &Context<OpenPart>,
    spec: UnitSpec,
    analysis: &AnalysisOptions,
) -> Result<LoadedUnit, WorkerError> {
    ctx.partial(OpenPart::Started(Box::new(spec.clone())));
    let runs = spec.runs.len();
    let name = |run: usize| {
        spec.runs[run]
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    let load = |run: usize| {
        let stage = format!("reading {} ({}/{runs})", name(run), run + 1);
        let report = read_progress(ctx, stage, run, runs);
        let progress = Progress {
            report: &report,
            cancel: ctx.cancel_flag(),
        };
        load_run(&spec, run, Some(&progress)).map_err(WorkerError::from)
    };
    // Each channel is handed back as soon as it is analysed (the window draws it then).
    let analyse_run = |run: usize, mut samples: allan_core::report::RunSamples| {
        let columns = std::mem::take(&mut samples.columns);
        let dt_s = samples.dt_s;
        ctx.progress(
            &format!("analysing {} ({}/{runs})", name(run), run + 1),
            (run as f32 + 0.8) / runs as f32,
        );
        let temperature = samples
            .temperature
            .as_ref()
            .map(|t| Arc::new((t.name.clone(), Envelope::new(&t.values, 1.0, dt_s))));
        use rayon::prelude::*;
        let channels: Vec<Result<ChannelRun, WorkerError>> = columns
            .into_par_iter()
            .enumerate()
            .map(|(channel, values)| {
                if ctx.cancelled() {
                    return Err(WorkerError::Cancelled);
                }
                let c = &spec.channels[channel];
                // Increments are drawn as the rate they stand for (code x scale / dt).
                let factor = match spec.input {
                    SampleKind::Increments => c.scale / dt_s,
                    SampleKind::Rate | SampleKind::Angle => c.scale,
                };
                let envelope = Arc::new(Envelope::new(&values, factor, dt_s));
                // Angle data: the rate is the difference of the cumulative samples, taken in
                // f64 before they are used up (the drawn f32 copy would lose its digits).
                let angle_rate: Option<Vec<f64>> = (spec.input == SampleKind::Angle).then(|| {
                    values
                        .windows(2)
                        .map(|w| (w[1] - w[0]) * c.scale / dt_s)
                        .collect()
                });
                let curve = analyze_channel(&spec, run, channel, values, &samples, analysis)?;
                let data = ChannelRun {
                    curve: Arc::new(curve),
                    envelope,
                    spectrum: Arc::default(),
                    stationarity: Arc::default(),
                    temperature: temperature.clone(),
                };
                ctx.partial(OpenPart::Channel {
                    run,
                    channel,
                    data: data.clone(),
                });
                // The spectra of rate and increment data are a job of their own, after
                // the fits ([`spectra`]); an angle's rate is not kept, so its spectrum is
                // made now, after its curve is handed back (the same cell).
                if let Some(rate) = angle_rate {
                    let _ = data.spectrum.set(channel_spectrum(&rate, dt_s));
                }
                Ok(data)
            })
            .collect();
        Ok::<_, WorkerError>(LoadedRun {
            dt_s,
            channels: channels.into_iter().collect::<Result<_, _>>()?,
        })
    };
    let mut out = Vec::with_capacity(runs);
    // Each run is analysed while the next one loads (as the report does).
    let mut next = (runs > 0).then(|| load(0)).transpose()?;
    for run in 0..runs {
        let samples = next.take().expect("loaded above");
        let (analysed, loaded) = rayon::join(
            || analyse_run(run, samples),
            || (run + 1 < runs).then(|| load(run + 1)).transpose(),
        );
        out.push(analysed?);
        next = loaded?;
    }
    ctx.progress("done", 1.0);
    Ok(LoadedUnit { spec, runs: out })
}

/// The Welch spectra of `channels` (each with its sample interval, s) not made yet, from
/// the rate they draw (their envelopes' samples), in parallel; each is in its channel once
/// made, so a view shows them as they come. Stops when cancelled.
pub fn spectra(
    channels: Vec<(ChannelRun, f64)>,
) -> impl FnOnce(&Context) -> Result<(), WorkerError> + Send + 'static {
    use rayon::prelude::*;
    move |ctx| {
        ctx.progress("spectra", 0.0);
        let done = std::sync::atomic::AtomicUsize::new(0);
        channels
            .par_iter()
            .filter(|(c, _)| c.spectrum.get().is_none())
            .try_for_each(|(c, dt_s)| {
                if ctx.cancelled() {
                    return Err(WorkerError::Cancelled);
                }
                let rate: Vec<f64> = c.envelope.samples().iter().map(|&v| f64::from(v)).collect();
                let _ = c.spectrum.set(channel_spectrum(&rate, *dt_s));
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                ctx.progress("spectra", n as f32 / channels.len() as f32);
                Ok(())
            })
    }
}

/// The stationarity of `channel` (its rate as drawn: the envelope's samples; `dt_s` its
/// interval): the dynamic deviation over the default window, and the halves check of the
/// part kept (the curve's trims left out), put in the channel. Cumulative (angle) samples are refused: their drawn f32 copy has lost the
/// digits their differences need.
pub fn stationarity(
    channel: ChannelRun,
    dt_s: f64,
    kind: SampleKind,
) -> impl FnOnce(&Context) -> Result<(), WorkerError> + Send + 'static {
    move |ctx| {
        if channel.stationarity.get().is_some() {
            return Ok(());
        }
        ctx.progress("stationarity", 0.0);
        let result = if kind == SampleKind::Angle {
            Err(StationarityError::AngleSamples)
        } else {
            let rate: Vec<f64> = channel
                .envelope
                .samples()
                .iter()
                .map(|&v| f64::from(v))
                .collect();
            let (window, step) = allan_core::dynamic::default_window(rate.len());
            let options = AnalysisOptions::default();
            allan_core::dynamic::dynamic(&rate, dt_s, window, step, &options)
                .and_then(|windows| {
                    let log = channel.curve.preprocess.as_ref();
                    let cut = |s: Option<f64>| s.map_or(0, |s| (s / dt_s).round() as usize);
                    let start = cut(log.and_then(|l| l.trim_start_s)).min(rate.len());
                    let end = rate
                        .len()
                        .saturating_sub(cut(log.and_then(|l| l.trim_end_s)));
                    let kept = &rate[start..end.max(start)];
                    let halves = allan_core::dynamic::halves(kept, dt_s, &options)?;
                    Ok(crate::Stationarity {
                        window_s: window as f64 * dt_s,
                        step_s: step as f64 * dt_s,
                        windows,
                        halves,
                    })
                })
                .map_err(StationarityError::from)
        };
        let _ = channel.stationarity.set(result);
        Ok(())
    }
}

/// Fits `curve` by each of `methods` with `options` (the method field is replaced).
pub fn fit(
    curve: Arc<AllanVariance>,
    options: FitOptions,
    methods: Vec<FitMethod>,
) -> impl FnOnce(&Context) -> Result<Vec<Fit>, WorkerError> + Send + 'static {
    move |_ctx| {
        methods
            .iter()
            .map(|&method| fit_curve(&curve, &FitOptions { method, ..options }))
            .collect::<Result<Vec<Fit>, _>>()
            .map_err(WorkerError::from)
    }
}

/// The bootstrap uncertainty ([`coefficient_uncertainty`], `replicates` refits, the
/// report's seed) of the fits `wanted` (run, channel, method) of `unit`'s curves, made
/// with `options` (the method replaced): the only part of a report table that is not
/// already there once the curves are fitted. In parallel; stops when cancelled.
pub fn bootstrap(
    wanted: Vec<Bootstrap>,
    options: FitOptions,
    replicates: usize,
) -> impl FnOnce(&Context) -> Result<Uncertainties, WorkerError> + Send + 'static {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    move |ctx| {
        ctx.progress("bootstrap", 0.0);
        let done = AtomicUsize::new(0);
        let results: Vec<Result<_, WorkerError>> = wanted
            .par_iter()
            .map(|b| {
                if ctx.cancelled() {
                    return Err(WorkerError::Cancelled);
                }
                let fit = FitOptions {
                    method: b.of.2,
                    ..options
                };
                let u = coefficient_uncertainty(&b.curve, &fit, replicates, REPORT_SEED).map_err(
                    |source| WorkerError::Bootstrap {
                        label: b.label.clone(),
                        source,
                    },
                )?;
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                ctx.progress("bootstrap", n as f32 / wanted.len() as f32);
                Ok::<(FitOf, _), WorkerError>((b.of, u))
            })
            .collect();
        results.into_iter().collect::<Result<_, _>>()
    }
}

/// One fit whose bootstrap uncertainty a job computes: which, its curve, and how its
/// errors name it (run file and channel).
pub struct Bootstrap {
    pub of: FitOf,
    pub curve: Arc<AllanVariance>,
    pub label: String,
}
