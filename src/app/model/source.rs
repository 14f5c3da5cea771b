//! One opened unit with its curves, its fits (kept by method) and its report table.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Arc;

use allan_core::AllanVariance;

use crate::app::model::keys::{BootstrapKey, CurveId, ReportKey};
use allan_core::fit::{Fit, FitMethod, FitOptions};
use allan_core::mean_curve::{MeanCurveError, mean_curve};
use allan_core::report::Report;
use allan_core::unit::UnitSpec;

use crate::app::model::settings::AnalysisSettings;
use allan_worker::FitOf;
use allan_worker::{ChannelRun, LoadedUnit};

/// The fits of one curve, one per method, with the options they were made with.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MethodFits {
    pub mpo: Option<Fit>,
    pub ls: Option<Fit>,
    pub wls: Option<Fit>,
    /// The fit options (terms, bound, tau range, band-limited points) of every method.
    pub options: FitOptions,
}

impl MethodFits {
    /// Sorts fits made with `options` into their methods.
    pub fn from_fits(fits: Vec<Fit>, options: FitOptions) -> Self {
        let mut out = Self {
            options,
            ..Self::default()
        };
        for f in fits {
            let m = f.method;
            *out.slot(m) = Some(f);
        }
        out
    }

    fn slot(&mut self, m: FitMethod) -> &mut Option<Fit> {
        match m {
            FitMethod::Mpo => &mut self.mpo,
            FitMethod::Ls => &mut self.ls,
            FitMethod::Wls => &mut self.wls,
        }
    }

    /// Whether they were made with `options` (whatever the method drawn).
    pub fn made_with(&self, options: &FitOptions) -> bool {
        FitOptions {
            method: options.method,
            ..self.options
        } == *options
    }

    pub fn get(&self, m: FitMethod) -> Option<&Fit> {
        match m {
            FitMethod::Mpo => self.mpo.as_ref(),
            FitMethod::Ls => self.ls.as_ref(),
            FitMethod::Wls => self.wls.as_ref(),
        }
    }
}

/// The bootstrap uncertainties of one unit's fits (fit units), per (run, channel, method).
#[derive(Debug, Clone, Default)]
pub struct Uncertainties {
    pub key: Option<BootstrapKey>,
    pub values: HashMap<FitOf, [Option<f64>; 5]>,
}

/// One opened unit (a unit file, or data files taken as the runs of one unit).
pub struct Source {
    pub id: u64,
    /// What was opened, to reopen it (a unit file, or the data files; absolute paths).
    pub opened: Vec<PathBuf>,
    pub unit: Arc<LoadedUnit>,
    /// `visible[channel][run]`.
    pub visible: Vec<Vec<bool>>,
    /// `fits[(run, channel)]`, or why they failed.
    pub fits: HashMap<(usize, usize), Result<MethodFits, String>>,
    /// The estimator and grid its curves were computed with (the settings in force may
    /// have moved on while a re-analysis runs: its results are then not current).
    pub analysis: AnalysisSettings,
    /// When its analysed unit came in (its files were read before): an export says so of a
    /// file changed since.
    pub read_at: std::time::SystemTime,
    /// The report table and what it was computed for.
    pub report: Option<(Result<Report, String>, ReportKey)>,
    /// The table shows its values while their bootstrap uncertainties are computed.
    pub provisional: bool,
    /// The bootstrap uncertainties computed so far.
    pub uncertainties: Uncertainties,
    /// How the data files were imported (none for a unit file).
    pub import: Option<crate::app::model::import_spec::ImportSpec>,
    /// The window's preprocessing, over the unit's own (none typed: empty).
    pub steps: crate::app::model::steps::WindowSteps,
    /// While the unit is being analysed: `arriving[run][channel]`, the channels done so far
    /// (`unit` then has the unit's description and no runs yet).
    arriving: Option<Vec<Vec<Option<ChannelRun>>>>,
    /// Each channel's mean curve over the runs (once every run is analysed).
    means: Vec<Result<AllanVariance, MeanCurveError>>,
}

