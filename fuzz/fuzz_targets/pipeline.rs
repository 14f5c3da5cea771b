//! Any bytes as a series (8 bytes a value; non-finite values dropped), through analyze
//! (the estimator and input kind chosen by the first byte) and the three fits: a result
//! whose every number is finite, or a typed error.
#![no_main]

use allan_core::{
    AnalysisOptions, Estimator, FitMethod, FitOptions, SampleKind, Series, analyze, fit_curve,
};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&sel, body)) = data.split_first() else {
        return;
    };
    let values: Vec<f64> = body
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .filter(|v| v.is_finite())
        .collect();
    let kind = [SampleKind::Rate, SampleKind::Increments, SampleKind::Angle][sel as usize % 3];
    let est = Estimator::ALL[(sel as usize / 3) % Estimator::ALL.len()];
    let Ok(series) = Series::new(values, 0.01, kind) else {
        return;
    };
    let opts = AnalysisOptions {
        estimator: est,
        ..Default::default()
    };
    let Ok(curve) = analyze(&series, &opts) else {
        return;
    };
    for p in &curve.points {
        assert!(p.avar.is_finite() && p.avar >= 0.0, "{p:?}");
        if let Some((lo, hi)) = p.ci {
            assert!(lo.is_finite() && hi.is_finite() && lo <= hi, "{p:?}");
        }
    }
    for method in FitMethod::ALL {
        let fit = FitOptions {
            method,
            ..Default::default()
        };
        if let Ok(f) = fit_curve(&curve, &fit) {
            assert!(f.objective.is_finite());
            assert!(
                f.coefficients
                    .0
                    .iter()
                    .flatten()
                    .all(|c| c.is_finite() && *c >= 0.0)
            );
        }
    }
});
