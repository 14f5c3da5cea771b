//! Fits of the noise polynomial (METHOD.md §4) to a variance curve.
//!
//! * [`FitMethod::Mpo`]: the method's multi-parameter optimisation,
//!   `min sum_k |ln sigma^2(tau_k) - ln p^2(tau_k)|` over non-negative coefficients.
//! * [`FitMethod::Ls`]: IEEE Std 952 Annex C least squares of the polynomial on sigma^2,
//!   `min sum_k (sigma^2_k - p^2_k)^2`, coefficients kept non-negative (NNLS).
//! * [`FitMethod::Wls`]: the same with relative weights, `min sum_k (1 - p^2_k/sigma^2_k)^2`.
//!
//! Every fit works on a normalised problem (tau over the geometric mean of the fitted taus,
//! sigma^2 over the geometric mean of the fitted variances), so its result does not depend
//! on the units of the data.

mod bootstrap;
mod local;
mod mpo;
pub(crate) mod nnls;

use std::fmt;
use std::str::FromStr;

pub use bootstrap::coefficient_uncertainty;

use crate::analysis::AllanVariance;
use crate::model::{Coefficients, Term, TermSet};

/// Which fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum FitMethod {
    #[default]
    Mpo,
    Ls,
    Wls,
}

impl FitMethod {
    pub const ALL: [FitMethod; 3] = [Self::Mpo, Self::Ls, Self::Wls];
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Mpo => "mpo",
            Self::Ls => "ls",
            Self::Wls => "wls",
        }
    }
}

impl fmt::Display for FitMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for FitMethod {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::by_name(&Self::ALL, Self::as_str, s)
            .ok_or_else(|| format!("unknown fit method '{s}' (expected mpo, ls or wls)"))
    }
}

/// Which points to fit and how.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    pub method: FitMethod,
    pub terms: TermSet,
    /// Points whose eq. (1) relative error exceeds this are left out (METHOD.md: 0.1).
    pub max_error: f64,
    /// Optional tau range (s), inclusive.
    pub tau_range: Option<(f64, f64)>,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            method: FitMethod::Mpo,
            terms: TermSet::ALL,
            max_error: 0.1,
            tau_range: None,
        }
    }
}

/// Why a fit could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    #[error("no noise term is switched on")]
    NoTerms,
    #[error(
        "no point is left to fit: {total} points, none with relative error <= {max_error} inside the tau range and a positive variance"
    )]
    NoPoints { total: usize, max_error: f64 },
    #[error("the bound max_error = {0} must be a number > 0")]
    BadBound(f64),
    #[error("the tau range {0} .. {1} s is empty or not finite")]
    BadRange(f64, f64),
}

/// A fitted noise polynomial.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    pub method: FitMethod,
    pub terms: TermSet,
    /// Q N B K R for a rate in u/s (Q u, N u/sqrt(s), B u/s, K u/s^1.5, R u/s^2).
    pub coefficients: Coefficients,
    /// The method's objective at the optimum, over the used points: MPO sum |ln residual|,
    /// LS sum of squared variance residuals ((u/s)^4), WLS sum of squared relative residuals.
    pub objective: f64,
    /// For every point of the curve: `ln sigma^2 - ln p^2` (None where either is not positive).
    pub residuals: Vec<Option<f64>>,
    /// For every point of the curve: whether the fit used it.
    pub used: Vec<bool>,
}

/// Which points of `curve` a fit with `options` uses.
pub fn fit_selection(curve: &AllanVariance, options: &FitOptions) -> Result<Vec<bool>, FitError> {
    if options.max_error.is_nan() || options.max_error <= 0.0 {
        return Err(FitError::BadBound(options.max_error));
    }
    if let Some((lo, hi)) = options.tau_range
        && !(lo.is_finite() && hi.is_finite() && lo <= hi)
    {
        return Err(FitError::BadRange(lo, hi));
    }
    Ok(curve
        .points
        .iter()
        .map(|p| {
            p.rel_error <= options.max_error
                && p.avar > 0.0
                && p.avar.is_finite()
                && options
                    .tau_range
                    .is_none_or(|(lo, hi)| p.tau_s >= lo && p.tau_s <= hi)
        })
        .collect())
}

/// Fits the polynomial to the points of `curve` that `options` selects.
pub fn fit_curve(curve: &AllanVariance, options: &FitOptions) -> Result<Fit, FitError> {
    let used = fit_selection(curve, options)?;
    let (tau, avar): (Vec<f64>, Vec<f64>) = curve
        .points
        .iter()
        .zip(&used)
        .filter(|(_, u)| **u)
        .map(|(p, _)| (p.tau_s, p.avar))
        .unzip();
    if tau.is_empty() {
        return Err(FitError::NoPoints {
            total: curve.points.len(),
            max_error: options.max_error,
        });
    }
    let (coefficients, objective) = fit_points(&tau, &avar, options.method, options.terms)?;
    let residuals = curve
        .points
        .iter()
        .map(|p| log_residual(p.avar, coefficients.model(p.tau_s)))
        .collect();
    Ok(Fit {
        method: options.method,
        terms: options.terms,
        coefficients,
        objective,
        residuals,
        used,
    })
}