impl Source {
    pub fn new(
        id: u64,
        opened: Vec<PathBuf>,
        unit: LoadedUnit,
        visible: Vec<Vec<bool>>,
        import: Option<crate::app::model::import_spec::ImportSpec>,
        analysis: AnalysisSettings,
    ) -> Self {
        let means = (0..unit.spec.channels.len())
            .map(|c| {
                let curves: Vec<&AllanVariance> = unit
                    .runs
                    .iter()
                    .filter_map(|r| r.channels.get(c))
                    .map(|ch| ch.curve.as_ref())
                    .collect();
                mean_curve(&curves)
            })
            .collect();
        Self {
            id,
            opened,
            means,
            unit: Arc::new(unit),
            visible,
            fits: HashMap::new(),
            analysis,
            read_at: std::time::SystemTime::now(),
            report: None,
            provisional: false,
            steps: crate::app::model::steps::WindowSteps::default(),
            uncertainties: Uncertainties::default(),
            import,
            arriving: None,
        }
    }

    /// A unit whose channels are still being analysed (none has arrived yet).
    pub fn loading(
        id: u64,
        opened: Vec<PathBuf>,
        spec: UnitSpec,
        visible: Vec<Vec<bool>>,
        import: Option<crate::app::model::import_spec::ImportSpec>,
        analysis: AnalysisSettings,
    ) -> Self {
        let arriving = vec![vec![None; spec.channels.len()]; spec.runs.len()];
        let unit = LoadedUnit {
            spec,
            runs: Vec::new(),
        };
        Self {
            arriving: Some(arriving),
            ..Self::new(id, opened, unit, visible, import, analysis)
        }
    }

    /// Takes what `shown` (the same unit, shown while its channels arrived) has made of
    /// these very curves already: its fits, its table and its uncertainties.
    pub fn take_arrived(&mut self, shown: &mut Self) {
        self.fits = std::mem::take(&mut shown.fits);
        self.report = shown.report.take();
        self.provisional = shown.provisional;
        self.uncertainties = std::mem::take(&mut shown.uncertainties);
    }

    /// Whether channels are still being analysed (the report waits for all of them).
    pub fn is_loading(&self) -> bool {
        self.arriving.is_some()
    }

    /// How many curves have been analysed (all of them once loaded).
    pub fn curves_in(&self) -> usize {
        match &self.arriving {
            Some(a) => a.iter().flatten().filter(|c| c.is_some()).count(),
            None => self.runs() * self.channels(),
        }
    }

    /// Puts an arrived channel in its place (while loading).
    pub fn arrived(&mut self, run: usize, channel: usize, data: ChannelRun) {
        if let Some(slot) = self
            .arriving
            .as_mut()
            .and_then(|a| a.get_mut(run))
            .and_then(|r| r.get_mut(channel))
        {
            *slot = Some(data);
        }
    }

    /// What a new source shows: the first channel's runs if it is the first source.
    pub fn first_shown(channels: usize, runs: usize) -> Vec<Vec<bool>> {
        (0..channels).map(|c| vec![c == 0; runs]).collect()
    }

    /// Shows or hides a curve (nothing for one it does not have).
    pub fn show(&mut self, channel: usize, run: usize, on: bool) {
        if let Some(v) = self.visible.get_mut(channel).and_then(|r| r.get_mut(run)) {
            *v = on;
        }
    }

