//! The targets of followed recordings: each channel's uncertainty now and the time still
//! needed, from its MPO fit without the terms it does not resolve, called on when a fit of
//! a followed unit comes in and when the targets change.

use allan_core::TermSet;
use allan_core::fit::{FitMethod, FitOptions};
use allan_core::plan::{PlanOptions, target_status};

use super::*;

impl Model {
    /// The targets of curve `c`'s channel, if its unit is followed, from its MPO fit.
    pub(super) fn follow_targets(&mut self, c: CurveId) {
        let targets = allan_core::plan::parse_targets(&self.settings.follow_targets)
            .unwrap_or_else(|_| crate::app::model::settings::default_targets());
        let (Some(f), Some(s)) = (
            self.follows.get_mut(&c.source),
            self.sources.iter().find(|s| s.id == c.source),
        ) else {
            return;
        };
        let (Some(fit), Some(curve)) = (
            s.fit(c.run, c.channel, FitMethod::Mpo),
            s.curve(c.run, c.channel),
        ) else {
            return;
        };
        let options = PlanOptions {
            dt_s: curve.dt_s,
            estimator: curve.estimator,
            max_error: self.settings.fit.max_error,
            method: FitMethod::Mpo,
        };
        let samples = f.status.as_ref().map_or(curve.intervals, |st| st.samples);
        // A term the fit gave a value but that dominates no point (no tangent touches the
        // curve for it) is not resolved: the targets come from the fit without it, so that
        // they do not swing as it comes and goes between updates.
        let max_error = self.settings.fit.max_error;
        let unresolved = fit
            .terms
            .iter()
            .filter(|&t| fit.coefficients.get(t).is_some_and(|v| v > 0.0))
            .filter(|&t| allan_core::readout::tangent(curve, fit, t, max_error).is_none())
            .fold(TermSet::EMPTY, TermSet::with);
        let levels = if unresolved.is_empty() {
            fit.coefficients
        } else {
            let options = FitOptions {
                method: FitMethod::Mpo,
                terms: unresolved.iter().fold(fit.terms, TermSet::without),
                ..self.settings.fit
            };
            allan_core::fit::fit_curve(curve, &options).map_or(fit.coefficients, |f| f.coefficients)
        };
        f.unresolved.insert(c.channel, unresolved);
        // A term the table's fit does not resolve (set to zero) has no target either,
        // whatever the fit without the unresolved terms made of it: the table and its
        // targets never contradict each other.
        let mut status = target_status(&levels, samples, &targets, &options);
        for t in &mut status {
            if !fit.coefficients.get(t.term).is_some_and(|v| v > 0.0) {
                t.now = None;
                t.samples_needed = None;
            }
        }
        f.targets.insert(c.channel, status);
    }

    /// The targets of every channel of every followed unit again (the targets changed).
    pub(super) fn retarget(&mut self) {
        let curves: Vec<CurveId> = self
            .follows
            .keys()
            .filter_map(|&id| self.source(id))
            .flat_map(|s| {
                (0..s.channels()).map(move |channel| CurveId {
                    source: s.id,
                    channel,
                    run: 0,
                })
            })
            .collect();
        for c in curves {
            self.follow_targets(c);
        }
    }
}
