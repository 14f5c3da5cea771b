//! The fit's types: the method, the options, the result and its errors.

use std::fmt;
use std::str::FromStr;

use crate::model::{Coefficients, TermSet};

/// Which fit.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum FitMethod {
    /// Multi-parameter optimisation, the method's own fit: minimum of the sum of absolute log
    /// residuals (docs/method.md eq. (3)).
    #[default]
    Mpo,
    /// Least squares on sigma^2 (IEEE Std 952 Annex C), as non-negative least squares.
    Ls,
    /// Least squares on the relative residuals `1 - p^2 / sigma^2`.
    Wls,
}

impl FitMethod {
    /// Every method, in the order MPO, LS, WLS.
    pub const ALL: [Self; 3] = [Self::Mpo, Self::Ls, Self::Wls];
    /// The name as written on the command line and in files: `mpo`, `ls`, `wls`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Mpo => "mpo",
            Self::Ls => "ls",
            Self::Wls => "wls",
        }
    }

    /// The name as the tables and plots print it: MPO, LS, WLS.
    pub fn label(self) -> &'static str {
        match self {
            Self::Mpo => "MPO",
            Self::Ls => "LS",
            Self::Wls => "WLS",
        }
    }
}

impl fmt::Display for FitMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for FitMethod {
    type Err = crate::ParseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::util::by_name(&Self::ALL, Self::as_str, s).ok_or_else(|| {
            crate::ParseError::new(
                crate::Parsed::FitMethod,
                s,
                format!("unknown fit method '{s}' (expected mpo, ls or wls)"),
            )
        })
    }
}

/// Which points to fit and how.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct FitOptions {
    /// The fit to make.
    pub method: FitMethod,
    /// The terms switched on (the others are held at 0 and have no coefficient).
    pub terms: TermSet,
    /// Points whose eq. (1) relative error exceeds this are left out (docs/method.md: 0.1).
    pub max_error: f64,
    /// Optional tau range (s), inclusive.
    pub tau_range: Option<(f64, f64)>,
    /// Leave out the band-limited points ([`crate::readout::band_limited`]: the leading
    /// short-tau points below a first fit by more than their standard error, which a
    /// sensor's low-pass filter pulls down) and fit again without them. On by default: a
    /// filtered sensor's first points would otherwise pull the fit off the rest.
    pub skip_band_limited: bool,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            method: FitMethod::Mpo,
            terms: TermSet::ALL,
            max_error: 0.1,
            tau_range: None,
            skip_band_limited: true,
        }
    }
}

impl FitOptions {
    /// Whether the bound is a number > 0 and the tau range (if any) ordered, its lower end
    /// finite and its upper end finite or +inf (a range open above: `--tau-min` alone).
    pub fn validate(&self) -> Result<(), FitError> {
        if self.max_error.is_nan() || self.max_error <= 0.0 {
            return Err(FitError::BadBound(self.max_error));
        }
        if let Some((lo, hi)) = self.tau_range
            && !(lo.is_finite() && (hi.is_finite() || hi == f64::INFINITY) && lo <= hi)
        {
            return Err(FitError::BadRange(lo, hi));
        }
        Ok(())
    }
}

/// Why a fit could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// The term set is empty.
    #[error("no noise term is switched on")]
    NoTerms,
    /// No point of the curve passes the bound and the tau range with a variance > 0.
    #[error(
        "no point is left to fit: {total} points, none with relative error <= {max_error} inside the tau range and a positive variance"
    )]
    NoPoints {
        /// Points the curve has.
        total: usize,
        /// The reliability bound in force.
        max_error: f64,
    },
    /// A reliability bound that is NaN or not > 0.
    #[error("the bound max_error = {0} must be a number > 0")]
    BadBound(f64),
    /// Every variance of the curve is 0.
    #[error("the signal is constant (every variance is 0): there is no noise to fit")]
    Constant,
    /// The fitted polynomial over- or underflows an `f64`.
    #[error(
        "the fitted polynomial leaves what a 64-bit float holds (variances near 1e±300): give the samples in a unit nearer their size (the scale factor)"
    )]
    Range,
    /// A tau range (s) that is empty, reversed or not finite at its lower end.
    #[error("the tau range {0} .. {1} s is empty or not finite")]
    BadRange(f64, f64),
}

/// A fitted noise polynomial.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// The method that made the fit.
    pub method: FitMethod,
    /// The terms fitted: those asked for that the estimator can estimate.
    pub terms: TermSet,
    /// Terms asked for that the curve's estimator cannot estimate (its response to them is
    /// 0: the rate ramp under a Hadamard variance). They have no coefficient.
    pub not_estimable: TermSet,
    /// Q N B K R for a rate in u/s (Q u, N u/sqrt(s), B u/s, K u/s^1.5, R u/s^2).
    pub coefficients: Coefficients,
    /// The method's objective at the optimum, over the used points: MPO sum |ln residual|,
    /// LS sum of squared variance residuals ((u/s)^4), WLS sum of squared relative residuals.
    pub objective: f64,
    /// For every point of the curve: `ln sigma^2 - ln p^2` (None where either is not positive).
    pub residuals: Vec<Option<f64>>,
    /// For every point of the curve: whether the fit used it.
    pub used: Vec<bool>,
    /// The fit's quality: the largest `|ln sigma^2 - ln p^2|` of its used points in
    /// standard errors of `ln sigma^2` (`sqrt(2 / edf)`, or `2 sigma_e` of eq. (1)), each
    /// with the method's 5 % model accuracy added in quadrature
    /// ([`crate::fit::MODEL_FLOOR`]).
    pub misfit: f64,
}

impl Fit {
    /// Above this [`Fit::misfit`] a fit is said to miss its points: a point lies more than
    /// three standard errors (and 15 %) from the fitted curve (with about 20 independent
    /// points, chance alone does that in about 5 % of fits).
    pub const MISFIT_LIMIT: f64 = 3.0;

    /// Whether some used point lies beyond [`Fit::MISFIT_LIMIT`] standard errors.
    pub fn misses_points(&self) -> bool {
        self.misfit > Self::MISFIT_LIMIT
    }
}
