//! The planner against simulation: the predicted uncertainty of B and K at the planned
//! length against the scatter of the fitted coefficients over simulated runs of that length.

use allan_core::plan::{PlanError, PlanOptions, predicted_uncertainty, required_samples};
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{
    AnalysisOptions, Estimator, FitMethod, FitOptions, SampleKind, Series, Term, analyze, fit_curve,
};

/// White noise, flicker from about 200 s, rate random walk from about 3000 s (10 Hz).
fn spec() -> NoiseSpec {
    NoiseSpec {
        q: 0.0,
        n: 1.0,
        b: 0.1,
        k: 0.004,
        r: 0.0,
    }
}

const METHODS: [FitMethod; 2] = [FitMethod::Mpo, FitMethod::Wls];

/// Relative rms error of B and K over `seeds` runs of `samples`, per method of `METHODS`.
fn scatter(samples: usize, seeds: u64, dt: f64) -> Vec<[f64; 2]> {
    let s = spec();
    let mut acc = vec![[0.0; 2]; METHODS.len()];
    for seed in 0..seeds {
        let inc = simulate(&s, dt, samples, 300 + seed);
        let series = Series::new(inc, dt, SampleKind::Increments).unwrap();
        let c = analyze(&series, &AnalysisOptions::default()).unwrap();
        for (a, &method) in acc.iter_mut().zip(&METHODS) {
            let opts = FitOptions {
                terms: "NBK".parse().unwrap(),
                method,
                ..Default::default()
            };
            let f = fit_curve(&c, &opts).unwrap();
            for (a, t) in a.iter_mut().zip([Term::B, Term::K]) {
                let e = f.coefficients.get(t).unwrap_or(0.0) / s.get(t) - 1.0;
                *a += e * e / seeds as f64;
            }
        }
    }
    acc.into_iter().map(|a| a.map(f64::sqrt)).collect()
}

#[test]
fn predicted_uncertainty_matches_simulated_scatter() {
    let dt = 0.1;
    let opts = PlanOptions {
        dt_s: dt,
        estimator: Estimator::Overlapping,
        max_error: 0.1,
        method: FitMethod::Mpo,
    };
    let levels = spec().coefficients();
    let n = required_samples(&levels, &[(Term::B, 0.1), (Term::K, 0.2)], &opts).unwrap();
    let hours = n as f64 * dt / 3600.0;
    // 40 runs: the rms of each is known to about 11 %.
    let got = scatter(n, 40, dt);
    for (method, sim) in METHODS.iter().zip(&got) {
        let u = predicted_uncertainty(
            &levels,
            n,
            &PlanOptions {
                method: *method,
                ..opts
            },
        );
        let (b, k) = (u[2].unwrap(), u[3].unwrap());
        eprintln!(
            "{method}: planned {n} samples ({hours:.1} h) for B 10 %, K 20 %: predicted B {b:.3} K {k:.3}, simulated B {:.3} K {:.3}",
            sim[0], sim[1]
        );
        assert!(b <= 0.1 && k <= 0.2, "the plan meets its targets");
        assert!(
            (k / sim[1] - 1.0).abs() < 0.3,
            "{method} K: {k} vs {}",
            sim[1]
        );
        // MPO's B (a robust L1 fit in logarithms) scatters less than the relative least
        // squares it is modelled by: the prediction errs on the long side, by up to 45 %.
        let b_bound = if *method == FitMethod::Mpo { 0.45 } else { 0.3 };
        assert!(
            (b / sim[0] - 1.0).abs() < b_bound,
            "{method} B: {b} vs {}",
            sim[0]
        );
    }
}

#[test]
fn plans_fail_clearly() {
    let opts = PlanOptions {
        dt_s: 0.1,
        estimator: Estimator::Overlapping,
        max_error: 0.1,
        method: FitMethod::Mpo,
    };
    let mut levels = spec().coefficients();
    assert_eq!(
        required_samples(&levels, &[(Term::R, 0.2)], &opts),
        Err(PlanError::NoLevel(Term::R))
    );
    assert_eq!(
        required_samples(&levels, &[(Term::B, 1.5)], &opts),
        Err(PlanError::Target(Term::B, 1.5))
    );
    // A K far below the white noise: beyond two years of data.
    levels.set(Term::K, Some(1e-9));
    assert!(matches!(
        required_samples(&levels, &[(Term::K, 0.2)], &opts),
        Err(PlanError::TooLong { term: Term::K, .. })
    ));
    // More data, less uncertainty.
    let a = predicted_uncertainty(&spec().coefficients(), 1 << 18, &opts);
    let b = predicted_uncertainty(&spec().coefficients(), 1 << 20, &opts);
    assert!(b[2].unwrap() < a[2].unwrap() && b[3].unwrap() < a[3].unwrap());
}

#[test]
fn a_followed_run_of_the_predicted_length_meets_its_targets() {
    // A run followed as it is recorded (10 min at a time): once a third of the length its
    // own fit predicts is in, that prediction is taken; runs of that length then scatter
    // within the targets (the planner's 30 % check, on the levels a followed run fits).
    use allan_core::follow::{FollowedFit, GrowingCurve};
    use allan_core::plan::DEFAULT_TARGETS;
    let dt = 0.1;
    let opts = PlanOptions {
        dt_s: dt,
        estimator: Estimator::Overlapping,
        max_error: 0.1,
        method: FitMethod::Mpo,
    };
    let fit_options = FitOptions {
        terms: "NBK".parse().unwrap(),
        ..Default::default()
    };
    let truth = required_samples(&spec().coefficients(), &DEFAULT_TARGETS, &opts).unwrap();
    let run = simulate(&spec(), dt, 3 * truth, 900);
    let mut curve =
        GrowingCurve::new(SampleKind::Increments, dt, 1.0, &AnalysisOptions::default()).unwrap();
    let mut fit = FollowedFit::default();
    let step = (600.0 / dt) as usize;
    let mut predicted = None;
    for chunk in run.chunks(step) {
        curve.extend(chunk);
        let samples = curve.samples();
        let Ok(c) = curve.curve() else { continue };
        if fit.fit(&c, &fit_options, samples).is_err() {
            continue;
        }
        let status = fit.targets(&DEFAULT_TARGETS, samples, &opts);
        // Both terms resolved: the record the targets need, as predicted now.
        let Some(needed) = status
            .iter()
            .map(|s| s.samples_needed)
            .collect::<Option<Vec<_>>>()
        else {
            continue;
        };
        let total = samples + needed.into_iter().max().unwrap_or(0);
        if 3 * samples >= total {
            predicted = Some((samples, total));
            break;
        }
    }
    let (at, total) = predicted.expect("B and K resolved and a prediction made");
    let got = scatter(total, 40, dt);
    eprintln!(
        "followed to {:.1} h: {:.1} h predicted for B 10 %, K 20 % (from the true levels {:.1} h); runs of that length: B {:.3}, K {:.3} (MPO), B {:.3}, K {:.3} (WLS)",
        at as f64 * dt / 3600.0,
        total as f64 * dt / 3600.0,
        truth as f64 * dt / 3600.0,
        got[0][0],
        got[0][1],
        got[1][0],
        got[1][1]
    );
    // The MPO fit's scatter at the predicted length within its targets, to 30 %.
    assert!(got[0][0] <= 0.1 * 1.3, "B {}", got[0][0]);
    assert!(got[0][1] <= 0.2 * 1.3, "K {}", got[0][1]);
}
