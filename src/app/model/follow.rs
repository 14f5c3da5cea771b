//! Recordings followed while a logger writes them (File > Follow a recording…): the one
//! run of a unit read where it has grown every [`FOLLOW_EVERY`], its curves replaced in
//! place (what is shown, its fits and its table stay until the new ones are in: nothing
//! flickers, nothing moves), each channel's targets predicted from its fit. Stopping
//! analyses every whole row written by then once more, as a batch (what opening the file
//! cut at its last whole line gives).

use std::collections::HashMap;
use std::time::{Duration, Instant};

use allan_core::fit::FitMethod;
use allan_core::plan::TargetStatus;
use allan_core::{Term, TermSet};
use allan_worker::follow::{FollowStatus, Follower, SharedFollower};

use super::*;

/// How often a followed recording is looked at.
pub const FOLLOW_EVERY: Duration = Duration::from_secs(2);

/// How often once it has not grown for three looks (it is followed again at
/// [`FOLLOW_EVERY`] as soon as it grows).
pub const FOLLOW_IDLE_EVERY: Duration = Duration::from_secs(10);

/// Growth of the record after which a followed unit's spectra and bootstrap uncertainties
/// are made again (till then those of the shorter record are shown, said so in the panel).
pub const REMAKE_GROWTH: f64 = 0.1;

/// A followed recording.
#[derive(Debug)]
pub struct Followed {
    pub follower: SharedFollower,
    /// When the next step is due.
    next: Instant,
    /// A step is in flight.
    stepping: bool,
    /// The last step that brought samples.
    pub status: Option<FollowStatus>,
    /// When the file last grew (or following began).
    pub last_growth: Instant,
    /// The record length the spectra and uncertainties shown were made on.
    pub remade_at: usize,
    /// Each channel's targets, from its MPO fit (empty until fitted) without the terms it
    /// does not resolve.
    pub targets: HashMap<usize, Vec<TargetStatus>>,
    /// Each channel's terms left out of the fit its targets come from (fitted, but they
    /// dominate no point).
    pub unresolved: HashMap<usize, TermSet>,
    /// Each channel's last fitted curve's variances and record length: a channel is
    /// fitted again only when its curve could fit otherwise
    /// ([`allan_core::follow::fit::moved`]); its fits stand till then.
    fitted_on: HashMap<usize, (Vec<f64>, usize)>,
}

/// Every followed recording, by source.
pub type Follows = HashMap<u64, Followed>;

impl Model {
    /// Follows the file of `spec` (one file, as the import dialog set it up) as a new unit.
    pub(super) fn start_following(&mut self, spec: ImportSpec) {
        let what = names(&spec.files);
        let started = spec.unit().and_then(|unit| {
            Follower::open(unit.clone(), &self.settings.analysis.options())
                .map(|f| (unit, f))
                .map_err(|e| e.to_string())
        });
        let (unit, follower) = match started {
            Ok(s) => s,
            Err(e) => {
                self.errors.push(format!("Could not follow {what}: {e}"));
                return;
            }
        };
        let id = self.take_source_id();
        let channels = unit.channels.len();
        let visible = Source::first_shown(channels, 1);
        self.select_first(id, channels, 1);
        let files = spec.files.clone();
        self.sources.push(Source::loading(
            id,
            files,
            unit,
            visible,
            Some(spec),
            self.settings.analysis,
        ));
        self.follows.insert(
            id,
            Followed {
                follower: follower.shared(),
                next: Instant::now(),
                stepping: false,
                status: None,
                last_growth: Instant::now(),
                remade_at: 0,
                targets: HashMap::new(),
                unresolved: HashMap::new(),
                fitted_on: HashMap::new(),
            },
        );
        self.status = format!("following {what}");
    }

    /// Stops following `id`; every whole row read is analysed once more, as a batch, in its
    /// place (what opening the file cut at its last whole line gives: a logger still
    /// writing leaves a half-written line).
    pub(super) fn stop_following(&mut self, id: u64) {
        let Some(f) = self.follows.remove(&id) else {
            return;
        };
        self.jobs.stop_following(id);
        if let Some(s) = self.source(id) {
            let open = OpenJob {
                paths: s.opened.clone(),
                replace: Some(id),
                import: s.import.clone(),
                steps: s.steps.clone(),
                analysis: self.settings.analysis,
            };
            self.status = format!(
                "no longer following {}: the rows read analysed as a whole",
                names(&open.paths)
            );
            let finish = allan_worker::follow::finish(f.follower, self.settings.analysis.options());
            self.jobs.run_open(open, finish);
        }
    }

    /// Follows `id` again from the file's start with the analysis settings now (they
    /// changed); what is shown stays until the first step is back.
    pub(super) fn refollow(&mut self, id: u64) {
        let Some(spec) = self.source(id).and_then(|s| s.import.clone()) else {
            return;
        };
        let opened = spec.unit().and_then(|unit| {
            Follower::open(unit, &self.settings.analysis.options()).map_err(|e| e.to_string())
        });
        self.jobs.stop_following(id);
        match (opened, self.follows.get_mut(&id)) {
            (Ok(follower), Some(f)) => {
                f.follower = follower.shared();
                f.stepping = false;
                f.next = Instant::now();
                f.remade_at = 0;
                f.fitted_on.clear();
            }
            (Err(e), _) => {
                self.follows.remove(&id);
                self.errors
                    .push(format!("No longer following {}: {e}", names(&spec.files)));
            }
            (Ok(_), None) => {}
        }
    }

