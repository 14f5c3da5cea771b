//! The report of a unit: every run of every channel analysed and fitted by MPO and LS, the
//! coefficients in report units, averaged over runs (mean and spread), against the
//! datasheet limits — the paper's Tables 2 and 3 (docs/method.md §5).

use std::borrow::Borrow;

use crate::analysis::{AllanVariance, AnalysisOptions};
use crate::fit::{Fit, FitError, FitMethod, FitOptions, coefficient_uncertainty, fit_curve};
use crate::model::{Term, TermSet};
use crate::unit::{BiasLimit, UnitSpec};
use crate::units::{report_unit, to_report};

use crate::mean::spread;
pub use crate::mean::{Dominant, MeanUncertainty, coverage_factor};
pub use crate::prepare::{
    ReportError, RunSamples, Stationarity, analyze_channel, analyze_run, analyze_unit,
    analyze_unit_checked, load_run,
};

/// What the report computes.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportOptions {
    /// The variance computed for every run and channel.
    pub analysis: AnalysisOptions,
    /// Fit options; the method is set per column of the report.
    pub fit: FitOptions,
    /// The fit methods, one column each, in this order (MPO and LS by default).
    pub methods: Vec<FitMethod>,
    /// Bootstrap refits per fit for the coefficient uncertainty (0: none).
    pub bootstrap: usize,
}

impl Default for ReportOptions {
    fn default() -> Self {
        Self {
            analysis: AnalysisOptions::default(),
            fit: FitOptions::default(),
            methods: vec![FitMethod::Mpo, FitMethod::Ls],
            bootstrap: 40,
        }
    }
}

/// One characteristic of one channel by one method.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Index of the channel in the unit's channels.
    pub channel: usize,
    /// The noise term.
    pub term: Term,
    /// The fit method.
    pub method: FitMethod,
    /// Report unit of the values.
    pub unit: &'static str,
    /// The value of each run, in report units.
    pub per_run: Vec<f64>,
    /// Whether the fit of each run resolved the term (a coefficient > 0). A coefficient the
    /// fit set to zero is "not resolved": the data bound it from above only, so it is never
    /// judged against a limit.
    pub resolved: Vec<bool>,
    /// Whether the estimator of the curves can estimate the term (a Hadamard variance cannot
    /// see a rate ramp): where not, there is no value, only "not estimable".
    pub estimable: bool,
    /// Each run's fit quality, [`crate::Fit::misfit`] (the same for every term of a fit).
    pub misfit: Vec<f64>,
    /// Mean of `per_run` over the runs (report units; a run that did not resolve the term
    /// counts with 0).
    pub mean: f64,
    /// Half-width of the 68.27 % interval of the mean: `coverage_factor` times the combined
    /// standard uncertainty ([`MeanUncertainty`]; `None` without bootstrap).
    pub uncertainty: Option<f64>,
    /// How the uncertainty of the mean was made up (`None` without bootstrap).
    pub budget: Option<MeanUncertainty>,
    /// Sample standard deviation between runs (0 for a single run).
    pub spread: f64,
    /// The datasheet limit, report units; `None` without one.
    pub limit: Option<f64>,
    /// What the limit bounds ([`BiasLimit`]; for terms other than B the coefficient).
    pub limit_basis: BiasLimit,
    /// The value compared with the limit when it is not `mean`: for a B limit of the Allan
    /// deviation's minimum, the mean over runs of the measured minimum (report units).
    pub judged: Option<f64>,
    /// The judged value (`judged`, else `mean`) `<= limit`, where there is a limit and, for
    /// a coefficient, every run resolved the term.
    pub pass: Option<bool>,
}

/// What the table says of an entry against its limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The judged value is within the limit.
    Pass,
    /// The judged value exceeds the limit.
    Fail,
    /// A run's fit set the term to zero: only an upper bound is known, nothing is judged.
    NotResolved,
    /// No datasheet limit for this characteristic.
    NoLimit,
    /// The estimator cannot estimate this term.
    NotEstimable,
}

