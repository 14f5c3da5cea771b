//! The model: open sources, running jobs, errors, settings. Panels read it and never
//! change it: it changes in [`Model::apply`] (commands) and [`Model::poll`] (worker
//! events), both here, and in the few calls the frame makes on it (`tick`: follow steps
//! and waiting exports due; `export`; `run_open`, `set_wake`). The files beside this one hold what these call on: the longer arms of `apply`
//! (`apply`), the opening of sources and their arrival (`open_sources`, the rest of
//! `Model`'s `impl`), the worker's messages taken in (`messages`), recordings followed as
//! they grow (`follow`), the jobs (`jobs`), what opening files asks for (`opening`), a
//! source and its table (`source`, `table`), the dialogs' requests (`import`, `bags`),
//! settings and sessions.

mod apply;
pub(crate) mod bags;
pub mod command;
pub mod follow;
mod follow_targets;
pub(crate) mod import;
pub(crate) mod import_carry;
pub mod import_spec;
pub(crate) mod jobs;
pub mod keys;
mod messages;
mod open_sources;
pub(crate) mod opening;
pub mod rate;
pub mod session;
pub mod settings;
pub mod source;
pub mod steps;
pub(crate) mod table;

use std::path::{Path, PathBuf};

use std::sync::Arc;

use allan_worker::{Context, JobId, LoadedUnit, OpenPart, WorkerError};

use crate::app::model::bags::BagRequest;
use crate::app::model::command::{Command, Effect};
use crate::app::model::import::ImportRequest;
use crate::app::model::import_spec::ImportSpec;
use crate::app::model::jobs::{Arrival, Jobs, Message, OpenJob, Render};
use crate::app::model::keys::CurveId;
use crate::app::model::keys::ReportKey;
use crate::app::model::opening::{names, open_error};
use crate::app::model::settings::Settings;
use crate::app::model::source::{MethodFits, Source};
use crate::app::model::steps::WindowSteps;

/// Everything the window shows.
pub struct Model {
    pub settings: Settings,
    pub sources: Vec<Source>,
    pub jobs: Jobs,
    /// The error panel.
    pub errors: Vec<String>,
    /// A status line (exports written and the like).
    pub status: String,
    /// The curve the term lines, tangents and raw view belong to.
    pub selected: Option<CurveId>,
    /// Data files waiting for the import dialog.
    pub import: Option<ImportRequest>,
    /// Bags waiting for the bag dialog's choice of topic.
    pub bag: Option<BagRequest>,
    /// The recordings followed as they grow, by source.
    pub follows: follow::Follows,
    next_source: u64,
}

impl Model {
    pub fn new(settings: Settings) -> Self {
        Self {
            settings,
            sources: Vec::new(),
            jobs: Jobs::default(),
            errors: Vec::new(),
            status: String::new(),
            selected: None,
            import: None,
            bag: None,
            follows: follow::Follows::new(),
            next_source: 1,
        }
    }

    /// Calls `wake` whenever the worker has news (the window repaints).
    pub fn set_wake(&mut self, wake: impl Fn() + Send + Sync + 'static) {
        self.jobs.set_wake(wake);
    }

    pub fn busy(&self) -> bool {
        !self.jobs.is_empty()
    }

    /// The unit of the chosen curve, else the first one opened (what the exports of one
    /// unit write).
    pub fn chosen_source(&self) -> Option<&Source> {
        self.selected
            .and_then(|c| self.source(c.source))
            .or_else(|| self.sources.first())
    }

    pub fn source(&self, id: u64) -> Option<&Source> {
        self.sources.iter().find(|s| s.id == id)
    }

    fn source_mut(&mut self, id: u64) -> Option<&mut Source> {
        self.sources.iter_mut().find(|s| s.id == id)
    }

    /// What the report tables must have been computed for to be current.
    pub fn report_key(&self) -> ReportKey {
        ReportKey::of(&self.settings)
    }

    /// Rebuilds the tables of every source (or of `only`) whose curves are all fitted
    /// (`table::assemble`); once a table is there (and its bootstrap asked for), the
    /// spectra its unit still lacks.
    fn rebuild_reports(&mut self, only: Option<u64>) {
        for s in &mut self.sources {
            if only.is_none_or(|o| o == s.id) {
                let fitting = self.jobs.fitting_source(s.id);
                table::assemble(s, fitting, &mut self.jobs, &self.settings);
                self.jobs.spectra(s);
            }
        }
    }

    /// Every file opened (exports never overwrite them).
    pub fn inputs(&self) -> Vec<PathBuf> {
        self.sources.iter().flat_map(Source::files).collect()
    }

    /// Drains the worker's events into the model.
    pub fn poll(&mut self) {
        while let Some(Arrival {
            job,
            shown_as,
            message,
        }) = self.jobs.next()
        {
            self.on_message(job, shown_as, message);
        }
    }

