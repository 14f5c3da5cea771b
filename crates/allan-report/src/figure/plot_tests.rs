//! The plot model of a curve made by hand, against what it must hold.

use allan_core::fit::{FitOptions, fit_curve};
use allan_core::units::RateUnit;
use allan_core::{AllanPoint, Estimator, SampleKind, Term};

use super::*;
use crate::figure::input::{CurveInput, PanelStyle, Plotted};
use crate::figure::number;

/// sigma^2 = N^2 / tau + B-floor, exactly, on an octave grid; the last two points beyond
/// the eq. (1) bound.
fn curve() -> AllanVariance {
    let (n, b) = (1e-3f64, 2e-5f64);
    let points = (0..14)
        .map(|k| {
            let tau_s = 0.01 * 2f64.powi(k);
            let avar = n * n / tau_s + Term::B.weight() * b * b;
            AllanPoint {
                m: 1 << k,
                tau_s,
                avar,
                terms: 100,
                rel_error: if k >= 12 { 0.5 } else { 0.02 },
                alpha: None,
                alpha_identified: false,
                edf: None,
                ci: Some((0.9 * avar, 1.1 * avar)),
                averaged: 1,
                response: [1.0; 5],
            }
        })
        .collect();
    AllanVariance {
        estimator: Estimator::default(),
        dt_s: 0.01,
        intervals: 100_000,
        kind: SampleKind::Rate,
        confidence: Some(0.6827),
        points,
        preprocess: None,
    }
}

#[test]
fn panel_holds_the_points_fit_terms_and_tangents_as_computed_by_hand() {
    let c = curve();
    let fit = fit_curve(&c, &FitOptions::default()).unwrap();
    let unit: RateUnit = "deg/s".parse().unwrap();
    let input = CurveInput {
        name: "run".into(),
        rgb: [1, 2, 3],
        curve: &c,
        fits: [Some(&fit), None],
        unit: &unit,
        k2: 4.0,
    };
    let style = PanelStyle {
        quantity: Plotted::Deviation,
        max_error: 0.1,
        intervals: true,
        terms: true,
        tangents: true,
        decorated: Some(0),
    };
    let p = Panel::build(&[input], &style);
    let t = &p.traces[0];
    // Twelve points within the bound are used (filled), two are not.
    assert_eq!((t.filled.len(), t.hollow.len()), (12, 2));
    assert_eq!(t.residuals[0].len(), 12);
    assert!(t.residuals[1].is_empty());
    // Sigma in the drawn unit: y = log10(sqrt(k2 sigma^2)).
    let p0 = &c.points[0];
    assert_eq!(
        t.filled[0],
        [p0.tau_s.log10(), 0.5 * (4.0 * p0.avar).log10()]
    );
    assert_eq!(t.intervals.len(), 14);
    assert!((t.intervals[0][1][1] - 0.5 * (4.4 * p0.avar).log10()).abs() < 1e-12);
    // The fitted line is the fit's polynomial.
    for q in &t.model {
        let want = 0.5 * (4.0 * fit.coefficients.model(10f64.powf(q[0]))).log10();
        assert!((q[1] - want).abs() < 1e-12);
    }
    // x range: the taus and 0.3 decades.
    let (x0, x1) = p.x_bounds.unwrap();
    assert!((x0 - (0.01f64.log10() - 0.3)).abs() < 1e-12);
    assert!((x1 - ((0.01 * 8192.0f64).log10() + 0.3)).abs() < 1e-12);
    // The N term line falls at -1/2 in sigma, the B line is flat; labelled so.
    let slope = |m: &Mark| {
        let (a, b) = (m.path[0], m.path[m.path.len() - 1]);
        (b[1] - a[1]) / (b[0] - a[0])
    };
    let term = |text: &str| p.marks.iter().find(|m| m.text == text);
    assert!((slope(term("N (-0.5)").unwrap()) + 0.5).abs() < 1e-9);
    assert!(slope(term("B (+0)").unwrap()).abs() < 1e-9);
    // Flicker never carries half the model within the bound (it would from 5700 s on):
    // no B tangent, never a bound read where the term does not dominate. N dominates every
    // point: its tangent is the lowest sqrt(avar tau), at the shortest tau, in deg/sqrt(h).
    assert!(!p.marks.iter().any(|m| m.text.starts_with("B ≤")));
    let low = c.points[..12]
        .iter()
        .map(|p| (p.avar * p.tau_s).sqrt())
        .fold(f64::INFINITY, f64::min);
    let n = to_report(&unit, Term::N, low);
    let tangent = p.marks.iter().find(|m| m.text.starts_with("N ≤")).unwrap();
    assert_eq!(tangent.text, format!("N ≤ {} {}", number(n.value), n.unit));
    assert_eq!(p.decorated.as_deref(), Some("run"));
    assert!(p.readout.iter().any(|l| l.starts_with("N = ")));
}
