//! Gauss-Markov terms: the closed form against a direct integration of the definition, the
//! filter parameters and the simulation against their definitions, and the model fit
//! against a simulation's known truth.

use allan_core::gauss_markov::{GaussMarkov, ModelError, ModelSpec, fit_model, simulate};
use allan_core::{AnalysisOptions, Estimator, FitOptions, SampleKind, analyze_samples, fit_curve};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

/// The variance of the average over `tau` of a rate with autocovariance `r`:
/// `V(tau) = (2 / tau^2) int_0^tau (tau - h) r(h) dh`, by Simpson's rule.
fn average_variance(r: impl Fn(f64) -> f64, tau: f64) -> f64 {
    let n = 40_000;
    let h = tau / n as f64;
    let f = |x: f64| (tau - x) * r(x);
    let mut s = f(0.0) + f(tau);
    for k in 1..n {
        s += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    2.0 / (tau * tau) * s * h / 3.0
}

#[test]
fn the_closed_form_is_the_definition() {
    // AVAR = V(tau) - cov(first average, second) = 2 V(tau) - 2 V(2 tau).
    let gm = GaussMarkov {
        sigma: 2e-3,
        tau_c_s: 10.0,
    };
    let r = |h: f64| gm.sigma * gm.sigma * (-h / gm.tau_c_s).exp();
    for x in [0.02, 0.3, 1.0, 3.0, 30.0, 300.0] {
        let tau = x * gm.tau_c_s;
        let direct = 2.0 * average_variance(r, tau) - 2.0 * average_variance(r, 2.0 * tau);
        let closed = gm.avar(tau);
        assert!(
            (closed / direct - 1.0).abs() < 1e-6,
            "tau/T_c = {x}: {closed} vs {direct}"
        );
    }
    // The limits: a rate random walk K^2 tau/3 (K^2 = q_c) below, white noise
    // 2 sigma^2 T_c / tau above; the series below 1e-3 T_c joins the closed form.
    let k_like = gm.q_c() * 1e-4 / 3.0;
    assert!((gm.avar(1e-4) / k_like - 1.0).abs() < 1e-4);
    let n_like = 2.0 * gm.sigma * gm.sigma * gm.tau_c_s / 1e6;
    assert!((gm.avar(1e6) / n_like - 1.0).abs() < 1e-4);
    let (below, above) = (gm.avar(0.999e-2), gm.avar(1.001e-2));
    assert!(below < above && (above / below - 1.0) < 3e-3);
}

#[test]
fn the_filter_parameters_and_the_simulation_agree() {
    let gm = GaussMarkov {
        sigma: 0.5,
        tau_c_s: 0.1,
    };
    let dt = 0.01;
    let phi = gm.phi(dt);
    assert!((phi - (-0.1f64).exp()).abs() < 1e-15);
    assert!((gm.q_d(dt) - 0.25 * (1.0 - phi * phi)).abs() < 1e-15);
    assert!((gm.q_c() - 2.0 * 0.25 / 0.1).abs() < 1e-12);
    let x = simulate(&gm, dt, 400_000, 5);
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    let lag1 = x
        .windows(2)
        .map(|w| (w[0] - mean) * (w[1] - mean))
        .sum::<f64>()
        / (n - 1.0)
        / var;
    assert!((var / 0.25 - 1.0).abs() < 0.05, "variance {var}");
    assert!(
        (lag1 - phi).abs() < 0.01,
        "lag-1 correlation {lag1} against phi {phi}"
    );
}

/// White rate noise of density `n` plus the terms `gms`, `len` samples every `dt` s.
fn white_plus(n: f64, gms: &[GaussMarkov], dt: f64, len: usize, seed: u64) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let sd = n / dt.sqrt();
    let mut x: Vec<f64> = (0..len)
        .map(|_| {
            let w: f64 = StandardNormal.sample(&mut rng);
            sd * w
        })
        .collect();
    for (k, g) in gms.iter().enumerate() {
        for (v, s) in x
            .iter_mut()
            .zip(simulate(g, dt, len, seed * 31 + k as u64 + 1))
        {
            *v += s;
        }
    }
    x
}

