//! The worker jobs the model submits (open, fit one curve, build a report table) and the
//! jobs in flight with their progress.

mod follow;
mod preview;
mod stationarity;
mod types;

pub use preview::PreviewJob;
pub use types::{Arrival, Job, JobKind, Message, OpenJob};

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use allan_core::AllanVariance;
use allan_core::fit::{FitMethod, FitOptions};
use allan_worker::{
    Context, Event, JobHandle, JobId, LoadedUnit, OpenPart, Slot, Worker, WorkerError, jobs,
};

use crate::app::model::keys::BootstrapKey;
use crate::app::model::keys::CurveId;
use crate::app::model::opening::Opening;
use crate::app::model::settings::Settings;
use crate::app::model::source::Source;
use allan_core::unit::UnitSpec;

/// The work that makes an exported file's bytes, run on the worker.
pub type Render = Box<dyn FnOnce() -> Result<Vec<u8>, String> + Send>;

/// The worker and the jobs in flight, each with its last progress.
pub struct Jobs {
    worker: Worker<Message>,
    running: HashMap<JobId, Job>,
    /// The steps of followed recordings in flight, with their source (not listed as jobs:
    /// one runs every few seconds for as long as a recording is followed).
    following: HashMap<JobId, (u64, JobHandle)>,
}

impl Default for Jobs {
    fn default() -> Self {
        Self {
            worker: Worker::new(0, 4096),
            running: HashMap::new(),
            following: HashMap::new(),
        }
    }
}

impl Jobs {
    /// Calls `wake` whenever the worker has news (the window repaints).
    pub fn set_wake(&self, wake: impl Fn() + Send + Sync + 'static) {
        self.worker.set_wake(wake);
    }

    pub fn is_empty(&self) -> bool {
        self.running.is_empty()
    }

    pub fn len(&self) -> usize {
        self.running.len()
    }

    pub fn values(&self) -> impl Iterator<Item = &Job> {
        self.running.values()
    }

    /// The jobs in flight with their ids.
    pub fn iter(&self) -> impl Iterator<Item = (JobId, &Job)> {
        self.running.iter().map(|(id, j)| (*id, j))
    }

    /// Drops (and so cancels) job `id`; what it was for.
    pub fn cancel(&mut self, id: JobId) -> Option<JobKind> {
        self.running.remove(&id).map(|j| j.kind)
    }

    /// Drops (and so cancels) the jobs `keep` says no to.
    fn retain(&mut self, keep: impl Fn(&JobKind) -> bool) {
        self.running.retain(|_, j| keep(&j.kind));
    }

    /// Drops (and so cancels) the spectra job of source `id` (its unit is replaced).
    pub fn drop_spectra(&mut self, id: u64) {
        self.retain(|kind| *kind != JobKind::Spectra { source: id });
    }

    /// Drops (and so cancels) every job of source `id`.
    pub fn drop_source(&mut self, id: u64) {
        self.retain(|kind| match kind {
            JobKind::Fit(c) => c.source != id,
            JobKind::Bootstrap { source } | JobKind::Spectra { source } => *source != id,
            JobKind::Open {
                replace, shown_as, ..
            } => *replace != Some(id) && *shown_as != Some(id),
            JobKind::Preview { replace, .. } => *replace != Some(id),
            JobKind::Stationarity(c) => c.source != id,
            JobKind::Topics { .. } | JobKind::Export { .. } => true,
        });
    }

