//! A channel's fit while its record grows. An MPO fit costs about a millisecond and a
//! second more of a 3-hour record changes its points by a few parts in 10^5, so the fit is
//! made again only when it could differ: when a point it uses has moved by
//! [`FIT_REFRESH`], when the points or those it uses have changed, or when the record has
//! grown by [`FIT_GROWTH`]. Between, the last fit stands, with the record length it was
//! made on ([`FollowedFit::fitted_samples`]); every fit made is the full search, so a fit
//! shown is always the optimum of the curve it was made on.
//!
//! (Starting the search from the last optimum instead was measured, on an hour at 100 Hz
//! followed 12 s at a time: without the search of supports it kept the old support in
//! 114 of 200 updates where a term had come in, and with it still ended in a slightly
//! worse basin in 14 of 200, some with a spurious rate ramp of 3e-10.)

use crate::analysis::AllanVariance;
use crate::fit::{Fit, FitError, FitOptions, fit_curve, fit_selection};
use crate::model::Term;
use crate::plan::{PlanOptions, TargetStatus, required_samples, target_status_with};

/// Relative change of a used point's variance after which the fit is made again.
pub const FIT_REFRESH: f64 = 1e-3;

/// Relative growth of the record after which the fit is made again whatever the points.
pub const FIT_GROWTH: f64 = 0.01;

/// Whether a fit made on the variances `fitted_avar` of a record of `fitted_samples` could
/// differ on `now` (a record of `samples`): the points are others, the record has grown by
/// [`FIT_GROWTH`], or a point `used` has moved by [`FIT_REFRESH`].
pub fn moved(
    fitted_avar: &[f64],
    fitted_samples: usize,
    now: &AllanVariance,
    samples: usize,
    used: &[bool],
) -> bool {
    fitted_avar.len() != now.points.len()
        || samples as f64 > fitted_samples as f64 * (1.0 + FIT_GROWTH)
        || now
            .points
            .iter()
            .zip(fitted_avar)
            .zip(used)
            .any(|((p, &a), &u)| u && (p.avar / a - 1.0).abs() > FIT_REFRESH)
}

/// The fit of a growing curve, and what it was made on.
#[derive(Debug, Clone, Default)]
pub struct FollowedFit {
    kept: Option<Kept>,
}

#[derive(Debug, Clone)]
struct Kept {
    fit: Fit,
    /// The variance of each point of the curve fitted.
    avar: Vec<f64>,
    samples: usize,
    /// The record length meeting each target with the fit's levels (computed when asked).
    required: Vec<((Term, u64), Option<usize>)>,
}

impl FollowedFit {
    /// The fit of `curve` (a record of `samples`), made again if it could have changed.
    pub fn fit(
        &mut self,
        curve: &AllanVariance,
        options: &FitOptions,
        samples: usize,
    ) -> Result<&Fit, FitError> {
        if self.stale(curve, options, samples)? {
            let fit = fit_curve(curve, options)?;
            self.kept = Some(Kept {
                fit,
                avar: curve.points.iter().map(|p| p.avar).collect(),
                samples,
                required: Vec::new(),
            });
        }
        Ok(&self.kept.as_ref().expect("fitted above").fit)
    }

    fn stale(
        &self,
        curve: &AllanVariance,
        options: &FitOptions,
        samples: usize,
    ) -> Result<bool, FitError> {
        let Some(k) = &self.kept else {
            return Ok(true);
        };
        if k.avar.len() != curve.points.len()
            || samples as f64 > k.samples as f64 * (1.0 + FIT_GROWTH)
            || k.fit.method != options.method
        {
            return Ok(true);
        }
        let used = fit_selection(curve, options)?;
        Ok(used != k.fit.used || moved(&k.avar, k.samples, curve, samples, &used))
    }

    /// The record length the fit shown was made on (0 before the first).
    pub fn fitted_samples(&self) -> usize {
        self.kept.as_ref().map_or(0, |k| k.samples)
    }

    /// Where the fit stands against each target on a record of `samples`
    /// ([`crate::plan::target_status`]; the length meeting a target is kept with the fit).
    pub fn targets(
        &mut self,
        targets: &[(Term, f64)],
        samples: usize,
        options: &PlanOptions,
    ) -> Vec<TargetStatus> {
        let Some(k) = &mut self.kept else {
            return Vec::new();
        };
        let levels = k.fit.coefficients;
        let required = &mut k.required;
        target_status_with(&levels, samples, targets, options, |term, target| {
            let key = (term, target.to_bits());
            if let Some(&(_, n)) = required.iter().find(|(k, _)| *k == key) {
                return n;
            }
            let n = required_samples(&levels, &[(term, target)], options).ok();
            required.push((key, n));
            n
        })
    }
}
