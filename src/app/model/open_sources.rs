//! The opening of sources, called on by [`Model::apply`] and [`Model::poll`]: files sorted
//! into units, sessions, bags and data files, the open job submitted (a source re-analysed
//! keeps its id), and each analysed part and unit taken in as it arrives.

use super::*;

impl Model {
    /// Opens files: each unit file as a unit, a session file with its settings and
    /// sources, the data files through the import dialog (as the runs of one unit; a
    /// file that cannot be read is listed, the others stay), bags through the bag dialog.
    pub(super) fn open(&mut self, paths: Vec<PathBuf>) {
        let sorted = opening::sort(paths);
        // Sessions first: the unit files opened with them take their settings.
        for p in sorted.sessions {
            match session::read_session(&p) {
                Ok(session) => {
                    session.settings.apply_to(&mut self.settings);
                    for s in session.sources {
                        self.submit_open(s.files, None, s.import, s.steps);
                    }
                }
                Err(e) => self.errors.push(e),
            }
        }
        for p in sorted.units {
            // Opened again: analysed in its place, with the steps it had.
            let steps = self
                .opened_as(std::slice::from_ref(&p), false)
                .and_then(|id| self.source(id))
                .map(|s| s.steps.clone())
                .unwrap_or_default();
            self.submit_open(vec![p], None, None, steps);
        }
        if !sorted.data.is_empty() {
            self.jobs.preview(sorted.data, None, None);
        }
        if !sorted.bags.is_empty() {
            self.jobs.topics(sorted.bags);
        }
    }

    /// The source that has `paths` open (opening them again re-analyses it in place).
    pub(super) fn opened_as(&self, paths: &[PathBuf], as_read: bool) -> Option<u64> {
        self.sources
            .iter()
            .find(|s| s.opened == paths && s.steps.as_read == as_read)
            .map(|s| s.id)
    }

    /// Opens a unit file, bags, or imported files (`import`), with the window's `steps`
    /// over their own preprocessing; files already open are re-analysed in their place.
    pub(super) fn submit_open(
        &mut self,
        paths: Vec<PathBuf>,
        replace: Option<u64>,
        import: Option<ImportSpec>,
        steps: WindowSteps,
    ) {
        let adjust = match steps.adjuster() {
            Ok(a) => a,
            Err(e) => {
                self.errors
                    .push(format!("Preprocessing of {}: {e}", names(&paths)));
                return;
            }
        };
        match opening::of(&paths, import.as_ref()) {
            Ok(what) => {
                // (A unit overlaid as read opens the same files beside it.)
                let replace = replace.or_else(|| self.opened_as(&paths, steps.as_read));
                let open = OpenJob {
                    paths,
                    replace,
                    import,
                    steps,
                    analysis: self.settings.analysis,
                };
                self.jobs.open(what, open, adjust, &self.settings);
            }
            Err(e) => self.errors.push(e),
        }
    }

    /// A part of a running open job's result. Only a new unit is shown in parts (as soon
    /// as it is read, each channel drawn and fitted as it is analysed): a re-analysis
    /// replaces what is shown when it is complete.
    pub(super) fn on_part(
        &mut self,
        job: JobId,
        open: &OpenJob,
        shown_as: Option<u64>,
        part: OpenPart,
    ) {
        if open.replace.is_some() {
            return;
        }
        match (shown_as, part) {
            (None, OpenPart::Started(spec)) => {
                let id = self.take_source_id();
                let (channels, runs) = (spec.channels.len(), spec.runs.len());
                let visible = Source::first_shown(channels, runs);
                self.select_first(id, channels, runs);
                let (paths, import) = (open.paths.clone(), open.import.clone());
                let mut source = Source::loading(id, paths, *spec, visible, import, open.analysis);
                source.steps = open.steps.clone();
                self.sources.push(source);
                self.jobs.show_in(job, id);
            }
            (Some(id), OpenPart::Channel { run, channel, data }) => {
                let curve = data.curve.clone();
                if let Some(s) = self.source_mut(id) {
                    s.arrived(run, channel, data);
                    let cid = CurveId {
                        source: id,
                        channel,
                        run,
                    };
                    self.jobs.fit(cid, curve, self.settings.fit);
                }
            }
            _ => {}
        }
    }

