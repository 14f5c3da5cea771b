//! What happens between frames: worker events drained into the state, and the commands
//! the last frame's widgets asked for, applied.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use allan_core::fit::{FitMethod, FitOptions};
use allan_core::report::ReportOptions;
use allan_core::{AnalysisOptions, SampleKind};
use allan_worker::jobs::{fit, open_files, open_unit, report};
use allan_worker::{Event, FileDefaults, LoadedUnit, Output, Slot, WorkerError};

use super::Command;
use super::state::{AppState, FitSettings, Job, JobKind, Notice, Source};

/// Recent files kept.
const RECENT: usize = 10;

impl AppState {
    /// Drains the worker and applies the pending commands.
    pub fn logic(&mut self) {
        for event in self.worker.poll() {
            self.on_event(event);
        }
        for command in std::mem::take(&mut self.commands) {
            self.apply(command);
        }
    }

    fn on_event(&mut self, event: Event) {
        let id = event.job();
        match event {
            Event::Progress {
                stage, fraction, ..
            } => {
                if let Some(j) = self.jobs.get_mut(&id) {
                    j.stage = stage;
                    j.fraction = fraction;
                }
            }
            Event::Done { output, .. } => {
                if let Some(job) = self.jobs.remove(&id) {
                    self.on_output(job.kind, job.fit, output);
                }
            }
            Event::Failed { error, .. } => {
                if let Some(job) = self.jobs.remove(&id) {
                    self.on_error(job.kind, job.fit, error);
                }
            }
            Event::Cancelled { .. } => {
                self.jobs.remove(&id);
            }
        }
    }

    fn on_output(&mut self, kind: JobKind, fit: FitSettings, output: Output) {
        match (kind, output) {
            (JobKind::Open(opened), Output::Unit(unit)) => self.add_source(opened, *unit),
            (
                JobKind::Fit {
                    source,
                    run,
                    channel,
                },
                Output::Fits(fits),
            ) => {
                if let Some(s) = self.source_mut(source) {
                    s.fits.insert((run, channel), Ok(fits));
                }
            }
            (JobKind::Report { source }, Output::Report(r)) => {
                if let Some(s) = self.source_mut(source) {
                    s.report = Some(Ok(*r));
                    s.report_for = Some(fit);
                }
            }
            (kind, _) => self.errors.push(Notice {
                text: format!("internal error: unexpected result for {kind:?}"),
            }),
        }
    }

    fn on_error(&mut self, kind: JobKind, fit: FitSettings, error: WorkerError) {
        match kind {
            // A bad file: the error panel says why; what was open stays as it was.
            JobKind::Open(paths) => self.errors.push(Notice {
                text: format!("Could not open {}: {error}", names(&paths)),
            }),
            JobKind::Fit {
                source,
                run,
                channel,
            } => {
                if let Some(s) = self.source_mut(source) {
                    s.fits.insert((run, channel), Err(error.to_string()));
                }
            }
            JobKind::Report { source } => {
                if let Some(s) = self.source_mut(source) {
                    s.report = Some(Err(error.to_string()));
                    s.report_for = Some(fit);
                }
            }
        }
    }

    /// Adds an analysed unit (as a finished open job would) and fits it.
    pub fn add_loaded(&mut self, opened: Vec<PathBuf>, unit: LoadedUnit) {
        self.add_source(opened, unit);
    }

    /// Tracks an open job started elsewhere (its progress bar is drawn).
    pub fn track_open(&mut self, handle: allan_worker::JobHandle, opened: Vec<PathBuf>) {
        self.track(handle, JobKind::Open(opened), "queued");
    }

    fn add_source(&mut self, opened: Vec<PathBuf>, unit: LoadedUnit) {
        let id = self.next_source;
        self.next_source += 1;
        let channels = unit.spec.channels.len();
        let runs = unit.runs.len();
        // The first channel of the first unit is shown; others start hidden.
        let first = self.sources.is_empty();
        let visible = (0..channels).map(|c| vec![first && c == 0; runs]).collect();
        for p in &opened {
            self.settings.recent.retain(|r| r != p);
            self.settings.recent.insert(0, p.clone());
        }
        self.settings.recent.truncate(RECENT);
        if self.selected.is_none() {
            self.selected = Some((id, 0, 0));
        }
        self.sources.push(Source {
            id,
            opened,
            unit: Arc::new(unit),
            visible,
            fits: Default::default(),
            report: None,
            report_for: None,
        });
        self.refit(Some(id));
    }