#[test]
fn white_noise_and_one_term_are_found() {
    // Issue 36's truth: N = 1e-3 u/sqrt(s), GM(2e-3 u/s, 10 s), 2^21 samples at 100 Hz.
    let (dt, n) = (0.01, 1e-3);
    let truth = GaussMarkov {
        sigma: 2e-3,
        tau_c_s: 10.0,
    };
    let spec: ModelSpec = "N+GM".parse().unwrap();
    let options = FitOptions::default();
    // Ten seeds (the targets hold for each: N 0.4 %, sigma 4 %, T_c 11 % at worst
    // when this was written).
    for seed in 10..20 {
        let x = white_plus(n, &[truth], dt, 1 << 21, seed);
        let curve =
            analyze_samples(x, dt, SampleKind::Rate, 1.0, &AnalysisOptions::default()).unwrap();
        let fit = fit_model(&curve, spec, &options).unwrap();
        let got_n = fit.coefficients.get(allan_core::Term::N).unwrap();
        let [gm] = fit.gauss_markov.as_slice() else {
            panic!("one term: {fit:?}")
        };
        assert!((got_n / n - 1.0).abs() < 0.03, "seed {seed}: N {got_n}");
        assert!(
            (gm.term.sigma / truth.sigma - 1.0).abs() < 0.10,
            "seed {seed}: sigma {}",
            gm.term.sigma
        );
        assert!(
            (gm.term.tau_c_s / truth.tau_c_s - 1.0).abs() < 0.15,
            "seed {seed}: T_c {}",
            gm.term.tau_c_s
        );
        assert!(gm.resolved);
        // The model draws the curve; the five-term polynomial cannot draw the hump.
        let poly = fit_curve(&curve, &options).unwrap();
        assert!(
            fit.misfit < 3.0 && fit.misfit < poly.misfit,
            "seed {seed}: {} against {}",
            fit.misfit,
            poly.misfit
        );
    }
}

#[test]
fn two_terms_are_found_and_ordered() {
    let dt = 0.01;
    let truth = [
        GaussMarkov {
            sigma: 3e-3,
            tau_c_s: 0.5,
        },
        GaussMarkov {
            sigma: 1e-3,
            tau_c_s: 30.0,
        },
    ];
    let x = white_plus(1e-3, &truth, dt, 1 << 21, 9);
    let curve = analyze_samples(x, dt, SampleKind::Rate, 1.0, &AnalysisOptions::default()).unwrap();
    let fit = fit_model(&curve, "N+2GM".parse().unwrap(), &FitOptions::default()).unwrap();
    assert_eq!(fit.gauss_markov.len(), 2);
    for (got, want) in fit.gauss_markov.iter().zip(&truth) {
        assert!(
            (got.term.sigma / want.sigma - 1.0).abs() < 0.15,
            "{got:?} against {want:?}"
        );
        assert!(
            (got.term.tau_c_s / want.tau_c_s - 1.0).abs() < 0.25,
            "{got:?} against {want:?}"
        );
    }
}

#[test]
fn a_term_beyond_the_curve_is_not_resolved_and_other_estimators_are_refused() {
    // T_c of 1e5 s on a 2.8 h record: only its rate-random-walk side is seen.
    let dt = 0.01;
    let truth = GaussMarkov {
        sigma: 2e-2,
        tau_c_s: 1e5,
    };
    let x = white_plus(1e-3, &[truth], dt, 1 << 20, 4);
    let curve = analyze_samples(
        x.clone(),
        dt,
        SampleKind::Rate,
        1.0,
        &AnalysisOptions::default(),
    )
    .unwrap();
    let fit = fit_model(&curve, "N+GM".parse().unwrap(), &FitOptions::default()).unwrap();
    assert!(
        fit.gauss_markov.iter().all(|g| !g.resolved),
        "{:?}",
        fit.gauss_markov
    );
    let mvar = AnalysisOptions {
        estimator: Estimator::Modified,
        ..Default::default()
    };
    let curve = analyze_samples(x, dt, SampleKind::Rate, 1.0, &mvar).unwrap();
    assert!(matches!(
        fit_model(&curve, "N+GM".parse().unwrap(), &FitOptions::default()),
        Err(ModelError::Estimator(Estimator::Modified))
    ));
}

#[test]
fn a_model_of_the_polynomials_terms_is_the_polynomial() {
    // White noise N plus a rate random walk K, simulated: the model N+K finds both (the
    // columns carry C_n: K^2 tau / 3), and its curve is the polynomial's.
    let dt = 0.01;
    let spec = allan_core::sim::NoiseSpec {
        n: 1e-3,
        k: 2e-4,
        ..Default::default()
    };
    let increments = allan_core::sim::simulate(&spec, dt, 1 << 21, 21);
    let curve = analyze_samples(
        increments,
        dt,
        SampleKind::Increments,
        1.0,
        &AnalysisOptions::default(),
    )
    .unwrap();
    let fit = fit_model(&curve, "N+K".parse().unwrap(), &FitOptions::default()).unwrap();
    let (n, k) = (
        fit.coefficients.get(allan_core::Term::N).unwrap(),
        fit.coefficients.get(allan_core::Term::K).unwrap(),
    );
    assert!((n / 1e-3 - 1.0).abs() < 0.03, "N {n}");
    assert!((k / 2e-4 - 1.0).abs() < 0.25, "K {k}");
    assert!(fit.misfit < 3.0, "misfit {}", fit.misfit);
    for p in &curve.points {
        let poly = fit.coefficients.model_with(p.tau_s, &p.response);
        assert!((fit.avar_at(p) / poly - 1.0).abs() < 1e-12);
    }
}
