//! A recording followed in the window: the file read where it has grown and each channel's
//! curve brought up to date ([`allan_core::follow`]), one short job a step, so that a
//! follow never holds a thread of the pool between steps.

use std::path::PathBuf;
use std::sync::{Arc, Mutex, PoisonError};

use allan_core::AnalysisOptions;
use allan_core::follow::{FollowSpec, Growing};
use allan_core::unit::UnitSpec;
use allan_core::{SampleKind, TauGrid};

use crate::envelope::Envelope;
use crate::error::{NotFollowed, WorkerError};
use crate::output::{ChannelRun, LoadedRun, LoadedUnit};
use crate::worker::Context;

/// Where a followed recording stands after a step.
#[derive(Debug, Clone, PartialEq)]
pub struct FollowStatus {
    pub path: PathBuf,
    /// Samples of each channel so far.
    pub samples: usize,
    pub dt_s: f64,
    /// Why the file was followed again from its start at this step (said in words).
    pub restarts: Vec<String>,
}

impl FollowStatus {
    /// The length recorded, s.
    pub fn recorded_s(&self) -> f64 {
        self.samples as f64 * self.dt_s
    }
}

/// A followed recording: the unit it is the one run of, the follower, and the samples read
/// (for drawing the run and its spectrum).
#[derive(Debug)]
pub struct Follower {
    spec: UnitSpec,
    growing: Growing,
    values: Vec<Vec<f64>>,
    /// Restarts not yet said in a status (a step that brought no curve keeps them).
    restarts: Vec<String>,
}

/// The follower shared between the window and its step jobs.
pub type SharedFollower = Arc<Mutex<Follower>>;

impl Follower {
    /// Starts following the one run of `spec` (nothing is read until the first step).
    /// Refused: a unit of several runs, preprocessing steps (a recording is followed as
    /// written), and the estimators and grids that cannot be kept up to date.
    pub fn open(spec: UnitSpec, analysis: &AnalysisOptions) -> Result<Self, WorkerError> {
        if spec.runs.len() != 1 {
            return Err(NotFollowed::SeveralRuns(spec.runs.len()).into());
        }
        let stepped = spec.preprocess != Default::default()
            || spec.run_preprocess.iter().any(|p| *p != Default::default());
        if stepped {
            return Err(NotFollowed::Preprocessed.into());
        }
        let analysis = AnalysisOptions {
            // A grid the follower cannot keep (every factor) falls back to the octaves.
            grid: match &analysis.grid {
                TauGrid::All => TauGrid::Octave,
                g => g.clone(),
            },
            ..analysis.clone()
        };
        let (path, follow) = FollowSpec::of_unit(&spec, 0, &analysis);
        let growing = Growing::open(&path, follow)?.keep_samples();
        Ok(Self {
            spec,
            growing,
            values: Vec::new(),
            restarts: Vec::new(),
        })
    }

    pub fn shared(self) -> SharedFollower {
        Arc::new(Mutex::new(self))
    }

    /// Reads what was written since (`at_end`: a short file is laid out from what it has)
    /// into the samples kept.
    fn read(&mut self, at_end: bool) -> Result<allan_core::follow::Update, WorkerError> {
        let mut update = self.growing.poll(at_end)?;
        if !update.restarted.is_empty() {
            self.values.clear();
        }
        let values = std::mem::take(&mut update.values);
        if self.values.is_empty() {
            self.values = values;
        } else {
            for (all, more) in self.values.iter_mut().zip(values) {
                all.extend(more);
            }
        }
        Ok(update)
    }

    /// Channel `k` with its `curve`, its samples drawn.
    fn channel_run(&self, k: usize, curve: allan_core::AllanVariance, dt_s: f64) -> ChannelRun {
        let scale = self.spec.channels.get(k).map_or(1.0, |c| c.scale);
        // Increments are drawn as the rate they stand for (code x scale / dt).
        let factor = match self.spec.input {
            SampleKind::Increments => scale / dt_s,
            SampleKind::Rate | SampleKind::Angle => scale,
        };
        ChannelRun {
            curve: Arc::new(curve),
            envelope: Arc::new(Envelope::new(&self.values[k], factor, dt_s)),
            spectrum: Arc::default(),
            stationarity: Arc::default(),
            temperature: None,
        }
    }

    /// The batch analysis of every whole row written by now (read once more; a
    /// half-written last line is not among them), with `analysis`: what opening the file
    /// cut there gives.
    pub fn finish(&mut self, analysis: &AnalysisOptions) -> Result<LoadedUnit, WorkerError> {
        self.read(true)?;
        let path = self.growing.path().to_path_buf();
        let dt_s = self
            .growing
            .dt_s()
            .ok_or_else(|| NotFollowed::NothingRead { path: path.clone() })?;
        let mut channels = Vec::with_capacity(self.values.len());
        for (k, values) in self.values.iter().enumerate() {
            let scale = self.spec.channels.get(k).map_or(1.0, |c| c.scale);
            let curve =
                allan_core::analyze_samples(values.clone(), dt_s, self.spec.input, scale, analysis)
                    .map_err(|source| allan_core::follow::FollowError::Analysis {
                        path: path.clone(),
                        source,
                    })?;
            channels.push(self.channel_run(k, curve, dt_s));
        }
        Ok(LoadedUnit {
            spec: self.spec.clone(),
            runs: vec![LoadedRun { dt_s, channels }],
        })
    }

    /// Reads what was written since the last step: the unit as it stands when it grew
    /// (or was cut), `None` when nothing changed or it is still too short to analyse.
    pub fn step(&mut self) -> Result<Option<(LoadedUnit, FollowStatus)>, WorkerError> {
        let update = self.read(false)?;
        let path = self.growing.path().to_path_buf();
        self.restarts
            .extend(update.restarted.iter().map(ToString::to_string));
        if update.added == 0 && update.restarted.is_empty() {
            return Ok(None);
        }
        let Some(dt_s) = self.growing.dt_s() else {
            return Ok(None);
        };
        let mut channels = Vec::with_capacity(self.values.len());
        for (k, curve) in self.growing.curves().into_iter().enumerate() {
            // Too short for a curve yet: the next step tells.
            let Ok(curve) = curve else {
                return Ok(None);
            };
            channels.push(self.channel_run(k, curve, dt_s));
        }
        let status = FollowStatus {
            path,
            samples: self.growing.samples(),
            dt_s,
            restarts: std::mem::take(&mut self.restarts),
        };
        let unit = LoadedUnit {
            spec: self.spec.clone(),
            runs: vec![LoadedRun { dt_s, channels }],
        };
        Ok(Some((unit, status)))
    }
}

/// One step of `follower` as a job.
pub fn step(
    follower: SharedFollower,
) -> impl FnOnce(&Context) -> Result<Option<(LoadedUnit, FollowStatus)>, WorkerError> + Send + 'static
{
    move |ctx| {
        ctx.progress("following", 0.0);
        follower
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .step()
    }
}

/// The batch analysis of what `follower` has read (see [`Follower::finish`]), as an open
/// job's result.
pub fn finish(
    follower: SharedFollower,
    analysis: AnalysisOptions,
) -> impl FnOnce(&Context<crate::output::OpenPart>) -> Result<LoadedUnit, WorkerError> + Send + 'static
{
    move |ctx| {
        ctx.progress("analysing the recording read", 0.0);
        follower
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .finish(&analysis)
    }
}
