//! The `model` block of a channel in `analyze --format json` (`--model`): the noise model
//! fitted beside the polynomial, each Gauss-Markov term with its filter parameters.

use std::collections::BTreeMap;

use allan_core::gauss_markov::GaussMarkovFit;
use allan_core::units::coefficient_unit;
use serde::Serialize;

use crate::result::{ChannelModel, ChannelResult, rate_label};

/// The model of one channel.
#[derive(Serialize)]
pub struct JsonModel {
    /// The model, canonical (`N+K+GM`).
    spec: String,
    /// The polynomial's terms of the model in the rate unit (Q in u, N in u/sqrt(s), ...).
    coefficients: BTreeMap<String, Option<f64>>,
    coefficient_units: BTreeMap<String, String>,
    /// The Gauss-Markov terms by increasing correlation time.
    gauss_markov: Vec<JsonGaussMarkov>,
    /// `ln avar - ln model` per point (null where undefined).
    residuals: Vec<Option<f64>>,
    /// The points fitted.
    used: Vec<bool>,
    /// Largest |residual| of the used points in standard errors (5 % floor added).
    misfit: f64,
    misses_points: bool,
}

/// One Gauss-Markov term: sigma, T_c, and its continuous and discrete filter parameters.
#[derive(Serialize)]
struct JsonGaussMarkov {
    sigma: f64,
    sigma_unit: String,
    tau_c_s: f64,
    beta_per_s: f64,
    /// Continuous driving-noise density 2 sigma^2 / T_c.
    q_c: f64,
    q_c_unit: String,
    /// At the record's interval `dt_s`: phi = exp(-dt/T_c), q_d = sigma^2 (1 - phi^2).
    dt_s: f64,
    phi: f64,
    q_d: f64,
    q_d_unit: String,
    /// The same at `--filter-dt` (only when given).
    #[serde(skip_serializing_if = "Option::is_none")]
    filter: Option<JsonStep>,
    /// T_c lies within the taus fitted (outside them it is not measured).
    resolved: bool,
}

/// phi and q_d at a filter step.
#[derive(Serialize)]
struct JsonStep {
    dt_s: f64,
    phi: f64,
    q_d: f64,
}

impl JsonModel {
    /// The block of `m`, the model of channel `r`.
    pub fn of(r: &ChannelResult, m: &ChannelModel) -> Self {
        let rate = rate_label(r.unit.as_ref());
        let fit = &m.fit;
        let terms: Vec<_> = fit.spec.terms.iter().collect();
        // The filter runs at the recording's rate, not the curve's after --average.
        let dt_s = r.recorded_dt_s();
        let term = |g: &GaussMarkovFit| {
            let t = g.term;
            JsonGaussMarkov {
                sigma: t.sigma,
                sigma_unit: rate.clone(),
                tau_c_s: t.tau_c_s,
                beta_per_s: 1.0 / t.tau_c_s,
                q_c: t.q_c(),
                q_c_unit: format!("({rate})^2/Hz"),
                dt_s,
                phi: t.phi(dt_s),
                q_d: t.q_d(dt_s),
                q_d_unit: format!("({rate})^2"),
                filter: m.filter_dt_s.map(|f| JsonStep {
                    dt_s: f,
                    phi: t.phi(f),
                    q_d: t.q_d(f),
                }),
                resolved: g.resolved,
            }
        };
        Self {
            spec: fit.spec.to_string(),
            coefficients: terms
                .iter()
                .map(|t| (t.to_string(), fit.coefficients.get(*t)))
                .collect(),
            coefficient_units: terms
                .iter()
                .map(|t| (t.to_string(), coefficient_unit(*t, &rate)))
                .collect(),
            gauss_markov: fit.gauss_markov.iter().map(term).collect(),
            residuals: fit.residuals.clone(),
            used: fit.used.clone(),
            misfit: fit.misfit,
            misses_points: fit.misfit > allan_core::Fit::MISFIT_LIMIT,
        }
    }
}