/// `ln sigma^2 - ln p^2`, when both are positive.
pub fn log_residual(avar: f64, model: f64) -> Option<f64> {
    (avar > 0.0 && model > 0.0 && avar.is_finite() && model.is_finite())
        .then(|| avar.ln() - model.ln())
}

/// Fits the polynomial with `terms` to the points `(tau_k, avar_k)` (all positive).
/// Returns the coefficients and the objective value.
pub fn fit_points(
    tau_s: &[f64],
    avar: &[f64],
    method: FitMethod,
    terms: TermSet,
) -> Result<(Coefficients, f64), FitError> {
    if terms.is_empty() {
        return Err(FitError::NoTerms);
    }
    if tau_s.is_empty() {
        return Err(FitError::NoPoints {
            total: 0,
            max_error: f64::NAN,
        });
    }
    let prob = Normalized::new(tau_s, avar, terms);
    let d = match method {
        FitMethod::Mpo => mpo::solve(&prob),
        FitMethod::Ls => prob.nnls(false),
        FitMethod::Wls => prob.nnls(true),
    };
    let coefficients = prob.coefficients(&d);
    let objective = objective(method, tau_s, avar, &coefficients);
    Ok((coefficients, objective))
}

/// The objective of `method` for `coefficients` on the points.
pub fn objective(
    method: FitMethod,
    tau_s: &[f64],
    avar: &[f64],
    coefficients: &Coefficients,
) -> f64 {
    let pts = tau_s.iter().zip(avar);
    match method {
        FitMethod::Mpo => pts
            .map(|(&t, &v)| log_residual(v, coefficients.model(t)).map_or(f64::INFINITY, f64::abs))
            .sum(),
        FitMethod::Ls => pts
            .map(|(&t, &v)| (v - coefficients.model(t)).powi(2))
            .sum(),
        FitMethod::Wls => pts
            .map(|(&t, &v)| (1.0 - coefficients.model(t) / v).powi(2))
            .sum(),
    }
}

/// The fit in normalised variables: `t = tau / tau_g`, `v = sigma^2 / s`, and
/// `v ~ sum_n d_n t^n`, so that `C_n = d_n s / tau_g^n`.
pub(crate) struct Normalized {
    pub terms: Vec<Term>,
    /// `t_k^n` for every point and every one of the five exponents.
    pub powers: Vec<[f64; 5]>,
    pub v: Vec<f64>,
    tau_g: f64,
    s: f64,
}

impl Normalized {
    fn new(tau_s: &[f64], avar: &[f64], terms: TermSet) -> Self {
        let geo = |x: &[f64]| (x.iter().map(|v| v.ln()).sum::<f64>() / x.len() as f64).exp();
        let tau_g = geo(tau_s);
        let s = geo(avar);
        let powers = tau_s
            .iter()
            .map(|&t| {
                let x = t / tau_g;
                [1.0 / (x * x), 1.0 / x, 1.0, x, x * x]
            })
            .collect();
        Self {
            terms: terms.iter().collect(),
            powers,
            v: avar.iter().map(|a| a / s).collect(),
            tau_g,
            s,
        }
    }

    /// Column of term `t` (its `t_k^n` over the points).
    pub fn column(&self, t: Term) -> Vec<f64> {
        self.powers.iter().map(|p| p[t.index()]).collect()
    }

    /// NNLS on the variances, unweighted (`relative == false`) or relative.
    fn nnls(&self, relative: bool) -> Vec<f64> {
        let w: Vec<f64> = self
            .v
            .iter()
            .map(|&v| if relative { 1.0 / v } else { 1.0 })
            .collect();
        let cols: Vec<Vec<f64>> = self
            .terms
            .iter()
            .map(|&t| self.column(t).iter().zip(&w).map(|(a, w)| a * w).collect())
            .collect();
        let b: Vec<f64> = self.v.iter().zip(&w).map(|(v, w)| v * w).collect();
        let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
        nnls::nnls(&refs, &b)
    }

    /// Coefficients from the normalised `d` (one per entry of `terms`).
    fn coefficients(&self, d: &[f64]) -> Coefficients {
        let mut c = Coefficients::default();
        for (&t, &dn) in self.terms.iter().zip(d) {
            let poly = dn * self.s / self.tau_g.powi(t.exponent());
            c.set(t, Some(t.from_poly(poly)));
        }
        c
    }
}
