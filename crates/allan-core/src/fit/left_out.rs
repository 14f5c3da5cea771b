//! Why a fit left a point of its curve out: what every export says of the points it did not
//! use (the bound, the tau range, a band-limited point, an empty variance).

use super::types::{Fit, FitOptions};
use crate::analysis::AllanVariance;

/// Why a point was not used by a fit ([`left_out`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LeftOut {
    /// A variance of zero or not finite.
    Empty,
    /// Its relative error exceeds the bound (eq. (1), or `1/sqrt(2 EDF)`).
    BeyondBound,
    /// Outside the fit's tau range.
    OutsideRange,
    /// Within the bound and range, but left out as band-limited
    /// ([`crate::readout::band_limited`], [`FitOptions::skip_band_limited`]).
    BandLimited,
}

/// For every point of `curve`, why `fit` (made with `options`) left it out; `None` for the
/// points it used. The reasons are tried in the order of [`super::fit_selection`].
pub fn left_out(curve: &AllanVariance, fit: &Fit, options: &FitOptions) -> Vec<Option<LeftOut>> {
    curve
        .points
        .iter()
        .zip(&fit.used)
        .map(|(p, &used)| {
            if used {
                None
            } else if !(p.avar > 0.0 && p.avar.is_finite()) {
                Some(LeftOut::Empty)
            } else if p.rel_error > options.max_error {
                Some(LeftOut::BeyondBound)
            } else if options
                .tau_range
                .is_some_and(|(lo, hi)| p.tau_s < lo || p.tau_s > hi)
            {
                Some(LeftOut::OutsideRange)
            } else {
                Some(LeftOut::BandLimited)
            }
        })
        .collect()
}