impl Verdict {
    /// As the tables print it ("" for no limit).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Pass => "pass",
            Self::Fail => "FAIL",
            Self::NotResolved => "not resolved",
            Self::NoLimit => "",
            Self::NotEstimable => "not estimable",
        }
    }
}

impl Entry {
    /// Whether every run resolved the term.
    pub fn all_resolved(&self) -> bool {
        self.resolved.iter().all(|&r| r)
    }

    /// Whether some run's fit misses its points ([`crate::Fit::misses_points`]).
    pub fn misses_points(&self) -> bool {
        self.misfit.iter().any(|&m| m > crate::Fit::MISFIT_LIMIT)
    }

    /// What the tables say of this entry against its limit.
    pub fn verdict(&self) -> Verdict {
        if !self.estimable {
            return Verdict::NotEstimable;
        }
        if self.limit.is_some() && self.judged.is_some_and(|j| !j.is_finite()) {
            // A limit of the deviation minimum where a run has none: nothing is judged.
            return Verdict::NotResolved;
        }
        match (self.pass, self.all_resolved()) {
            (Some(true), _) => Verdict::Pass,
            (Some(false), _) => Verdict::Fail,
            (None, false) => Verdict::NotResolved,
            (None, true) => Verdict::NoLimit,
        }
    }
}

/// One fit of one channel in one run, with the bootstrap uncertainty of its coefficients
/// (in the units of the fit, not report units; `None` without bootstrap).
#[derive(Debug, Clone, PartialEq)]
pub struct RunFit {
    /// The fit.
    pub fit: Fit,
    /// Bootstrap standard uncertainty of each coefficient, Q N B K R in the fit's units (`None`
    /// for a term off); `None` without bootstrap.
    pub uncertainty: Option<[Option<f64>; 5]>,
}

/// The seed of the report's bootstrap (the same numbers in the window, the CLI and exports).
pub const REPORT_SEED: u64 = 0x5eed;

/// `curve` fitted by each method of `options`, with its bootstrap uncertainty when asked.
pub fn fit_methods(
    curve: &AllanVariance,
    options: &ReportOptions,
) -> Result<Vec<RunFit>, FitError> {
    options
        .methods
        .iter()
        .map(|&method| {
            let fo = FitOptions {
                method,
                ..options.fit
            };
            let fit = fit_curve(curve, &fo)?;
            let uncertainty = (options.bootstrap > 0)
                .then(|| coefficient_uncertainty(curve, &fo, options.bootstrap, REPORT_SEED))
                .transpose()?;
            Ok(RunFit { fit, uncertainty })
        })
        .collect()
}

/// The whole report.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The unit reported.
    pub unit: UnitSpec,
    /// Methods in the order of the options (the third index of `fits`).
    pub methods: Vec<FitMethod>,
    /// The terms fitted.
    pub terms: TermSet,
    /// `fits[run][channel][method]`, methods in the order of the options.
    pub fits: Vec<Vec<Vec<RunFit>>>,
    /// Each run's sample interval (s), as its curves were analysed with.
    pub dt_s: Vec<f64>,
    /// One entry per channel, method and term, in that nesting order.
    pub entries: Vec<Entry>,
}

/// Analyses every run of `unit` and builds its report.
pub fn build_report(unit: &UnitSpec, options: &ReportOptions) -> Result<Report, ReportError> {
    report_from_curves(unit, &analyze_unit(unit, &options.analysis)?, options)
}

/// The report of `unit` from its analysed curves, `curves[run][channel]`: each fitted by
/// every method (in parallel), with the bootstrap uncertainty when asked.
pub fn report_from_curves<C: Borrow<AllanVariance> + Sync>(
    unit: &UnitSpec,
    curves: &[Vec<C>],
    options: &ReportOptions,
) -> Result<Report, ReportError> {
    let jobs: Vec<(usize, usize)> = (0..curves.len())
        .flat_map(|r| (0..curves[r].len()).map(move |c| (r, c)))
        .collect();
    let results: Vec<Result<Vec<RunFit>, ReportError>> = crate::util::par_map(&jobs, |&(r, c)| {
        fit_methods(curves[r][c].borrow(), options).map_err(|source| ReportError::Fit {
            run: unit.runs[r].display().to_string(),
            channel: unit.channels[c].name.clone(),
            source,
        })
    });
    let mut fits: Vec<Vec<Vec<RunFit>>> = curves.iter().map(|_| Vec::new()).collect();
    for (&(r, _), res) in jobs.iter().zip(results) {
        fits[r].push(res?);
    }
    Ok(report_from_fits(unit, curves, fits, options))
}