    pub fn apply(&mut self, command: Command) {
        match command {
            Command::Open(paths) => self.open(paths),
            Command::Refit => self.refit(None),
            Command::SetMethod(m) => {
                self.settings.fit.method = m.as_str().to_string();
                // The drawn fits exist for every method; the table compares another pair.
                self.refit_reports();
            }
            Command::Close(id) => {
                self.sources.retain(|s| s.id != id);
                self.jobs.retain(|_, j| match &j.kind {
                    JobKind::Fit { source, .. } | JobKind::Report { source } => *source != id,
                    JobKind::Open(_) => true,
                });
            }
            Command::DismissError(i) => {
                if i < self.errors.len() {
                    self.errors.remove(i);
                }
            }
            Command::ExportTable { path, markdown } => self.export_table(&path, markdown),
            Command::ExportPlot(path) => self.plot_png = Some(path),
            Command::SaveSession(path) => self.save_session(&path),
        }
    }

    /// Opens files: each unit file (`.toml`) as a unit, a session file (`.json`) as the
    /// files it lists, the data files together as the runs of one unit.
    pub fn open(&mut self, paths: Vec<PathBuf>) {
        let analysis = AnalysisOptions::default();
        let mut data = Vec::new();
        for p in paths {
            match p.extension().and_then(|e| e.to_str()) {
                Some(e) if e.eq_ignore_ascii_case("toml") => {
                    let job = open_unit(p.clone(), analysis.clone());
                    self.submit_open(vec![p], job);
                }
                Some(e) if e.eq_ignore_ascii_case("json") => {
                    match super::export::read_session(&p) {
                        Ok(groups) => groups.into_iter().for_each(|g| self.open(g)),
                        Err(e) => self.errors.push(Notice { text: e }),
                    }
                }
                _ => data.push(p),
            }
        }
        if !data.is_empty() {
            let unit = match self.settings.file_unit.parse() {
                Ok(u) => u,
                Err(e) => {
                    self.errors.push(Notice {
                        text: format!("Settings: {e}"),
                    });
                    return;
                }
            };
            let defaults = FileDefaults {
                dt_s: (self.settings.file_dt_s > 0.0).then_some(self.settings.file_dt_s),
                unit,
                input: SampleKind::Increments,
            };
            let job = open_files(data.clone(), defaults, analysis);
            self.submit_open(data, job);
        }
    }

    fn submit_open(
        &mut self,
        opened: Vec<PathBuf>,
        job: impl FnOnce(&allan_worker::Context) -> Result<Output, WorkerError> + Send + 'static,
    ) {
        static LOADS: AtomicU64 = AtomicU64::new(1);
        let slot = Slot::Load(LOADS.fetch_add(1, Ordering::Relaxed));
        let handle = self.worker.submit(slot, job);
        self.track_open(handle, opened);
    }

    fn fit_options(&self) -> FitOptions {
        let f = &self.settings.fit;
        FitOptions {
            method: f.method(),
            terms: f.terms(),
            max_error: f.max_error,
            tau_range: f.tau_range,
        }
    }

    /// Re-fits every curve of `only` (or of every source) with the current settings, and
    /// rebuilds their report tables. Each job supersedes the curve's older one.
    pub fn refit(&mut self, only: Option<u64>) {
        let options = self.fit_options();
        let mut submitted = Vec::new();
        for s in self
            .sources
            .iter()
            .filter(|s| only.is_none_or(|o| o == s.id))
        {
            for (r, run) in s.unit.runs.iter().enumerate() {
                for (c, ch) in run.channels.iter().enumerate() {
                    let job = fit(ch.curve.clone(), options, FitMethod::ALL.to_vec());
                    let handle = self.worker.submit(Slot::Fit(s.id, r, c), job);
                    submitted.push((handle, s.id, r, c));
                }
            }
        }
        for (handle, source, run, channel) in submitted {
            let kind = JobKind::Fit {
                source,
                run,
                channel,
            };
            self.track(handle, kind, "fitting");
        }
        self.refit_reports_of(only);
    }

    fn refit_reports(&mut self) {
        self.refit_reports_of(None);
    }

    fn refit_reports_of(&mut self, only: Option<u64>) {
        let f = &self.settings.fit;
        let options = ReportOptions {
            fit: self.fit_options(),
            methods: vec![f.method(), f.other_method()],
            bootstrap: self.settings.bootstrap,
            ..Default::default()
        };
        let mut submitted = Vec::new();
        for s in self
            .sources
            .iter()
            .filter(|s| only.is_none_or(|o| o == s.id))
        {
            let job = report(s.unit.clone(), options.clone());
            submitted.push((self.worker.submit(Slot::Report(s.id), job), s.id));
        }
        for (handle, source) in submitted {
            self.track(handle, JobKind::Report { source }, "report");
        }
    }

    /// Tracks a submitted job; an older job of the same kind is dropped, which cancels it
    /// (the worker has superseded it already).
    fn track(&mut self, handle: allan_worker::JobHandle, kind: JobKind, stage: &str) {
        self.jobs.retain(|_, j| j.kind != kind);
        self.jobs.insert(
            handle.id,
            Job {
                handle,
                kind,
                fit: self.settings.fit.clone(),
                stage: stage.into(),
                fraction: 0.0,
            },
        );
    }
}

/// The file names of `paths`, for messages.
pub fn names(paths: &[PathBuf]) -> String {
    paths
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
