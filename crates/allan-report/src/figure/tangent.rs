//! The IEEE 952 slope reading as drawn: the core's tangent ([`allan_core::readout`]: through
//! points where its term dominates the fit, within the bound, not band-limited) with the
//! path of the term's model through the point it touches.

use allan_core::fit::Fit;
use allan_core::{AllanVariance, Term, readout};

/// A tangent of term `term` in log10 sigma^2 against log10 tau.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangent {
    /// The term whose line this is.
    pub term: Term,
    /// log10 tau of the point it touches.
    pub log_tau: f64,
    /// The coefficient read off, in the curve's rate unit (Q u, N u/sqrt(s), ...): an upper
    /// bound, as in IEEE 952.
    pub coefficient: f64,
}

impl Tangent {
    /// log10 sigma^2 on the tangent at log10 tau `x`: the term's model under the curve's
    /// estimator (a straight line of the term's slope for the Allan variance).
    pub fn at(&self, curve: &AllanVariance, x: f64) -> f64 {
        let tau = 10f64.powf(x);
        let r = curve.response_at(tau)[self.term.index()];
        (self.term.value(self.coefficient, tau) * r).log10()
    }
}

/// The tangent of `term` to `curve` beside `fit`, `None` where no point qualifies (then
/// there is no read-off).
pub fn tangent(curve: &AllanVariance, fit: &Fit, term: Term, max_error: f64) -> Option<Tangent> {
    readout::tangent(curve, fit, term, max_error).map(|t| Tangent {
        term,
        log_tau: t.tau_s.log10(),
        coefficient: t.coefficient,
    })
}