    /// The curves shown, as (channel, run), channel by channel.
    pub fn shown(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.channels()).flat_map(move |c| {
            (0..self.runs())
                .filter(move |&r| self.visible[c][r])
                .map(move |r| (c, r))
        })
    }

    /// Every file it was read from (exports never overwrite them).
    pub fn files(&self) -> impl Iterator<Item = PathBuf> + '_ {
        self.opened
            .iter()
            .chain(&self.unit.spec.runs)
            .chain(std::iter::once(&self.unit.spec.path))
            .cloned()
    }

    pub fn name(&self) -> &str {
        &self.unit.spec.name
    }

    pub fn channels(&self) -> usize {
        self.unit.spec.channels.len()
    }

    pub fn runs(&self) -> usize {
        self.unit.spec.runs.len()
    }

    /// Channel `channel` of run `run`, once analysed.
    pub fn channel_run(&self, run: usize, channel: usize) -> Option<&ChannelRun> {
        match &self.arriving {
            Some(a) => a.get(run)?.get(channel)?.as_ref(),
            None => self.unit.runs.get(run)?.channels.get(channel),
        }
    }

    /// The variance curve of `(run, channel)` for an export, or why there is none yet.
    pub fn analysed(&self, run: usize, channel: usize) -> Result<&Arc<AllanVariance>, String> {
        self.curve(run, channel)
            .ok_or_else(|| format!("{}: still being analysed", self.name()))
    }

    /// Every curve, `curves[run][channel]` (shared), or why one is not there yet.
    pub fn all_curves(&self) -> Result<Vec<Vec<Arc<AllanVariance>>>, String> {
        (0..self.runs())
            .map(|r| {
                (0..self.channels())
                    .map(|c| self.analysed(r, c).cloned())
                    .collect()
            })
            .collect()
    }

    /// The variance curve of `(run, channel)`, once analysed.
    pub fn curve(&self, run: usize, channel: usize) -> Option<&Arc<AllanVariance>> {
        self.channel_run(run, channel).map(|c| &c.curve)
    }

    /// Why `channel` has no mean curve (`None` when it has one, or while loading).
    pub fn mean_error(&self, channel: usize) -> Option<&MeanCurveError> {
        if self.is_loading() {
            return None;
        }
        self.means.get(channel)?.as_ref().err()
    }

    /// Every run of `channel`, as curve ids.
    pub fn run_ids(&self, channel: usize) -> Vec<CurveId> {
        (0..self.runs())
            .map(|run| CurveId {
                source: self.id,
                channel,
                run,
            })
            .collect()
    }

    /// The mean curve of `channel` over the runs (none for one run, or while loading).
    pub fn mean(&self, channel: usize) -> Option<&AllanVariance> {
        self.means.get(channel)?.as_ref().ok()
    }

    /// The fits of `(run, channel)`, when there are.
    pub fn fits(&self, run: usize, channel: usize) -> Option<&MethodFits> {
        self.fits.get(&(run, channel))?.as_ref().ok()
    }

    pub fn fit(&self, run: usize, channel: usize, method: FitMethod) -> Option<&Fit> {
        self.fits(run, channel)?.get(method)
    }

    /// A short name of a run: its file name without `.gz`, `.csv`, `.txt` or `.dat`.
    pub fn run_name(&self, run: usize) -> String {
        allan_report::figure::run_label(&self.unit.spec.runs[run], run)
    }

    /// The report, when one is computed and did not fail (its uncertainties may still be
    /// being computed: [`Self::provisional`]).
    pub fn report_ok(&self) -> Option<&Report> {
        self.report.as_ref()?.0.as_ref().ok()
    }

    /// The report as exports write it: complete, or why not yet.
    pub fn complete_report(&self) -> Result<&Report, String> {
        match &self.report {
            _ if self.provisional => Err(format!(
                "{}: the table's uncertainties are still being computed",
                self.name()
            )),
            Some((Ok(r), _)) => Ok(r),
            Some((Err(e), _)) => Err(format!("{}: {e}", self.name())),
            None => Err(format!(
                "{}: the table is still being computed",
                self.name()
            )),
        }
    }
}

/// The shortest and longest tau of the curves shown (else of every curve open).
pub fn tau_extent(sources: &[Source]) -> Option<(f64, f64)> {
    let extent = |shown_only: bool| {
        sources
            .iter()
            .flat_map(|s| {
                let all = (0..s.channels()).flat_map(move |c| (0..s.runs()).map(move |r| (c, r)));
                all.filter(move |&(c, r)| !shown_only || s.visible[c][r])
                    .filter_map(move |(c, r)| s.curve(r, c))
            })
            .flat_map(|c| c.points.iter().map(|p| p.tau_s))
            .fold(None, |acc: Option<(f64, f64)>, t| {
                Some(acc.map_or((t, t), |(lo, hi)| (lo.min(t), hi.max(t))))
            })
    };
    extent(true).or_else(|| extent(false))
}