    /// Changes the model as `command` asks: a setting kept (and what it asks for done), or
    /// the command's own change (the longer ones in `apply.rs`).
    pub fn apply(&mut self, command: Command) {
        if let Some(effect) = command.apply_to(&mut self.settings) {
            return self.follow(effect);
        }
        match command {
            Command::Open(paths) => self.open(paths),
            Command::Close(id) => self.close(id),
            Command::SetVisible(changes) => self.set_visible(changes),
            Command::Select(c) => self.selected = Some(c),
            Command::CancelJob(id) => self.cancel_job(id),
            Command::DismissError(i) => self.dismiss_error(i),
            Command::Status(s) => self.status = s,
            Command::Import { spec, replace } => self.import_files(spec, replace),
            Command::CancelImport => self.import = None,
            Command::FollowFile(path) => self.jobs.preview_follow(path),
            Command::Follow(spec) => self.follow_import(spec),
            Command::StopFollowing(id) => self.stop_following(id),
            Command::SetTargets(text) => {
                self.settings.follow_targets = text;
                self.retarget();
            }
            Command::Reopen(s) => self.submit_open(s.files, None, s.import, s.steps),
            Command::Stationarity(id) => self.stationarity(id),
            Command::SetSteps { source, typed, off } => self.set_steps(source, typed, off),
            Command::OverlayAsRead(source) => self.overlay_as_read(source),
            Command::RereadImport {
                request,
                files,
                text,
            } => self.reread_import(request, files, text),
            Command::EditImport(id) => self.edit_import(id),
            Command::OpenBags { paths, topic } => self.open_bags(paths, topic),
            Command::CancelBags => self.bag = None,
            // Taken by the window before the model sees them: every export is gathered
            // there and written on the worker (`crate::app::export`), the writes come back
            // as `Message::Written`; a file dialog is the window's.
            Command::ExportTable { .. }
            | Command::ExportCurves(_)
            | Command::ExportSpectrum(_)
            | Command::SaveSession(_)
            | Command::SaveUnitFile { .. }
            | Command::ExportPlot(_)
            | Command::ExportReport(_)
            | Command::ExportImuConfig(_)
            | Command::ChooseUnitFile(_) => {}
            // Applied to the settings above.
            Command::SetFit(_)
            | Command::SetMethod(_)
            | Command::SetBootstrap(_)
            | Command::SetBiasJudge(_)
            | Command::SetAnalysis(_)
            | Command::SetPlot(_)
            | Command::SetFileDefaults { .. }
            | Command::SetDecimalComma(_)
            | Command::SetView(_)
            | Command::ToggleTheme
            | Command::SetFigure(_)
            | Command::SetVio(_) => {}
        }
    }

    /// Does what a changed setting asks for.
    fn follow(&mut self, effect: Effect) {
        match effect {
            Effect::Nothing => {}
            Effect::Refit => self.refit(None),
            Effect::Retable => self.rebuild_reports(None),
            Effect::Reanalyse => {
                // A followed unit is followed again from its start with the new analysis.
                let followed: Vec<u64> = self.follows.keys().copied().collect();
                for id in followed {
                    self.refollow(id);
                }
                let all: Vec<(u64, Vec<PathBuf>, Option<ImportSpec>, WindowSteps)> = self
                    .sources
                    .iter()
                    .filter(|s| !self.follows.contains_key(&s.id))
                    .map(|s| (s.id, s.opened.clone(), s.import.clone(), s.steps.clone()))
                    .collect();
                for (id, opened, import, steps) in all {
                    self.submit_open(opened, Some(id), import, steps);
                }
            }
        }
    }

    /// Renders on the worker and writes the bytes to `path` atomically (never over an
    /// opened input): what a file needs is gathered from the model on the UI thread
    /// (`crate::app::export`), the slow part runs as a job, and the result comes back as
    /// `Message::Written`; an error in gathering is reported at once.
    pub fn export(&mut self, path: PathBuf, render: Result<Render, String>) {
        let render = match render {
            Ok(r) => r,
            Err(e) => return self.written(&path, Err(e)),
        };
        let (target, inputs) = (path.clone(), self.inputs());
        self.jobs.export(path, move || {
            let bytes = render().map_err(|e| WorkerError::caller(None, e))?;
            allan_report::write_atomic(&target, &bytes, &inputs)
                .map_err(|e| WorkerError::caller(Some(target.clone()), e))
        });
    }

    fn written(&mut self, path: &Path, result: Result<(), String>) {
        match result {
            Ok(()) => self.status = format!("wrote {}", path.display()),
            Err(e) => self
                .errors
                .push(format!("Export to {}: {e}", path.display())),
        }
    }

    /// Runs `job` as the opening of `paths` (the benchmarks' own open job).
    pub fn run_open(
        &mut self,
        paths: Vec<PathBuf>,
        job: impl FnOnce(&Context<OpenPart>) -> Result<LoadedUnit, WorkerError> + Send + 'static,
    ) {
        let open = OpenJob {
            paths,
            replace: None,
            import: None,
            steps: WindowSteps::default(),
            analysis: self.settings.analysis,
        };
        self.jobs.run_open(open, job);
    }

    /// Re-fits every curve of `only` (or of every source) and rebuilds their tables.
    fn refit(&mut self, only: Option<u64>) {
        for s in self
            .sources
            .iter()
            .filter(|s| only.is_none_or(|o| o == s.id))
        {
            self.jobs.fit_source(s, self.settings.fit, false);
        }
        self.rebuild_reports(only);
    }
}
