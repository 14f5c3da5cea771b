//! Q N B K recovered through every estimator, fitted with the Allan polynomial (as before
//! issue 21) and with each estimator's own model ([`allan_core::response`]), on the same
//! simulated runs.
//!
//! `cargo run --release -p allan-core --example estimator_recovery [seeds]`
//!
//! A gyro-like run of 2^21 samples at 250 Hz (8389 s): Q 2e-4, N 1e-3, B 3e-4, K 3e-5 (rate
//! unit u/s; N crosses Q at 0.12 s, B at 25 s; K crosses B at 130 s), octave grid, MPO on
//! QNBK within the bound 0.1. Prints the mean relative error of each coefficient over the
//! seeds and its spread between them.

use allan_core::fit::fit_as_allan;
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{
    AnalysisOptions, Estimator, FitOptions, SampleKind, Series, Term, TermSet, analyze, fit_curve,
};

const TERMS: [Term; 4] = [Term::Q, Term::N, Term::B, Term::K];

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .map_or(4, |s| s.parse().expect("seeds"));
    let spec = NoiseSpec {
        q: 2e-4,
        n: 1e-3,
        b: 3e-4,
        k: 3e-5,
        r: 0.0,
    };
    let dt = 0.004;
    let len = 1 << 21;
    let fit = FitOptions {
        terms: "QNBK".parse::<TermSet>().unwrap(),
        ..Default::default()
    };
    // errors[estimator][own model?][term] over seeds.
    let mut errors = vec![[[(); 4].map(|_| Vec::new()), [(); 4].map(|_| Vec::new())]; 11];
    for seed in 0..seeds {
        let inc = simulate(&spec, dt, len, 7000 + seed);
        let series = Series::new(inc, dt, SampleKind::Increments).unwrap();
        for (e, &est) in Estimator::ALL.iter().enumerate() {
            let curve = analyze(
                &series,
                &AnalysisOptions {
                    estimator: est,
                    ..Default::default()
                },
            )
            .unwrap();
            let own = fit_curve(&curve, &fit).unwrap().coefficients;
            let allan = fit_as_allan(&curve, &fit).unwrap();
            for (t, &term) in TERMS.iter().enumerate() {
                let truth = spec.get(term);
                let rel = |c: Option<f64>| c.unwrap_or(f64::NAN) / truth - 1.0;
                errors[e][0][t].push(rel(allan.get(term)));
                errors[e][1][t].push(rel(own.get(term)));
            }
        }
        eprintln!("seed {seed} done");
    }
    println!("| estimator | model | Q | N | B | K |");
    println!("|---|---|---|---|---|---|");
    for (e, est) in Estimator::ALL.iter().enumerate() {
        for (k, label) in ["Allan polynomial", "its own"].iter().enumerate() {
            let cells: Vec<String> = errors[e][k]
                .iter()
                .map(|v| {
                    let n = v.len() as f64;
                    let mean = v.iter().sum::<f64>() / n;
                    let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>()
                        / (n - 1.0).max(1.0))
                    .sqrt();
                    format!("{:+.1} % (± {:.1})", 100.0 * mean, 100.0 * sd)
                })
                .collect();
            println!("| {est} | {label} | {} |", cells.join(" | "));
        }
    }
}
