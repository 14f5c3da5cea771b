//! Numbers near the limits of f64, constant signals, and the whole pipeline (text file ->
//! load -> analyze -> fit) on adversarial series: a result whose every number is finite, or
//! a typed error; never a panic, never a NaN or infinity in a result.

use allan_core::AnalysisError;
use allan_core::load::{Format, TextOptions, load};
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{
    AnalysisOptions, Estimator, FitError, FitOptions, SampleKind, Series, TauGrid, analyze,
    fit_curve,
};
use proptest::prelude::*;

fn white(len: usize) -> Vec<f64> {
    simulate(
        &NoiseSpec {
            n: 1.0,
            ..Default::default()
        },
        1.0,
        len,
        8,
    )
}

fn curve(v: Vec<f64>, est: Estimator) -> Result<allan_core::AllanVariance, AnalysisError> {
    let s = Series::new(v, 0.01, SampleKind::Rate).unwrap();
    analyze(
        &s,
        &AnalysisOptions {
            estimator: est,
            grid: TauGrid::Octave,
            confidence: None,
        },
    )
}

#[test]
fn rates_near_the_limits_are_computed_in_scaled_form() {
    let base = white(4096);
    for est in [
        Estimator::Overlapping,
        Estimator::Total,
        Estimator::Theo1,
        Estimator::ModifiedTotal,
    ] {
        let reference = curve(base.clone(), est).unwrap();
        // 1e150 and 1e-150: the squares of the samples leave f64, the variances do not.
        for scale in [1e150, 1e-150] {
            let c = curve(base.iter().map(|x| x * scale).collect(), est).unwrap();
            for (p, q) in c.points.iter().zip(&reference.points) {
                let want = q.avar * scale * scale;
                assert!(
                    (p.avar / want - 1.0).abs() < 1e-12,
                    "{est} x{scale:e} m={}: {} vs {want}",
                    p.m,
                    p.avar
                );
            }
        }
        // 1e160: the variance itself (about 1e320) is beyond f64: refused, saying so.
        let e = curve(base.iter().map(|x| x * 1e160).collect(), est).unwrap_err();
        assert!(matches!(e, AnalysisError::Range { .. }), "{e}");
        assert!(
            e.to_string().contains("beyond what a 64-bit float holds"),
            "{e}"
        );
        let e = curve(base.iter().map(|x| x * 1e-160).collect(), est).unwrap_err();
        assert!(matches!(e, AnalysisError::Range { .. }), "{e}");
    }
}

#[test]
fn a_constant_signal_is_called_constant() {
    let c = curve(vec![3.25; 1000], Estimator::Overlapping).unwrap();
    assert!(c.points.iter().all(|p| p.avar == 0.0));
    let e = fit_curve(&c, &FitOptions::default()).unwrap_err();
    assert_eq!(e, FitError::Constant);
    assert!(e.to_string().contains("constant"));
}

/// Series bench files can hold: noise, constants, single spikes, steps, values near the
/// f64 limits, and mixtures.
fn adversarial() -> impl Strategy<Value = Vec<f64>> {
    let value = prop_oneof![
        4 => -1e3f64..1e3,
        1 => Just(0.0),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(1e-300),
        1 => Just(f64::MIN_POSITIVE),
        1 => -1e200f64..1e200,
    ];
    prop_oneof![
        proptest::collection::vec(value, 3..400),
        (
            any::<f64>().prop_filter("finite", |v| v.is_finite()),
            3usize..400
        )
            .prop_map(|(v, n)| vec![v; n]),
        (3usize..400, 0usize..400, -1e250f64..1e250).prop_map(|(n, at, spike)| {
            let mut v = vec![1.0; n];
            v[at % n] = spike;
            v
        }),
    ]
}

fn check_pipeline(values: &[f64]) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    let text: String = std::iter::once("x".to_owned())
        .chain(values.iter().map(|v| format!("{v:e}")))
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&path, text).unwrap();
    let table = load(&path, &Format::Text, &TextOptions::default(), &[], None).unwrap();
    let samples = table.columns[0].values.clone();
    assert_eq!(samples.len(), values.len());
    let Ok(series) = Series::new(samples, 0.01, SampleKind::Rate) else {
        return;
    };
    for est in [Estimator::Overlapping, Estimator::Total, Estimator::Theo1] {
        let opts = AnalysisOptions {
            estimator: est,
            ..Default::default()
        };
        match analyze(&series, &opts) {
            Err(_) => {}
            Ok(c) => {
                for p in &c.points {
                    assert!(p.avar.is_finite() && p.avar >= 0.0, "{est}: {p:?}");
                    assert!(p.tau_s.is_finite() && p.rel_error >= 0.0);
                    if let Some((lo, hi)) = p.ci {
                        assert!(lo.is_finite() && hi.is_finite() && lo <= hi, "{p:?}");
                    }
                }
                if let Ok(f) = fit_curve(&c, &FitOptions::default()) {
                    assert!(f.objective.is_finite(), "{est}: {f:?}");
                    for c in f.coefficients.0.iter().flatten() {
                        assert!(c.is_finite() && *c >= 0.0, "{est}: {f:?}");
                    }
                    assert!(f.residuals.iter().flatten().all(|r| r.is_finite()));
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]
    #[test]
    fn load_analyze_fit_never_panics_nor_shows_nan(values in adversarial()) {
        check_pipeline(&values);
    }
}

#[test]
fn a_fit_on_huge_variances_has_a_finite_objective() {
    // Found by the pipeline fuzz target: one spike of 8e131 in 512 rate samples gives
    // variances near 1e260, whose squares (the LS objective) overflowed.
    let mut v = white(512);
    v[300] = 8.004788825403133e131;
    for est in [Estimator::Overlapping, Estimator::TheoH] {
        let c = curve(v.clone(), est).unwrap();
        for method in allan_core::FitMethod::ALL {
            let opts = FitOptions {
                method,
                ..Default::default()
            };
            match fit_curve(&c, &opts) {
                Ok(f) => {
                    assert!(f.objective.is_finite(), "{est} {method}: {}", f.objective);
                    assert!(f.coefficients.0.iter().flatten().all(|x| x.is_finite()));
                }
                Err(e) => assert!(
                    matches!(e, FitError::Range | FitError::NoPoints { .. }),
                    "{est} {method}: {e}"
                ),
            }
        }
    }
}

#[test]
fn intervals_near_the_top_of_f64_stay_finite() {
    // Found by the pipeline fuzz target: a variance of 3.5e307 with EDF 221 had the bounds
    // (inf, inf) (edf x var overflowed before the division).
    let (lo, hi) = allan_core::confidence::chi2_interval(3.515e307, 220.9, 0.683).unwrap();
    assert!(
        lo < 3.515e307 && hi > 3.515e307 && hi.is_finite(),
        "{lo} {hi}"
    );
    assert_eq!(
        allan_core::confidence::chi2_interval(1.7e308, 3.0, 0.683),
        None
    );
}
