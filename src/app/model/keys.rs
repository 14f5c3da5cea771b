//! The keys results are computed for: a curve's identity, and the settings a report
//! table and its bootstrap uncertainties were made with (a result whose key is not the one
//! in force is stale, and said to be).

use allan_core::FitOptions;
use allan_core::fit::FitMethod;

use crate::app::model::settings::{AnalysisSettings, BiasJudge, Settings};

/// One curve: a run of a channel of an open source.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CurveId {
    pub source: u64,
    pub channel: usize,
    pub run: usize,
}

/// What a report table was computed for: it is current while these equal the settings
/// in force ([`ReportKey::of`]), and every export of
/// it says these, not the settings in force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReportKey {
    /// The estimator and grid of the curves it was made from.
    pub analysis: AnalysisSettings,
    pub fit: FitOptions,
    pub bootstrap: usize,
    /// What its B limits were judged against.
    pub bias_judge: BiasJudge,
}

/// What bootstrap uncertainties are computed for: the fit options (whatever the method)
/// and the number of refits. Uncertainties of another key are dropped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BootstrapKey {
    /// The estimator and grid of the curves refitted.
    pub analysis: AnalysisSettings,
    pub fit: FitOptions,
    pub replicates: usize,
}

impl BootstrapKey {
    pub fn new(analysis: AnalysisSettings, fit: FitOptions, replicates: usize) -> Self {
        Self {
            analysis,
            fit: FitOptions {
                method: FitMethod::Mpo,
                ..fit
            },
            replicates,
        }
    }
}

impl ReportKey {
    /// What the report tables must have been computed for to be current: the analysis,
    /// the fit and the bootstrap in force.
    pub fn of(settings: &Settings) -> Self {
        Self {
            analysis: settings.analysis,
            fit: settings.fit,
            bootstrap: settings.bootstrap,
            bias_judge: settings.bias_judge,
        }
    }
}
