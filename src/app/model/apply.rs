//! The longer arms of [`Model::apply`], one method a command: closing a source, showing
//! curves, cancelling a job, the import dialog's and the bag dialog's choices taken, a
//! source analysed again with other steps.

use std::path::PathBuf;

use allan_core::load::TextOptions;
use allan_core::preprocess::{Step, StepsText};
use allan_worker::JobId;

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::model::import;
use crate::app::model::import_spec::ImportSpec;
use crate::app::model::jobs::{JobKind, OpenJob};
use crate::app::model::keys::CurveId;
use crate::app::model::opening::{self, names};
use crate::app::model::steps::WindowSteps;

impl Model {
    /// Closes source `id`: its following, its jobs and its curves go, and the selection
    /// when it was one of them.
    pub(super) fn close(&mut self, id: u64) {
        self.follows.remove(&id);
        self.jobs.stop_following(id);
        self.sources.retain(|s| s.id != id);
        self.jobs.drop_source(id);
        if self.selected.is_some_and(|c| c.source == id) {
            self.selected = None;
        }
    }

    /// Shows or hides each curve of `changes`.
    pub(super) fn set_visible(&mut self, changes: Vec<(CurveId, bool)>) {
        for (c, on) in changes {
            if let Some(s) = self.source_mut(c.source) {
                s.show(c.channel, c.run, on);
            }
        }
    }

    /// Cancels job `id`; a load cancelled takes the source it showed with it.
    pub(super) fn cancel_job(&mut self, id: JobId) {
        if let Some(JobKind::Open {
            paths, shown_as, ..
        }) = self.jobs.cancel(id)
        {
            // Never a part of a unit shown as the whole.
            if let Some(s) = shown_as {
                self.apply(Command::Close(s));
            }
            self.status = format!("cancelled: {}", names(&paths));
        }
    }

    /// Removes error `i` from the error panel (if it is still there).
    pub(super) fn dismiss_error(&mut self, i: usize) {
        if i < self.errors.len() {
            self.errors.remove(i);
        }
    }

    /// Closes the import dialog, its choices `spec` remembered for files like the first
    /// it previewed.
    fn remember_import(&mut self, spec: &ImportSpec) {
        if let Some(first) = self
            .import
            .take()
            .and_then(|r| r.previews.into_iter().next())
        {
            import::remember(&mut self.settings.imports, &first, spec);
        }
    }

    /// Opens data files as the import dialog set them up (`replace`: the source analysed
    /// again in its place).
    pub(super) fn import_files(&mut self, spec: ImportSpec, replace: Option<u64>) {
        self.remember_import(&spec);
        // The dialog's steps are the unit's now (it was shown those in force):
        // nothing typed over them.
        let steps = replace
            .and_then(|id| self.source(id))
            .map(|s| WindowSteps {
                as_read: s.steps.as_read,
                ..WindowSteps::default()
            })
            .unwrap_or_default();
        self.submit_open(spec.files.clone(), replace, Some(spec), steps);
    }

    /// Follows a recording as the import dialog set it up.
    pub(super) fn follow_import(&mut self, spec: ImportSpec) {
        self.remember_import(&spec);
        self.start_following(spec);
    }

    /// Computes the stationarity of curve `id`'s run (if its source is open).
    pub(super) fn stationarity(&mut self, id: CurveId) {
        if let Some(i) = self.sources.iter().position(|s| s.id == id.source) {
            self.jobs.stationarity(&self.sources[i], id);
        }
    }

    /// Analyses `source` again in its place with the steps `typed` over its own and those
    /// `off` taken out.
    pub(super) fn set_steps(&mut self, source: u64, typed: StepsText, off: Vec<Step>) {
        if let Some(s) = self.source(source) {
            let (opened, import) = (s.opened.clone(), s.import.clone());
            let steps = WindowSteps {
                typed,
                off,
                ..s.steps.clone()
            };
            self.submit_open(opened, Some(source), import, steps);
        }
    }

    /// Opens `source`'s files again beside it, as read (none of the unit file's steps).
    pub(super) fn overlay_as_read(&mut self, source: u64) {
        if let Some(s) = self.source(source) {
            let (opened, import) = (s.opened.clone(), s.import.clone());
            let steps = WindowSteps {
                as_read: true,
                ..WindowSteps::default()
            };
            self.submit_open(opened, None, import, steps);
        }
    }

    /// Reads the import dialog's `files` again with the layout `text` (a growing file when
    /// the dialog is one to follow).
    pub(super) fn reread_import(&mut self, request: u64, files: Vec<PathBuf>, text: TextOptions) {
        let growing = self.import.as_ref().is_some_and(|r| r.follow);
        self.jobs.reread(request, files, text, growing);
    }

    /// Opens the import dialog on source `id`'s files and choices, with the steps in force.
    pub(super) fn edit_import(&mut self, id: u64) {
        let import = self.source(id).and_then(|s| {
            let mut spec = s.import.clone()?;
            // Steps typed in the panel since: the dialog shows those in force.
            if !s.steps.typed.is_empty() || !s.steps.off.is_empty() {
                spec.preprocess = StepsText::of(&s.unit.spec.preprocess).unwrap_or_default();
            }
            Some(spec)
        });
        if let Some(spec) = import {
            self.jobs.preview(spec.files.clone(), Some(id), Some(spec));
        }
    }

    /// Opens bags as the runs of one IMU unit reading `topic` (in the place of the unit
    /// of the same bags, if open); the bag dialog closes.
    pub(super) fn open_bags(&mut self, paths: Vec<PathBuf>, topic: String) {
        self.bag = None;
        let replace = self.opened_as(&paths, false);
        let open = OpenJob {
            replace,
            import: None,
            paths,
            steps: WindowSteps::default(),
            analysis: self.settings.analysis,
        };
        let bags = opening::bags(&open.paths, Some(topic));
        self.jobs.open(bags, open, |_| {}, &self.settings);
    }
}
