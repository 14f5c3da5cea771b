//! The decorated curve's read-off beside a plot: per term the fitted value and the
//! tangent's bound (said where the fit exceeds it), then the classic readings (σ min and
//! its τ, B from it, N at 1 s, K at 3 s).

use allan_core::AllanVariance;
use allan_core::fit::Fit;
use allan_core::units::{RateUnit, to_report};

use super::input::{CurveInput, PanelStyle};
use super::numfmt::number;
use super::tangent::{Tangent, tangent};

/// The fitted value of `term` in report units, where the fit resolved it.
pub(super) fn fitted(fit: &Fit, unit: &RateUnit, term: allan_core::Term) -> Option<f64> {
    fit.coefficients
        .get(term)
        .map(|v| to_report(unit, term, v).value)
        .filter(|v| *v > 0.0)
}

/// Whether the fitted value exceeds the tangent's bound `bound` (report units) by more
/// than twice the touched point's relative error: the fit then overshoots the curve there
/// (the tangent, the data's own upper bound, contradicts it).
pub(super) fn overshoots(
    curve: &AllanVariance,
    tg: &Tangent,
    fitted: Option<f64>,
    bound: f64,
) -> bool {
    let rel_error = curve
        .points
        .iter()
        .find(|p| (p.tau_s.log10() - tg.log_tau).abs() < 1e-9)
        .map_or(0.0, |p| p.rel_error);
    fitted.is_some_and(|f| bound * (1.0 + 2.0 * rel_error) < f)
}

/// A tangent's label: `B ≤ 25.7 deg/h`, an upper bound as IEEE 952 reads it, and where
/// the fitted value exceeds it, so said.
pub(super) fn tangent_label(
    term: allan_core::Term,
    value: f64,
    overshot: bool,
    unit: &str,
) -> String {
    let text = format!("{} ≤ {} {unit}", term.letter(), number(value));
    if overshot {
        format!("{text} (the fit exceeds it)")
    } else {
        text
    }
}

/// The decorated curve's read-off: per term the fitted value ("not resolved" when the fit
/// set it to zero) and the tangent's bound.
pub(super) fn readout(c: &CurveInput<'_>, style: &PanelStyle) -> Vec<String> {
    let Some(fit) = c.fits[0] else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for t in fit.terms.iter() {
        out.push(
            match fit.coefficients.get(t).map(|v| to_report(c.unit, t, v)) {
                Some(q) if q.value > 0.0 => {
                    format!("{} = {} {}", t.letter(), number(q.value), q.unit)
                }
                _ => format!("{} not resolved", t.letter()),
            },
        );
        if let Some(tg) = tangent(c.curve, fit, t, style.max_error) {
            let q = to_report(c.unit, t, tg.coefficient);
            let text = format!("    tangent ≤ {} {}", number(q.value), q.unit);
            out.push(
                if overshoots(c.curve, &tg, fitted(fit, c.unit, t), q.value) {
                    format!("{text}: the fitted value exceeds this bound (the fit overshoots the curve here)")
                } else {
                    text
                },
            );
        }
    }
    // The classic readings beside the fit (what the CLI's JSON has as `readouts`).
    let r = allan_core::readout::readouts(c.curve, fit, style.max_error);
    let q = |t: allan_core::Term, v: f64| {
        let q = to_report(c.unit, t, v);
        format!("{} {}", number(q.value), q.unit)
    };
    if let (Some(m), Some(tau)) = (r.adev_min, r.tau_adev_min_s) {
        out.push(format!(
            "σ min {} at τ = {} s",
            q(allan_core::Term::B, m),
            number(tau)
        ));
        if let Some(b) = r.b_from_min {
            // Where the fit resolves no flicker floor the minimum is only the deepest point
            // reached: B from it is then an upper bound.
            if fitted(fit, c.unit, allan_core::Term::B).is_some() {
                out.push(format!("    B from it {}", q(allan_core::Term::B, b)));
            } else {
                out.push(format!(
                    "    B from it ≤ {} (no flicker floor fitted: a bound)",
                    q(allan_core::Term::B, b)
                ));
            }
        }
    }
    if let Some(n) = r.n_at_1s {
        out.push(format!("N at 1 s {}", q(allan_core::Term::N, n)));
    }
    if let Some(k) = r.k_at_3s {
        out.push(format!("K at 3 s {}", q(allan_core::Term::K, k)));
    }
    out
}