/// The report of `unit` from fits already made: `fits[run][channel][method]`, the methods
/// in the order of `options.methods`, each fit made with `options.fit` (its method set),
/// with its bootstrap uncertainty where there is one (a mean over runs has an uncertainty
/// only when every run's fit has one). No fitting here: what the window builds its table
/// from as soon as the curves' fits are in.
pub fn report_from_fits<C: Borrow<AllanVariance>>(
    unit: &UnitSpec,
    curves: &[Vec<C>],
    fits: Vec<Vec<Vec<RunFit>>>,
    options: &ReportOptions,
) -> Report {
    let mut entries = Vec::new();
    for (ci, spec) in unit.channels.iter().enumerate() {
        for (mi, &method) in options.methods.iter().enumerate() {
            for term in options.fit.terms.iter() {
                let per_run: Vec<f64> = fits
                    .iter()
                    .map(|run| {
                        let c = run[ci][mi].fit.coefficients.get(term).unwrap_or(f64::NAN);
                        to_report(&spec.unit, term, c).value
                    })
                    .collect();
                let resolved: Vec<bool> = per_run.iter().map(|&v| v > 0.0).collect();
                let estimable = fits
                    .iter()
                    .all(|run| !run[ci][mi].fit.not_estimable.contains(term));
                let misfit = fits.iter().map(|run| run[ci][mi].fit.misfit).collect();
                let budget = fits
                    .iter()
                    .map(|run| {
                        run[ci][mi]
                            .uncertainty
                            .and_then(|u| u[term.index()])
                            .map(|u| to_report(&spec.unit, term, u).value)
                    })
                    .collect::<Option<Vec<f64>>>()
                    .and_then(|u| MeanUncertainty::new(&per_run, &u, options.bootstrap));
                let mean = per_run.iter().sum::<f64>() / per_run.len() as f64;
                let spread = spread(&per_run);
                let limit = spec.limits[term.index()];
                let limit_basis = if term == Term::B {
                    spec.bias_limit
                } else {
                    BiasLimit::Coefficient
                };
                let judged = (limit_basis == BiasLimit::DeviationMinimum).then(|| {
                    let minima: Vec<f64> = fits
                        .iter()
                        .enumerate()
                        .map(|(r, run)| {
                            let curve = curves[r][ci].borrow();
                            let m = crate::readout::readouts(
                                curve,
                                &run[ci][mi].fit,
                                options.fit.max_error,
                            )
                            .adev_min
                            .unwrap_or(f64::NAN);
                            to_report(&spec.unit, Term::B, m).value
                        })
                        .collect();
                    minima.iter().sum::<f64>() / minima.len() as f64
                });
                entries.push(Entry {
                    channel: ci,
                    term,
                    method,
                    unit: report_unit(spec.unit.sensor, term).0,
                    per_run,
                    resolved: resolved.clone(),
                    estimable,
                    misfit,
                    mean,
                    uncertainty: budget.map(|b| b.half_width()),
                    budget,
                    spread,
                    limit,
                    limit_basis,
                    judged,
                    pass: match judged {
                        Some(j) => limit.filter(|_| j.is_finite()).map(|l| j <= l),
                        None => limit
                            .filter(|_| resolved.iter().all(|&r| r))
                            .map(|l| mean <= l),
                    },
                });
            }
        }
    }
    Report {
        unit: unit.clone(),
        methods: options.methods.clone(),
        terms: options.fit.terms,
        fits,
        dt_s: curves
            .iter()
            .map(|run| run.first().map_or(f64::NAN, |c| c.borrow().dt_s))
            .collect(),
        entries,
    }
}