    /// Adds an analysed unit (as a followed recording's step does) and fits it; `replace`
    /// puts it in the place of that source, keeping its id and what was shown (and, for
    /// the unit shown while it arrived, the fits and table it has already). Its curves are
    /// taken as made with the analysis in force.
    pub fn add_source(
        &mut self,
        opened: Vec<PathBuf>,
        unit: LoadedUnit,
        replace: Option<u64>,
        import: Option<ImportSpec>,
        steps: WindowSteps,
    ) {
        let arrived = replace
            .and_then(|id| self.source(id))
            .is_some_and(Source::is_loading);
        let open = OpenJob {
            paths: opened,
            replace,
            import,
            steps,
            analysis: self.settings.analysis,
        };
        self.add_opened(open, unit, arrived);
    }

    /// Adds the unit an open job analysed, labelled with the analysis it was made with;
    /// `arrived`: this very job showed its channels as they arrived (its fits and table
    /// are taken over; a re-analysis's never are).
    pub(super) fn add_opened(&mut self, open: OpenJob, unit: LoadedUnit, arrived: bool) {
        let OpenJob {
            paths: opened,
            replace,
            import,
            steps,
            analysis,
        } = open;
        let (channels, runs) = (unit.spec.channels.len(), unit.runs.len());
        let old = replace.and_then(|id| self.sources.iter().position(|s| s.id == id));
        let id = match old {
            Some(i) => self.sources[i].id,
            None => self.take_source_id(),
        };
        // What was shown stays; else the first channel of the first unit is shown.
        let visible = match old {
            Some(i) if self.sources[i].visible.len() == channels => self.sources[i].visible.clone(),
            _ => Source::first_shown(channels, runs),
        };
        self.settings.note_recent(&opened);
        self.select_first(id, channels, runs);
        let mut source = Source::new(id, opened, unit, visible, import, analysis);
        source.steps = steps;
        // The fits made while the channels arrived are of these very curves.
        let arrived = arrived && old.is_some();
        if arrived && let Some(i) = old {
            source.take_arrived(&mut self.sources[i]);
        }
        // The old unit's spectra are of curves no longer shown.
        self.jobs.drop_spectra(id);
        match old {
            Some(i) => self.sources[i] = source,
            None => self.sources.push(source),
        }
        if arrived {
            if let Some(s) = self.sources.iter().find(|s| s.id == id) {
                self.jobs.fit_source(s, self.settings.fit, true);
            }
            self.rebuild_reports(Some(id));
        } else {
            self.refit(Some(id));
        }
    }

    /// Analyses source `id` again by `job`, as a re-analysis with the settings in force
    /// does (for the tests of superseded analyses, and the benchmarks).
    pub fn reanalyse_by(
        &mut self,
        id: u64,
        job: impl FnOnce(&Context<OpenPart>) -> Result<LoadedUnit, WorkerError> + Send + 'static,
    ) {
        let Some(s) = self.source(id) else {
            return;
        };
        let open = OpenJob {
            paths: s.opened.clone(),
            replace: Some(id),
            import: s.import.clone(),
            steps: s.steps.clone(),
            analysis: self.settings.analysis,
        };
        self.jobs.run_open(open, job);
    }

    pub(super) fn take_source_id(&mut self) -> u64 {
        self.next_source += 1;
        self.next_source - 1
    }

    /// Chooses the first curve of source `id` when none is chosen.
    pub(super) fn select_first(&mut self, id: u64, channels: usize, runs: usize) {
        if self.selected.is_none() && channels > 0 && runs > 0 {
            self.selected = Some(CurveId {
                source: id,
                channel: 0,
                run: 0,
            });
        }
    }
}
