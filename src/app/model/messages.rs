//! The worker's messages taken into the model, called on by [`Model::poll`]: each job's
//! part or result (opens, previews, topics, fits, bootstrap, spectra, stationarity,
//! exports, the steps of followed recordings).

use super::*;

impl Model {
    /// A job's part or result (`shown_as`: the source an open job shows its unit in).
    pub(super) fn on_message(&mut self, job: JobId, shown_as: Option<u64>, message: Message) {
        match message {
            Message::Part(open, part) => self.on_part(job, &open, shown_as, part),
            Message::Opened(open, Ok(unit)) => {
                let mut open = Arc::unwrap_or_clone(open);
                if open.analysis != self.settings.analysis {
                    // Analysed with settings changed since (a new unit that was not a
                    // source yet when they changed): analysed again, never shown as theirs.
                    let steps = std::mem::take(&mut open.steps);
                    let replace = open.replace.or(shown_as);
                    return self.submit_open(open.paths, replace, open.import, steps);
                }
                // This job showed the unit as it arrived: its fits are of these curves.
                let arrived = open.replace.is_none() && shown_as.is_some();
                open.replace = open.replace.or(shown_as);
                self.add_opened(open, unit, arrived);
            }
            Message::Opened(open, Err(e)) => {
                // A bad file: the error panel says why; the channels shown as they arrived
                // go (never a part shown as the whole); what was open stays as it was.
                self.errors.push(open_error(&open.paths, &e));
                if let Some(id) = shown_as {
                    self.apply(Command::Close(id));
                }
            }
            Message::Previewed(job, result) => {
                self.next_source += 1;
                let remembered = &self.settings.imports;
                let errors = import::on_previews(
                    &mut self.import,
                    self.next_source,
                    job,
                    result,
                    remembered,
                );
                self.errors.extend(errors);
            }
            Message::Topics(paths, Ok(lists)) => {
                self.next_source += 1;
                self.bag = bags::request(self.next_source, paths, lists, &mut self.errors)
                    .or(self.bag.take());
            }
            Message::Topics(paths, Err(e)) => {
                self.errors.push(open_error(&paths, &e));
            }
            Message::Written(path, result) => {
                self.written(&path, result.map_err(|e| e.to_string()));
            }
            Message::Followed(id, result) => self.on_followed(id, result),
            Message::Fitted(c, options, result) => {
                if let Some(s) = self.source_mut(c.source) {
                    let fits = result.map(|f| MethodFits::from_fits(f, options));
                    s.fits
                        .insert((c.run, c.channel), fits.map_err(|e| e.to_string()));
                }
                self.follow_targets(c);
                // The table's values as soon as the unit's last fit is in.
                self.rebuild_reports(Some(c.source));
            }
            // A unit re-analysed while its old spectra were made may lack its own.
            Message::Spectra(source, Ok(())) => {
                if let Some(s) = self.sources.iter().find(|s| s.id == source) {
                    self.jobs.spectra(s);
                }
            }
            Message::Spectra(source, Err(e)) => {
                // Each channel left without its spectrum says why (never asked again).
                if let Some(s) = self.source(source) {
                    let line = format!("Spectra of {}: {e}", s.name());
                    let e = std::sync::Arc::new(e);
                    for (c, _) in s.unit.channels() {
                        let _ = c
                            .spectrum
                            .set(Err(allan_worker::SpectrumFailure::Job(e.clone())));
                    }
                    self.errors.push(line);
                }
            }
            Message::Stationarity(_, Ok(())) => {}
            Message::Stationarity(_, Err(e)) => {
                self.errors
                    .push(format!("Stationarity of the chosen run: {e}"));
            }
            Message::Bootstrapped(source, key, result) => {
                if let Some(s) = self.sources.iter_mut().find(|s| s.id == source) {
                    table::on_uncertainties(s, key, result, &mut self.jobs, &self.settings);
                }
            }
        }
    }
}
