//! `allan-studio imu-config FILE... --target kalibr|openvins|vins|orbslam3`: the noise block
//! of a visual-inertial estimator's config from the MPO fits of the six IMU axes of ROS bags
//! (or CSV files with the columns `gyro_x..z` in rad/s and `accel_x..z` in m/s^2 and a time
//! column).

use std::path::{Path, PathBuf};

use allan_core::confidence::ONE_SIGMA;
use allan_core::fit::FitOptions;
use allan_core::load::TextOptions;
use allan_core::load::bag::CHANNELS;
use allan_core::{AnalysisOptions, SampleKind};
use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use rayon::prelude::*;

use crate::files::{ReadSettings, Settings, analyze_file};
use crate::notes::to_stderr;
use crate::result::ChannelResult;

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

/// How `imu-config` reads and analyses a recording: its six IMU channels as rates (SI
/// units), OAVAR with 68 % intervals, the default fit; the preprocessing flags given.
fn settings(a: &ImuConfigArgs) -> Settings {
    Settings {
        read: ReadSettings {
            dt_s: None,
            input: SampleKind::Rate,
            columns: CHANNELS.iter().map(|c| (*c).to_owned()).collect(),
            scale: 1.0,
            unit: None,
            binary: None,
            topic: a.topic.clone(),
        },
        text: TextOptions {
            ignore_gaps: a.ignore_gaps || a.preprocess.gaps.is_some(),
            temperature_column: a.preprocess.temperature_column.clone(),
            ..Default::default()
        },
        analysis: AnalysisOptions {
            confidence: Some(ONE_SIGMA),
            ..Default::default()
        },
        fit: FitOptions::default(),
        steps: a.preprocess.steps(),
        whole_lines: false,
        model: None,
        filter_dt_s: None,
    }
}

/// The six axes of one recording (read and analysed as `analyze` does, on its one path)
/// and its sample interval.
fn recording(
    path: &Path,
    a: &ImuConfigArgs,
    settings: &Settings,
) -> anyhow::Result<([AxisNoise; 6], f64, Option<String>)> {
    let channels = analyze_file(path, settings, false, &to_stderr)?;
    // The interval the recording was read at (the VIO's IMU rate), not the curve's after
    // an --average.
    let dt_s = channels
        .first()
        .map_or(f64::NAN, ChannelResult::recorded_dt_s);
    let topic = channels.first().and_then(|c| c.topic.clone());
    // The six axes in parallel (each one's fit and bootstrap alone); results in order.
    let axes: Vec<AxisNoise> = channels
        .par_iter()
        .map(|c| {
            axis_noise(&c.curve, &settings.fit, a.bootstrap)
                .with_context(|| format!("{}: {}", path.display(), c.name))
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
    let settings = settings(a);
    let mut all = Vec::new();
    let mut dts = Vec::new();
    let mut topic = a.topic.clone();
    for path in &a.files {
        let (axes, dt_s, read) = recording(path, a, &settings)?;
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