    /// Starts the steps that are due; the time until the next one (the window wakes then).
    pub fn tick(&mut self, now: Instant) -> Option<Duration> {
        let mut due = Vec::new();
        let mut next: Option<Instant> = None;
        for (&id, f) in &mut self.follows {
            if f.stepping {
                continue;
            }
            if now >= f.next {
                f.stepping = true;
                due.push((id, f.follower.clone()));
            } else {
                next = Some(next.map_or(f.next, |n| n.min(f.next)));
            }
        }
        for (id, follower) in due {
            self.jobs.follow_step(id, follower);
        }
        next.map(|n| n.saturating_duration_since(now))
    }

    /// A step of followed source `id` is back.
    pub(super) fn on_followed(
        &mut self,
        id: u64,
        result: Result<Option<(LoadedUnit, FollowStatus)>, WorkerError>,
    ) {
        let Some(f) = self.follows.get_mut(&id) else {
            return; // no longer followed
        };
        f.stepping = false;
        // A file that has not grown for a while is looked at less often (each look wakes
        // the window for a frame): idle following costs next to nothing.
        let quiet = f.last_growth.elapsed() > 3 * FOLLOW_EVERY;
        f.next = Instant::now()
            + if quiet {
                FOLLOW_IDLE_EVERY
            } else {
                FOLLOW_EVERY
            };
        let (unit, status) = match result {
            Ok(Some(update)) => update,
            Ok(None) | Err(WorkerError::Cancelled) => return,
            Err(e) => {
                self.follows.remove(&id);
                let name = self
                    .source(id)
                    .map(|s| s.name().to_owned())
                    .unwrap_or_default();
                self.errors.push(format!(
                    "No longer following {name}: {e} (what was read before is shown)"
                ));
                return;
            }
        };
        for why in &status.restarts {
            self.errors
                .push(format!("{}: {why}", status.path.display()));
        }
        let restarted = !status.restarts.is_empty();
        let samples = status.samples;
        f.status = Some(status);
        f.last_growth = Instant::now();
        f.next = f.last_growth + FOLLOW_EVERY;
        let Some(i) = self.sources.iter().position(|s| s.id == id) else {
            return;
        };
        if self.sources[i].is_loading() {
            f.remade_at = samples;
            f.fitted_on = fitted_on(&unit, samples);
            let s = &self.sources[i];
            let (opened, import, steps) = (s.opened.clone(), s.import.clone(), s.steps.clone());
            self.add_source(opened, unit, Some(id), import, steps);
            return;
        }
        let remake = restarted
            || samples as f64 > f.remade_at as f64 * (1.0 + REMAKE_GROWTH)
            || samples < f.remade_at;
        if remake {
            f.remade_at = samples;
        }
        self.replace_followed(i, unit, remake, samples);
    }

    /// Puts the grown `unit` in the place of source `i`, keeping what is shown, its fits and
    /// table until the new ones are in, and (unless `remake`) its spectra and bootstrap
    /// uncertainties; then fits the new curves.
    fn replace_followed(&mut self, i: usize, mut unit: LoadedUnit, remake: bool, samples: usize) {
        let old = &mut self.sources[i];
        let same_shape = old.channels() == unit.spec.channels.len();
        if !remake && same_shape {
            for (k, c) in unit.runs[0].channels.iter_mut().enumerate() {
                if let Some(was) = old.channel_run(0, k) {
                    c.spectrum = was.spectrum.clone();
                }
            }
        }
        let visible = if same_shape {
            old.visible.clone()
        } else {
            Source::first_shown(unit.spec.channels.len(), 1)
        };
        let mut new = Source::new(
            old.id,
            old.opened.clone(),
            unit,
            visible,
            old.import.clone(),
            self.settings.analysis,
        );
        new.steps = old.steps.clone();
        new.take_arrived(old);
        if remake {
            new.uncertainties = Default::default();
            self.jobs.drop_spectra(new.id);
        }
        self.sources[i] = new;
        // Only the channels whose curve could fit otherwise are fitted again.
        let s = &self.sources[i];
        let Some(f) = self.follows.get_mut(&s.id) else {
            return;
        };
        if remake {
            f.fitted_on.clear();
        }
        for channel in 0..s.channels() {
            let Some(curve) = s.curve(0, channel) else {
                continue;
            };
            let used = s
                .fit(0, channel, FitMethod::Mpo)
                .map(|fit| fit.used.as_slice());
            let stale = match (f.fitted_on.get(&channel), used) {
                (Some((avar, n)), Some(used)) => {
                    allan_core::follow::fit::moved(avar, *n, curve, samples, used)
                }
                _ => true,
            };
            if stale {
                let avar = curve.points.iter().map(|p| p.avar).collect();
                f.fitted_on.insert(channel, (avar, samples));
                let id = CurveId {
                    source: s.id,
                    channel,
                    run: 0,
                };
                self.jobs.fit(id, curve.clone(), self.settings.fit);
            }
        }
    }
}

/// The variances and record length of each channel of a followed `unit` just fitted.
fn fitted_on(unit: &LoadedUnit, samples: usize) -> HashMap<usize, (Vec<f64>, usize)> {
    unit.runs
        .first()
        .map(|run| {
            run.channels
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    (
                        k,
                        (c.curve.points.iter().map(|p| p.avar).collect(), samples),
                    )
                })
                .collect()
        })
        .unwrap_or_default()
}

/// A target in words, e.g. "B 10 %" (a tenth of a per cent where it has one).
pub fn target_label(term: Term, target: f64) -> String {
    let p = 100.0 * target;
    if (p - p.round()).abs() < 1e-9 {
        format!("{term} {p:.0} %")
    } else {
        format!("{term} {p:.1} %")
    }
}
