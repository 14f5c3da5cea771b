//! One analysed channel as every output writes it: its curve, fit, unit and
//! preprocessing, and its coefficients in the rate unit and in report units.

use allan_core::Term;
use allan_core::units::{Quantity, RateUnit, coefficient_unit, to_report};
use allan_core::{AllanVariance, Fit};

/// One analysed channel.
pub struct ChannelResult {
    pub file: String,
    /// The bag topic the channel was read from (a text or binary file: `None`).
    pub topic: Option<String>,
    pub name: String,
    pub samples: usize,
    pub curve: AllanVariance,
    pub fit: Fit,
    /// The rate unit of the scaled samples, when known (the coefficients in report units).
    pub unit: Option<RateUnit>,
    /// The options of the fit: its bound (the readings take the points within it), tau
    /// range and band-limited points (what it left out, and why).
    pub fit_options: allan_core::fit::FitOptions,
    /// The rate samples (unit/s, after preprocessing), kept only for the spectrum.
    pub rate: Option<Vec<f64>>,
    /// What preprocessing did (none asked: `None`).
    pub preprocess: Option<crate::preprocess_args::Preprocessed>,
    /// The noise model fitted beside the polynomial (`--model`; none asked: `None`).
    pub model: Option<ChannelModel>,
}

/// A channel's noise model, with the filter step its discrete parameters are also given at.
pub struct ChannelModel {
    pub fit: allan_core::gauss_markov::ModelFit,
    /// `--filter-dt` (s), when given.
    pub filter_dt_s: Option<f64>,
}

impl ChannelResult {
    /// The interval the recording was read at (s): a filter's or a VIO's IMU step, not the
    /// curve's after `--average`.
    pub fn recorded_dt_s(&self) -> f64 {
        self.preprocess
            .as_ref()
            .map_or(self.curve.dt_s, |p| p.dt_in_s)
    }
}

const GENERIC_RATE: &str = "u/s";

/// The rate unit's label (`u/s` without `--unit`).
pub fn rate_label(unit: Option<&RateUnit>) -> String {
    unit.map_or(GENERIC_RATE.to_owned(), |u| u.label.clone())
}

/// One coefficient: its value for the rate unit, that unit, and the report-unit value.
pub struct CoefficientRow {
    pub term: Term,
    pub value: Option<f64>,
    pub unit: String,
    pub report: Option<Quantity>,
}

pub fn coefficient_rows(r: &ChannelResult) -> Vec<CoefficientRow> {
    let unit = r.unit.as_ref();
    let rate = rate_label(unit);
    Term::ALL
        .iter()
        .map(|&term| {
            let value = r.fit.coefficients.get(term);
            let report = unit.and_then(|u| value.map(|x| to_report(u, term, x)));
            CoefficientRow {
                term,
                value,
                unit: coefficient_unit(term, &rate),
                report,
            }
        })
        .collect()
}

/// A `prefix`ed line per preprocessed channel of `results` saying what was done (none when
/// nothing was): the settings lines above a CSV.
pub fn comment_lines(results: &[ChannelResult], prefix: &str) -> String {
    results
        .iter()
        .filter_map(|r| {
            let p = r.preprocess.as_ref()?;
            Some(format!(
                "{prefix}preprocess {} '{}': {}\n",
                r.file,
                r.name,
                crate::preprocess_args::summary(p)
            ))
        })
        .collect()
}
