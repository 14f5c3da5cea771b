//! The simulator's known truth: each term alone gives its polynomial term, and the fits
//! recover the coefficients of simulated runs.

use allan_core::confidence::relative_error;
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{
    AnalysisOptions, FitMethod, FitOptions, SampleKind, Series, Term, TermSet, analyze, fit_curve,
};

fn curve(spec: &NoiseSpec, dt: f64, len: usize, seed: u64) -> allan_core::AllanVariance {
    let inc = simulate(spec, dt, len, seed);
    let series = Series::new(inc, dt, SampleKind::Increments).unwrap();
    analyze(
        &series,
        &AnalysisOptions {
            confidence: None,
            ..Default::default()
        },
    )
    .unwrap()
}

/// Mean over seeds of sigma^2 / p^2 at each point with eq. (1) error <= 0.1.
fn ratios(spec: &NoiseSpec, dt: f64, len: usize, seeds: u64) -> Vec<(usize, f64, f64)> {
    let truth = spec.coefficients();
    let mut acc: Vec<(usize, f64, f64)> = Vec::new();
    for seed in 0..seeds {
        let c = curve(spec, dt, len, 100 + seed);
        for (i, p) in c.points.iter().filter(|p| p.rel_error <= 0.1).enumerate() {
            let r = p.avar / truth.model(p.tau_s) / seeds as f64;
            if seed == 0 {
                acc.push((p.m, r, relative_error(len, p.m) / (seeds as f64).sqrt()));
            } else {
                acc[i].1 += r;
            }
        }
    }
    acc
}

#[test]
fn each_term_alone_gives_its_polynomial_term() {
    let dt = 0.01;
    let len = 1 << 17;
    let one = |t: Term, v: f64| {
        let mut s = NoiseSpec::default();
        match t {
            Term::Q => s.q = v,
            Term::N => s.n = v,
            Term::B => s.b = v,
            Term::K => s.k = v,
            Term::R => s.r = v,
        }
        s
    };
    for t in Term::ALL {
        let spec = one(t, 0.37);
        let seeds = if t == Term::R { 1 } else { 8 };
        for (m, ratio, err) in ratios(&spec, dt, len, seeds) {
            eprintln!(
                "{t} m = {m:>5}: sigma^2 / p^2 = {ratio:.4} (eq. 1 error of the mean {err:.4})"
            );
            match t {
                // A ramp is deterministic: exact.
                Term::R => assert!((ratio - 1.0).abs() < 1e-9, "{t} m={m}: {ratio}"),
                // Flicker is 1/f only asymptotically: from m = 8 on within 10 %.
                Term::B => {
                    if m >= 8 {
                        assert!((ratio - 1.0).abs() < 0.1 + 4.0 * err, "{t} m={m}: {ratio}");
                    }
                }
                _ => assert!(
                    (ratio - 1.0).abs() < 4.0 * err + 1e-3,
                    "{t} m={m}: {ratio} (err {err})"
                ),
            }
        }
    }
}

/// A gyro-like run at 250 Hz: quantization up to ~0.05 s, white noise to ~5 s, flicker
/// beyond (crossovers 3Q^2/N^2 = 0.05 s and N^2 / (0.4413 B^2) = 5 s).
fn gyro_spec() -> NoiseSpec {
    NoiseSpec {
        q: (0.05f64 / 3.0).sqrt(),
        n: 1.0,
        b: (1.0 / (0.441_271 * 5.0f64)).sqrt(),
        k: 0.0,
        r: 0.0,
    }
}

#[test]
fn fits_recover_simulated_coefficients() {
    let spec = gyro_spec();
    let dt = 0.004;
    let len = 1 << 21;
    for seed in [1u64, 2, 3] {
        let c = curve(&spec, dt, len, seed);
        for terms in ["QNB", "QNBKR"] {
            let terms: TermSet = terms.parse().unwrap();
            let opts = FitOptions {
                method: FitMethod::Mpo,
                terms,
                ..Default::default()
            };
            let f = fit_curve(&c, &opts).unwrap();
            let got = |t: Term| f.coefficients.get(t).unwrap();
            let rel = |t: Term| got(t) / spec.get(t) - 1.0;
            eprintln!(
                "seed {seed} {terms}: Q {:+.2} %  N {:+.2} %  B {:+.2} %  K {:.2e}  R {:.2e}  objective {:.3}",
                100.0 * rel(Term::Q),
                100.0 * rel(Term::N),
                100.0 * rel(Term::B),
                f.coefficients.get(Term::K).unwrap_or(0.0),
                f.coefficients.get(Term::R).unwrap_or(0.0),
                f.objective
            );
            assert!(rel(Term::Q).abs() < 0.03, "Q off by {:.3}", rel(Term::Q));
            assert!(rel(Term::N).abs() < 0.03, "N off by {:.3}", rel(Term::N));
            assert!(rel(Term::B).abs() < 0.08, "B off by {:.3}", rel(Term::B));
        }
    }
}
