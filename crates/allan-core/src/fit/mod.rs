//! Fits of the noise polynomial (docs/method.md §4) to a variance curve.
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
mod canonical;
pub(crate) mod curve;
mod left_out;
mod local;
mod mpo;
pub(crate) mod nnls;
mod normalized;
mod problem;
mod simplex;
mod types;

pub use bootstrap::{coefficient_quantile, coefficient_uncertainty};
pub use curve::{
    MODEL_FLOOR, estimable, fit_as_allan, fit_curve, fit_points, fit_points_with, fit_selection,
    log_residual,
};
pub use left_out::{LeftOut, left_out};
pub use types::{Fit, FitError, FitMethod, FitOptions};
