//! The bootstrap uncertainty against the real scatter of the estimates over independent
//! simulated runs (the simulation's known truth).

use allan_core::fit::coefficient_uncertainty;
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{
    AnalysisOptions, FitMethod, FitOptions, SampleKind, Series, Term, TermSet, analyze, fit_curve,
};

#[test]
fn bootstrap_uncertainty_matches_the_scatter_between_runs() {
    let spec = NoiseSpec {
        q: 0.05,
        n: 1.0,
        b: 0.3,
        k: 0.0,
        r: 0.0,
    };
    let (dt, len) = (0.004, 1 << 18);
    let opts = FitOptions {
        method: FitMethod::Mpo,
        terms: "QNB".parse::<TermSet>().unwrap(),
        ..Default::default()
    };
    let mut estimates: Vec<[f64; 2]> = Vec::new();
    let mut first = None;
    for seed in 0..24u64 {
        let s = Series::new(simulate(&spec, dt, len, seed), dt, SampleKind::Increments).unwrap();
        let curve = analyze(&s, &AnalysisOptions::default()).unwrap();
        let f = fit_curve(&curve, &opts).unwrap();
        estimates.push([
            f.coefficients.get(Term::N).unwrap(),
            f.coefficients.get(Term::B).unwrap(),
        ]);
        if first.is_none() {
            first = Some(curve);
        }
    }
    let u = coefficient_uncertainty(first.as_ref().unwrap(), &opts, 200, 1).unwrap();
    for (j, term) in [Term::N, Term::B].into_iter().enumerate() {
        let n = estimates.len() as f64;
        let mean = estimates.iter().map(|e| e[j]).sum::<f64>() / n;
        let sd = (estimates.iter().map(|e| (e[j] - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let ub = u[term.index()].unwrap();
        eprintln!(
            "{term}: scatter over 24 runs {sd:.3e}, bootstrap {ub:.3e} (ratio {:.2})",
            ub / sd
        );
        assert!(
            ub / sd > 0.5 && ub / sd < 2.0,
            "{term}: bootstrap {ub} vs scatter {sd}"
        );
    }
    assert_eq!(u[Term::K.index()], None);
}
