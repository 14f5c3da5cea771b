//! Every estimator estimates the same Q N B K: simulated runs of known truth fitted through
//! each estimator's own model ([`allan_core::response`]) recover the coefficients as the
//! overlapping Allan variance does on the same seeds; fitted with the Allan polynomial
//! (before issue 21) the modified and Theo estimators miss them by tens of per cent.

use allan_core::fit::fit_as_allan;
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{
    AnalysisOptions, Estimator, FitOptions, SampleKind, Series, Term, TermSet, analyze, fit_curve,
};

/// Two gyro-like runs at 100 Hz, 2^18 samples (44 min; the fits reach about 50 s): Q N B
/// (N crosses Q at 0.27 s and B at 6.3 s) and N K (K crosses N at 4.3 s).
const SHORT_END: NoiseSpec = NoiseSpec {
    q: 3e-4,
    n: 1e-3,
    b: 6e-4,
    k: 0.0,
    r: 0.0,
};
const LONG_END: NoiseSpec = NoiseSpec {
    q: 0.0,
    n: 1e-3,
    b: 0.0,
    k: 4e-4,
    r: 0.0,
};
const SEEDS: u64 = 3;

/// Mean relative error of each of `terms` over the runs: with the estimator's own model,
/// and with the Allan polynomial.
fn errors(
    est: Estimator,
    runs: &[Series],
    spec: &NoiseSpec,
    terms: TermSet,
) -> (Vec<f64>, Vec<f64>) {
    let fit = FitOptions {
        terms,
        ..Default::default()
    };
    let k = terms.len();
    let (mut own, mut allan) = (vec![0.0; k], vec![0.0; k]);
    for series in runs {
        let options = AnalysisOptions {
            estimator: est,
            ..Default::default()
        };
        let curve = analyze(series, &options).unwrap();
        let c = fit_curve(&curve, &fit).unwrap().coefficients;
        let a = fit_as_allan(&curve, &fit).unwrap();
        for (i, t) in terms.iter().enumerate() {
            let truth = spec.get(t);
            own[i] += (c.get(t).unwrap() / truth - 1.0) / runs.len() as f64;
            allan[i] += (a.get(t).unwrap() / truth - 1.0) / runs.len() as f64;
        }
    }
    (own, allan)
}

fn runs(spec: &NoiseSpec, seed: u64) -> Vec<Series> {
    let dt = 0.01;
    (0..SEEDS)
        .map(|k| {
            let inc = simulate(spec, dt, 1 << 18, seed + k);
            Series::new(inc, dt, SampleKind::Increments).unwrap()
        })
        .collect()
}

/// Every estimator's errors within OAVAR's on the same runs and `margin` (per term).
fn within_oavar(spec: &NoiseSpec, terms: &str, margin: &[f64], seed: u64) {
    let terms: TermSet = terms.parse().unwrap();
    let runs = runs(spec, seed);
    let (reference, _) = errors(Estimator::Overlapping, &runs, spec, terms);
    for est in Estimator::ALL {
        let (own, allan) = errors(est, &runs, spec, terms);
        eprintln!("{terms} {est}: own model {own:+.3?}, Allan polynomial {allan:+.3?}");
        for (i, t) in terms.iter().enumerate() {
            let tolerance = reference[i].abs() + margin[i];
            assert!(
                own[i].abs() <= tolerance,
                "{est} {t}: {:+.1} % with its own model (OAVAR {:+.1} %)",
                100.0 * own[i],
                100.0 * reference[i]
            );
        }
        // Without the models the modified and Theo estimators miss some term beyond these
        // tolerances (the test can tell).
        if matches!(
            est,
            Estimator::Modified | Estimator::ModifiedTotal | Estimator::Theo1 | Estimator::TheoBr
        ) {
            let missed = (0..allan.len()).any(|i| allan[i].abs() > reference[i].abs() + margin[i]);
            assert!(missed, "{est}: {terms} with the Allan polynomial {allan:?}");
        }
    }
}

#[test]
fn every_estimator_recovers_q_n_b_as_oavar_does() {
    within_oavar(&SHORT_END, "QNB", &[0.02, 0.02, 0.15], 900);
}

#[test]
fn every_estimator_recovers_n_k_as_oavar_does() {
    within_oavar(&LONG_END, "NK", &[0.02, 0.2], 950);
}

#[test]
fn a_hadamard_variance_does_not_estimate_a_ramp() {
    let spec = NoiseSpec {
        n: 1e-3,
        r: 1e-5,
        ..Default::default()
    };
    let inc = simulate(&spec, 0.01, 1 << 18, 5);
    let series = Series::new(inc, 0.01, SampleKind::Increments).unwrap();
    for est in [
        Estimator::OverlappingHadamard,
        Estimator::Hadamard,
        Estimator::HadamardTotal,
    ] {
        let curve = analyze(
            &series,
            &AnalysisOptions {
                estimator: est,
                ..Default::default()
            },
        )
        .unwrap();
        let fit = fit_curve(&curve, &FitOptions::default()).unwrap();
        assert!(fit.not_estimable.contains(Term::R), "{est}");
        assert_eq!(fit.coefficients.get(Term::R), None, "{est}");
        assert!(!fit.terms.contains(Term::R));
        let n = fit.coefficients.get(Term::N).unwrap();
        assert!((n / 1e-3 - 1.0).abs() < 0.03, "{est}: N {n}");
    }
    // The Allan variance sees it.
    let curve = analyze(&series, &AnalysisOptions::default()).unwrap();
    let fit = fit_curve(&curve, &FitOptions::default()).unwrap();
    assert!(fit.not_estimable.is_empty());
    let r = fit.coefficients.get(Term::R).unwrap();
    assert!((r / 1e-5 - 1.0).abs() < 0.3, "R {r}");
}

#[test]
fn a_fit_that_misses_its_points_is_marked() {
    let run = &runs(&SHORT_END, 990)[0];
    let curve = analyze(run, &AnalysisOptions::default()).unwrap();
    let fit = |terms: &str| {
        fit_curve(
            &curve,
            &FitOptions {
                terms: terms.parse().unwrap(),
                ..Default::default()
            },
        )
        .unwrap()
    };
    // The three terms the run has: every used point within its interval and 5 %.
    let good = fit("QNB");
    assert!(!good.misses_points(), "misfit {}", good.misfit);
    // White noise alone cannot follow the quantization at short tau nor the flicker floor.
    let bad = fit("N");
    assert!(bad.misses_points(), "misfit {}", bad.misfit);
    let worst = curve
        .points
        .iter()
        .zip(&bad.residuals)
        .zip(&bad.used)
        .filter(|(_, u)| **u)
        .filter_map(|((_, r), _)| *r)
        .fold(0.0f64, |a, r| a.max(r.abs()));
    assert!(worst > 0.5, "the worst ln residual {worst}");
}