    /// The next part of a result or finished job from the worker, noting progress on the
    /// way. One at a time: what the model does with one (e.g. showing an open job's unit
    /// in a source) holds for the next.
    /// A job dropped here (cancelled, superseded) says nothing more.
    pub fn next(&mut self) -> Option<Arrival> {
        loop {
            let event = self.worker.try_next()?;
            let job = event.job();
            let shown_as = |j: &Job| match j.kind {
                JobKind::Open { shown_as, .. } => shown_as,
                _ => None,
            };
            let arrival = match event {
                Event::Progress {
                    stage, fraction, ..
                } => {
                    if let Some(j) = self.running.get_mut(&job) {
                        j.stage = stage;
                        j.fraction = fraction;
                    }
                    None
                }
                Event::Partial { message, .. } => self.running.get_mut(&job).map(|j| {
                    if matches!(message, Message::Part(_, OpenPart::Channel { .. })) {
                        j.curves += 1;
                    }
                    Arrival {
                        job,
                        shown_as: shown_as(j),
                        message,
                    }
                }),
                Event::Done { message, .. } => match self.running.remove(&job) {
                    Some(j) => Some(Arrival {
                        job,
                        shown_as: shown_as(&j),
                        message,
                    }),
                    None => self.following.remove(&job).map(|_| Arrival {
                        job,
                        shown_as: None,
                        message,
                    }),
                },
                Event::Cancelled { .. } => {
                    self.running.remove(&job);
                    self.following.remove(&job);
                    None
                }
            };
            if arrival.is_some() {
                return arrival;
            }
        }
    }

    /// Notes that the channels of open job `job` are shown as they arrive in `source`.
    pub fn show_in(&mut self, job: JobId, source: u64) {
        if let Some(Job {
            kind: JobKind::Open { shown_as, .. },
            ..
        }) = self.running.get_mut(&job)
        {
            *shown_as = Some(source);
        }
    }

    /// Whether a fit of a curve of source `source` is running.
    pub fn fitting_source(&self, source: u64) -> bool {
        self.running
            .values()
            .any(|j| matches!(&j.kind, JobKind::Fit(c) if c.source == source))
    }

    /// Whether source `id` is being analysed again (an open job will replace its curves).
    pub fn analysing(&self, id: u64) -> bool {
        self.analysis_of(id).is_some()
    }

    /// The open job analysing source `id` again (not the one showing it as it first
    /// arrives), if one runs: its curves done so far and its stage.
    pub fn analysis_of(&self, id: u64) -> Option<&Job> {
        self.running
            .values()
            .find(|j| matches!(&j.kind, JobKind::Open { replace, .. } if *replace == Some(id)))
    }

    /// Whether something shown is still being computed: an analysis, a fit or the
    /// bootstrap of a table (what exports wait for).
    pub fn computing(&self) -> bool {
        self.running.values().any(|j| {
            matches!(
                j.kind,
                JobKind::Open { .. } | JobKind::Fit(_) | JobKind::Bootstrap { .. }
            )
        })
    }

    /// Whether a fit of `id` is running.
    pub fn fitting(&self, id: CurveId) -> bool {
        self.running.values().any(|j| j.kind == JobKind::Fit(id))
    }

    /// Tracks a submitted job; an older job for the same thing is dropped, which cancels
    /// it (the worker has superseded it already).
    fn track(&mut self, handle: JobHandle, kind: JobKind, stage: &str) {
        // Only these share a slot with an older job of the same kind; opens, previews,
        // topics and exports each have a slot of their own and run side by side.
        if matches!(
            kind,
            JobKind::Fit(_) | JobKind::Bootstrap { .. } | JobKind::Spectra { .. }
        ) {
            self.running.retain(|_, j| j.kind != kind);
        }
        let job = Job {
            handle,
            kind,
            stage: stage.into(),
            fraction: 0.0,
            curves: 0,
        };
        self.running.insert(job.handle.id, job);
    }

    /// Opens a unit file, or imported data files, and analyses every run with the
    /// settings' estimator and grid, the unit changed by `adjust` first (the window's
    /// preprocessing over the unit's own).
    pub fn open(
        &mut self,
        what: Opening,
        mut open: OpenJob,
        adjust: impl FnOnce(&mut UnitSpec) + Send + 'static,
        settings: &Settings,
    ) {
        open.analysis = settings.analysis;
        let analysis = settings.analysis.options();
        match what {
            Opening::UnitFile(path) => self.run_open(open, jobs::open_unit(path, analysis, adjust)),
            Opening::Import(mut spec) => {
                adjust(&mut spec);
                self.run_open(open, jobs::open_spec(*spec, analysis));
            }
        }
    }

