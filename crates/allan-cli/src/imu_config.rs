//! `allan-studio imu-config FILE... --target kalibr|openvins|vins|orbslam3`: the noise block
//! of a visual-inertial estimator's config from the MPO fits of the six IMU axes of ROS bags
//! (or CSV files with the columns `gyro_x..z` in rad/s and `accel_x..z` in m/s^2 and a time
//! column).

use std::path::{Path, PathBuf};

use allan_core::confidence::ONE_SIGMA;
use allan_core::fit::FitOptions;
use allan_core::load::bag::CHANNELS;
use allan_core::load::{TextOptions, load, sample_interval};
use allan_core::prepare::{ChannelSamples, analyze_channel_samples};
use allan_core::{AnalysisOptions, SampleKind};
use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use rayon::prelude::*;

use allan_report::vio::{Axes, AxisNoise, Coefficient, ImuNoise, Target, axis_noise, config_text};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TargetArg {
    Kalibr,
    Openvins,
    Vins,
    Orbslam3,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AxesArg {
    Worst,
    Mean,
}

#[derive(Debug, Args)]
pub struct ImuConfigArgs {
    /// ROS bags (or CSV files with `gyro_x..z`, `accel_x..z` and a time column); several are
    /// averaged axis by axis.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// The `sensor_msgs/Imu` topic (default: the bag's only one).
    #[arg(long)]
    topic: Option<String>,
    #[arg(long, value_enum)]
    target: TargetArg,
    /// One value per sensor: the worst axis, or the mean of the three.
    #[arg(long, value_enum, default_value_t = AxesArg::Worst)]
    axes: AxesArg,
    /// Multiply every value by this (estimators are often tuned with inflated noise).
    #[arg(long, default_value_t = 1.0)]
    inflate: f64,
    /// Bootstrap refits for the upper bound of a K the fit sets to zero.
    #[arg(long, default_value_t = 100)]
    bootstrap: usize,
    /// Read on over gaps (dropped messages) in the stamps.
    #[arg(long)]
    ignore_gaps: bool,
    #[command(flatten)]
    preprocess: crate::preprocess_args::PreprocessArgs,
    /// Write there (atomically) instead of stdout.
    #[arg(long, short)]
    output: Option<PathBuf>,
}

/// The six axes of one recording and its sample interval.
fn recording(
    path: &Path,
    a: &ImuConfigArgs,
) -> anyhow::Result<([AxisNoise; 6], f64, Option<String>)> {
    let format = crate::args::input_format(path, a.topic.as_deref(), None)?;
    let text = TextOptions {
        ignore_gaps: a.ignore_gaps || a.preprocess.gaps.is_some(),
        temperature_column: a.preprocess.temperature_column.clone(),
        ..Default::default()
    };
    let steps = a.preprocess.steps();
    let columns: Vec<String> = CHANNELS.iter().map(|c| c.to_string()).collect();
    let table = load(path, &format, &text, &columns, None)?;
    for note in &table.notes {
        eprintln!("allan-studio: {}: {note}", path.display());
    }
    let (dt_s, _) = sample_interval(None, &table, None)?;
    let topic = table.topic.clone();
    let analysis = AnalysisOptions {
        confidence: Some(ONE_SIGMA),
        ..Default::default()
    };
    let fit = FitOptions::default();
    // The six axes in parallel (each one's fit and bootstrap alone); results in order.
    let allan_core::load::Table {
        columns,
        gaps,
        temperature,
        ..
    } = table;
    let axes: Vec<AxisNoise> = columns
        .into_par_iter()
        .map(|c| {
            let name = c.name.clone();
            let samples = ChannelSamples {
                values: c.values,
                dt_s,
                kind: SampleKind::Rate,
                scale: 1.0,
                gaps: &gaps,
                temperature: temperature.as_ref(),
            };
            analyze_channel_samples(samples, &steps, &analysis, false)
                .map(|(curve, _)| curve)
                .map_err(anyhow::Error::from)
                .inspect(|curve| {
                    if let Some(log) = &curve.preprocess {
                        let unit = crate::analyze::bag_unit(&name);
                        eprintln!(
                            "allan-studio: {}: {name}: {}",
                            path.display(),
                            allan_report::preprocess_text::line(log, unit)
                        );
                    }
                })
                .and_then(|curve| axis_noise(&curve, &fit, a.bootstrap).map_err(anyhow::Error::msg))
                .with_context(|| format!("{}: {name}", path.display()))
        })
        .collect::<anyhow::Result<_>>()?;
    let axes: [AxisNoise; 6] = axes.try_into().map_err(|_| anyhow::anyhow!("six axes"))?;
    Ok((axes, dt_s, topic))
}

/// The mean of each axis over the recordings (a bound stays a bound).
fn mean_axes(all: &[[AxisNoise; 6]]) -> [AxisNoise; 6] {
    let n = all.len() as f64;
    std::array::from_fn(|i| {
        let k = all.iter().map(|r| r[i].k.value()).sum::<f64>() / n;
        let bound = all.iter().find_map(|r| match r[i].k {
            Coefficient::Bound(_, how) => Some(how),
            Coefficient::Fitted(_) => None,
        });
        let bs: Vec<f64> = all.iter().filter_map(|r| r[i].b).collect();
        AxisNoise {
            n: all.iter().map(|r| r[i].n).sum::<f64>() / n,
            k: bound.map_or(Coefficient::Fitted(k), |how| Coefficient::Bound(k, how)),
            b: (bs.len() == all.len()).then(|| bs.iter().sum::<f64>() / n),
        }
    })
}

pub fn run(a: &ImuConfigArgs) -> anyhow::Result<()> {
    if !(a.inflate.is_finite() && a.inflate > 0.0) {
        bail!("--inflate {} must be a number > 0", a.inflate);
    }
    let mut all = Vec::new();
    let mut dts = Vec::new();
    let mut topic = a.topic.clone();
    for path in &a.files {
        let (axes, dt_s, read) = recording(path, a)?;
        all.push(axes);
        dts.push(dt_s);
        topic = topic.or(read);
    }
    let rate_from = if topic.is_some() {
        "from the header stamps"
    } else {
        "from each file's time column"
    };
    let noise = ImuNoise {
        topic,
        rate_hz: dts.len() as f64 / dts.iter().sum::<f64>(),
        sources: a.files.iter().map(|p| p.display().to_string()).collect(),
        rate_from: rate_from.into(),
        method: allan_core::FitMethod::Mpo.label(),
        provenance: Vec::new(),
        axes: mean_axes(&all),
    };
    let target = match a.target {
        TargetArg::Kalibr => Target::Kalibr,
        TargetArg::Openvins => Target::OpenVins,
        TargetArg::Vins => Target::Vins,
        TargetArg::Orbslam3 => Target::OrbSlam3,
    };
    let axes = match a.axes {
        AxesArg::Worst => Axes::Worst,
        AxesArg::Mean => Axes::Mean,
    };
    let program = format!("Allan Studio {}", env!("CARGO_PKG_VERSION"));
    let (text, warnings) = config_text(&noise, target, axes, a.inflate, &program);
    for w in &warnings {
        eprintln!("allan-studio: warning: {w}");
    }
    crate::args::emit(text.as_bytes(), a.output.as_deref(), &a.files)
}
