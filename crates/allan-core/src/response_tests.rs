//! The responses against the estimators' own code: on a short record the exact expectation
//! of a quadratic form `q` under a covariance `S = L L^T` is `sum_j q(L e_j)` (the trace of
//! `A S`), and a deterministic ramp gives `q(mu)`. Q, N, K have exact covariances of the
//! output at the samples (white; Brownian, `min(i, j)`; integrated Brownian,
//! `s^2 t / 2 - s^3 / 6` for `s <= t`); the estimator computes its own value.

use super::*;
use crate::phase::{Phase, PhaseData};
use crate::theo::theo1;
use crate::total::total_variance;

/// The estimator's value on the output `x` (sample units, dt = 1).
fn value(est: Estimator, x: &[f64], m: usize) -> f64 {
    match est.family() {
        crate::estimator::Family::Allan => {
            let ph = Phase {
                data: PhaseData::Wide(x.to_vec()),
                to_rate: 1.0,
            };
            est.variance(&ph, m).0
        }
        crate::estimator::Family::Total => {
            let (v, _, b) = total_variance(est, x, m);
            assert_eq!(b, 1, "no pre-averaging on a short record");
            v
        }
        crate::estimator::Family::Theo => theo1(x, m).0,
    }
}

/// Lower Cholesky factor of the covariance `cov(i, j)` of `x_0 .. x_{n-1}`.
fn cholesky(n: usize, cov: impl Fn(usize, usize) -> f64) -> Vec<Vec<f64>> {
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                l[i][i] = (cov(i, i) - s).max(0.0).sqrt();
            } else if l[j][j] > 0.0 {
                l[i][j] = (cov(i, j) - s) / l[j][j];
            }
        }
    }
    l
}

/// The exact expectation of `est` at `m` on `n` points under `term` (unit coefficient).
fn expectation(est: Estimator, term: Term, n: usize, m: usize) -> f64 {
    if term == Term::R {
        let mu: Vec<f64> = (0..n).map(|i| (i * i) as f64 / 2.0).collect();
        return value(est, &mu, m);
    }
    // x_0 is held at 0 by the Brownian forms; a white error has its own variance there too.
    let cov = |i: usize, j: usize| -> f64 {
        let (s, t) = (i.min(j) as f64, i.max(j) as f64);
        match term {
            Term::Q => f64::from(i == j),
            Term::N => s,
            Term::K => s * s * t / 2.0 - s * s * s / 6.0,
            _ => unreachable!(),
        }
    };
    let l = cholesky(n, cov);
    (0..n)
        .map(|j| {
            let col: Vec<f64> = (0..n).map(|i| l[i][j]).collect();
            value(est, &col, m)
        })
        .sum()
}

#[test]
fn responses_equal_the_estimators_expectations() {
    let n = 97;
    let cases: &[(Estimator, &[usize])] = &[
        (Estimator::Overlapping, &[1, 3, 8, 20]),
        (Estimator::NonOverlapping, &[1, 4, 16]),
        (Estimator::Modified, &[1, 2, 5, 16]),
        (Estimator::OverlappingHadamard, &[1, 3, 10]),
        (Estimator::Hadamard, &[2, 8]),
        (Estimator::Total, &[1, 2, 7, 30, 48]),
        (Estimator::ModifiedTotal, &[1, 2, 5, 16]),
        (Estimator::HadamardTotal, &[1, 2, 5, 16]),
        (Estimator::Theo1, &[10, 12, 20, 40]),
    ];
    for &(est, ms) in cases {
        for &m in ms {
            let r = response(est, m, n);
            let tau = est.tau_ratio() * m as f64;
            for term in [Term::Q, Term::N, Term::K, Term::R] {
                let want = expectation(est, term, n, m);
                let got = r[term.index()] * term.weight() * tau.powi(term.exponent());
                let scale = want
                    .abs()
                    .max(1e-12 * term.weight() * tau.powi(term.exponent()));
                assert!(
                    (got - want).abs() <= 1e-8 * scale,
                    "{est} m = {m} {term}: response gives {got:e}, the estimator {want:e}"
                );
            }
        }
    }
}

#[test]
fn allan_variance_responds_one_and_hadamard_cancels_the_ramp() {
    for m in [1, 2, 7, 1000, 100_000] {
        let r = response(Estimator::Overlapping, m, 1 << 22);
        for t in Term::ALL {
            assert!(
                (r[t.index()] - 1.0).abs() < 1e-9,
                "m = {m} {t}: {}",
                r[t.index()]
            );
        }
        assert_eq!(
            response(Estimator::OverlappingHadamard, m, 0)[Term::R.index()],
            0.0
        );
    }
    assert_eq!(
        response(Estimator::HadamardTotal, 8, 0)[Term::R.index()],
        0.0
    );
    // Known closed forms: MVAR of white phase is 3 Q^2 / (m tau^2) (1/m of OAVAR); OHVAR's
    // is 10 Q^2 / (3 tau^2), white rate the same as OAVAR.
    let mvar = response(Estimator::Modified, 40, 0);
    assert!((mvar[Term::Q.index()] - 1.0 / 40.0).abs() < 1e-12);
    let oh = response(Estimator::OverlappingHadamard, 5, 0);
    assert!((oh[Term::Q.index()] - 10.0 / 9.0).abs() < 1e-12);
    assert!((oh[Term::N.index()] - 1.0).abs() < 1e-12);
}

#[test]
fn extrapolated_responses_match_exact_sums() {
    for (est, m) in [
        (Estimator::Modified, 1024),
        (Estimator::Theo1, 1 << 16),
        (Estimator::ModifiedTotal, 96),
        (Estimator::HadamardTotal, 96),
    ] {
        let exact = form(est, m, 0).response(&Term::ALL);
        let got = response(est, m, 0);
        for t in Term::ALL {
            let (e, g) = (exact[t.index()], got[t.index()]);
            assert!(
                (e - g).abs() <= 2e-4 * e.abs().max(1e-6),
                "{est} m = {m} {t}: extrapolated {g}, exact {e}"
            );
        }
    }
    // TOTVAR's end terms sampled by blocks against all of them.
    let (m, n) = (10_000, 60_000);
    let mut all = total_form(m, n);
    let sampled = all.response(&Term::ALL);
    all.combs.truncate(1);
    let exact = {
        let mi = m as i64;
        for c in 1..m as i64 {
            all.combs.push((
                2.0,
                vec![(0, 2.0), (mi - c, -1.0), (c, -2.0), (c + mi, 1.0)],
            ));
        }
        all.response(&Term::ALL)
    };
    for t in Term::ALL {
        let (e, g) = (exact[t.index()], sampled[t.index()]);
        assert!((e - g).abs() <= 1e-4 * e.abs(), "totvar {t}: {g} vs {e}");
    }
}

#[test]
fn modified_variance_tends_to_its_known_ratios() {
    // Far beyond the exact sums (m = 2^20): white phase 1/m, white rate 1/2, flicker 0.674
    // and random walk 0.825 of the Allan variance (SP 1065's Mod sigma / sigma ratios), the
    // ramp the same.
    let m = 1 << 20;
    let r = response(Estimator::Modified, m, 0);
    let want = [1.0 / m as f64, 0.5, 0.6746, 0.8250, 1.0];
    for t in Term::ALL {
        let (g, w) = (r[t.index()], want[t.index()]);
        assert!((g / w - 1.0).abs() < 2e-4, "{t}: {g} vs {w}");
    }
}