    /// Runs `job` as the open job `open` (its parts and result come back as `Part` and
    /// `Opened`); public for the benchmarks. A re-analysis of a source supersedes every
    /// open job of that source still running (they are cancelled, and what they would
    /// have sent is dropped): only the newest settings' results ever reach it.
    pub fn run_open(
        &mut self,
        open: OpenJob,
        job: impl FnOnce(&Context<OpenPart>) -> Result<LoadedUnit, WorkerError> + Send + 'static,
    ) {
        if let Some(id) = open.replace {
            self.retain(|kind| {
                !matches!(kind, JobKind::Open { replace, shown_as, .. }
                    if *replace == Some(id) || *shown_as == Some(id))
            });
        }
        static LOADS: AtomicU64 = AtomicU64::new(1);
        let slot = Slot::Load(LOADS.fetch_add(1, Ordering::Relaxed));
        let kind = JobKind::Open {
            paths: open.paths.clone(),
            replace: open.replace,
            shown_as: None,
        };
        let open = Arc::new(open);
        let part = open.clone();
        let handle = self.worker.submit_in_parts(
            slot,
            job,
            move |p| Message::Part(part.clone(), p),
            move |r| Message::Opened(open, r),
        );
        self.track(handle, kind, "queued");
    }

    /// Fits one curve by every method (the drawn one can then change without a re-fit).
    pub fn fit(&mut self, id: CurveId, curve: Arc<AllanVariance>, options: FitOptions) {
        let job = jobs::fit(curve, options, FitMethod::ALL.to_vec());
        let slot = Slot::Fit(id.source, id.run, id.channel);
        let handle = self
            .worker
            .submit(slot, job, move |r| Message::Fitted(id, options, r));
        self.track(handle, JobKind::Fit(id), "fitting");
    }

    /// Fits every curve of `s`, or (`missing`) those that have no fit and none running.
    pub fn fit_source(&mut self, s: &Source, options: FitOptions, missing: bool) {
        for run in 0..s.runs() {
            for channel in 0..s.channels() {
                let id = CurveId {
                    source: s.id,
                    channel,
                    run,
                };
                let wanted =
                    !missing || !(s.fits.contains_key(&(run, channel)) || self.fitting(id));
                if let Some(curve) = s.curve(run, channel)
                    && wanted
                {
                    self.fit(id, curve.clone(), options);
                }
            }
        }
    }

    /// The bootstrap uncertainties of the fits `wanted` (run, channel, method) of a source's
    /// curves; a newer job for the source supersedes this one.
    pub fn bootstrap(&mut self, source: u64, wanted: Vec<jobs::Bootstrap>, key: BootstrapKey) {
        let job = jobs::bootstrap(wanted, key.fit, key.replicates);
        let done = move |r| Message::Bootstrapped(source, key, r);
        let handle = self.worker.submit(Slot::Bootstrap(source), job, done);
        self.track(handle, JobKind::Bootstrap { source }, "bootstrap");
    }

    /// The spectra `s` still lacks, once its table is there (after the jobs asked for so
    /// far); none while a spectra job of it runs.
    pub fn spectra(&mut self, s: &Source) {
        let source = s.id;
        let lacking = s.unit.channels().any(|(c, _)| c.spectrum().is_none());
        let running = self
            .running
            .values()
            .any(|j| j.kind == JobKind::Spectra { source });
        if !lacking || running || s.report.is_none() || s.is_loading() {
            return;
        }
        let channels = s
            .unit
            .channels()
            .map(|(c, dt_s)| (c.clone(), dt_s))
            .collect();
        let done = move |r| Message::Spectra(source, r);
        let handle = self
            .worker
            .submit(Slot::Spectra(source), jobs::spectra(channels), done);
        self.track(handle, JobKind::Spectra { source }, "spectra");
    }

    /// Writes a file on the worker (`write` renders it and writes it atomically).
    pub fn export(
        &mut self,
        path: PathBuf,
        write: impl FnOnce() -> Result<(), WorkerError> + Send + 'static,
    ) {
        static EXPORTS: AtomicU64 = AtomicU64::new(1);
        let slot = Slot::Export(EXPORTS.fetch_add(1, Ordering::Relaxed));
        let done = {
            let path = path.clone();
            move |r| Message::Written(path, r)
        };
        let handle = self.worker.submit(slot, move |_| write(), done);
        self.track(handle, JobKind::Export { path }, "exporting");
    }
}
