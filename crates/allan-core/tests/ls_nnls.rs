//! LS and WLS against an exhaustive NNLS, and all three fits against a change of units.

mod common;

use allan_core::fit::fit_points;
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{AnalysisOptions, FitMethod, SampleKind, Series, Term, TermSet, analyze};
use common::cases;

/// Exhaustive NNLS: over every support, the unconstrained least-squares solution by
/// modified Gram-Schmidt (twice, for orthogonality), kept when all its coefficients are
/// positive; the best of those is the NNLS optimum. Rows are weighted by `w`.
fn exhaustive_nnls(
    tau: &[f64],
    avar: &[f64],
    terms: TermSet,
    relative: bool,
) -> (Vec<(Term, f64)>, f64) {
    let list: Vec<Term> = terms.iter().collect();
    let w: Vec<f64> = avar
        .iter()
        .map(|v| if relative { 1.0 / v } else { 1.0 })
        .collect();
    let b: Vec<f64> = avar.iter().zip(&w).map(|(v, w)| v * w).collect();
    let mut best: (Vec<(Term, f64)>, f64) = (Vec::new(), b.iter().map(|x| x * x).sum());
    for mask in 1u32..(1 << list.len()) {
        let support: Vec<Term> = (0..list.len())
            .filter(|i| mask & (1 << i) != 0)
            .map(|i| list[i])
            .collect();
        let cols: Vec<Vec<f64>> = support
            .iter()
            .map(|s| {
                tau.iter()
                    .zip(&w)
                    .map(|(&t, w)| s.value(1.0, t) * w)
                    .collect()
            })
            .collect();
        let norms: Vec<f64> = cols
            .iter()
            .map(|c| c.iter().map(|x| x * x).sum::<f64>().sqrt())
            .collect();
        let a: Vec<Vec<f64>> = cols
            .iter()
            .zip(&norms)
            .map(|(c, n)| c.iter().map(|x| x / n).collect())
            .collect();
        // MGS: a = Q R.
        let k = a.len();
        let mut q = a.clone();
        let mut r = vec![vec![0.0; k]; k];
        for j in 0..k {
            for _pass in 0..2 {
                for i in 0..j {
                    let d: f64 = q[i].iter().zip(&q[j]).map(|(x, y)| x * y).sum();
                    r[i][j] += d;
                    let qi = q[i].clone();
                    for (x, y) in q[j].iter_mut().zip(&qi) {
                        *x -= d * y;
                    }
                }
            }
            let n = q[j].iter().map(|x| x * x).sum::<f64>().sqrt();
            r[j][j] = n;
            q[j].iter_mut().for_each(|x| *x /= n);
        }
        let qtb: Vec<f64> = q
            .iter()
            .map(|qi| qi.iter().zip(&b).map(|(x, y)| x * y).sum())
            .collect();
        let mut x = vec![0.0; k];
        for i in (0..k).rev() {
            x[i] = (qtb[i] - (i + 1..k).map(|j| r[i][j] * x[j]).sum::<f64>()) / r[i][i];
        }
        if x.iter().any(|&v| v <= 0.0) {
            continue;
        }
        let c: Vec<f64> = x.iter().zip(&norms).map(|(x, n)| x / n).collect();
        let sse: f64 = (0..tau.len())
            .map(|row| (b[row] - (0..k).map(|j| cols[j][row] * c[j]).sum::<f64>()).powi(2))
            .sum();
        if sse < best.1 {
            // Coefficient = sqrt(C_n / weight_n); here C_n is per unit "value(1.0, t)".
            best = (
                support
                    .iter()
                    .zip(&c)
                    .map(|(&t, &cn)| (t, cn.sqrt()))
                    .collect(),
                sse,
            );
        }
    }
    best
}

#[test]
fn ls_and_wls_equal_an_exhaustive_nnls() {
    for (name, tau, avar) in cases() {
        for terms in ["QNBKR", "QNB", "NBK"] {
            let terms: TermSet = terms.parse().unwrap();
            for (method, relative) in [(FitMethod::Ls, false), (FitMethod::Wls, true)] {
                let (coef, obj) = fit_points(&tau, &avar, method, terms).unwrap();
                let (want, sse) = exhaustive_nnls(&tau, &avar, terms, relative);
                eprintln!("{name} {terms} {method}: objective {obj:.10e} exhaustive {sse:.10e}");
                assert!(
                    (obj / sse - 1.0).abs() < 1e-9,
                    "{name} {terms} {method}: {obj} vs {sse}"
                );
                for t in terms.iter() {
                    let got = coef.get(t).unwrap();
                    let w = want.iter().find(|(u, _)| *u == t).map_or(0.0, |x| x.1);
                    // Compare contributions where they matter: relative to the largest value.
                    let scale = want.iter().map(|x| x.1).fold(0.0, f64::max);
                    assert!(
                        (got - w).abs() <= 1e-6 * w.max(1e-6 * scale),
                        "{name} {terms} {method} {t}: {got} vs {w}"
                    );
                }
            }
        }
    }
}

#[test]
fn fits_do_not_depend_on_the_unit_scale() {
    let spec = NoiseSpec {
        q: 0.05,
        n: 0.3,
        b: 0.1,
        k: 0.02,
        r: 0.002,
    };
    let inc = simulate(&spec, 0.01, 1 << 16, 5);
    let opts = AnalysisOptions {
        confidence: None,
        ..Default::default()
    };
    let base = analyze(
        &Series::new(inc.clone(), 0.01, SampleKind::Increments).unwrap(),
        &opts,
    )
    .unwrap();
    let scaled_series = Series::new(inc, 0.01, SampleKind::Increments)
        .unwrap()
        .with_scale(1000.0)
        .unwrap();
    let scaled = analyze(&scaled_series, &opts).unwrap();
    let pick = |c: &allan_core::AllanVariance| -> (Vec<f64>, Vec<f64>) {
        c.points
            .iter()
            .filter(|p| p.rel_error <= 0.1)
            .map(|p| (p.tau_s, p.avar))
            .unzip()
    };
    let (t1, v1) = pick(&base);
    let (t2, v2) = pick(&scaled);
    for (a, b) in v1.iter().zip(&v2) {
        assert!((b / a / 1e6 - 1.0).abs() < 1e-12);
    }
    for method in FitMethod::ALL {
        let (c1, o1) = fit_points(&t1, &v1, method, TermSet::ALL).unwrap();
        let (c2, o2) = fit_points(&t2, &v2, method, TermSet::ALL).unwrap();
        let o_scale = if method == FitMethod::Ls { 1e12 } else { 1.0 };
        assert!(
            (o2 / (o1 * o_scale) - 1.0).abs() < 1e-8,
            "{method}: objective {o1} vs {o2}"
        );
        let top = Term::ALL
            .iter()
            .map(|&t| c1.get(t).unwrap())
            .fold(0.0, f64::max);
        for t in Term::ALL {
            let (a, b) = (c1.get(t).unwrap() * 1000.0, c2.get(t).unwrap());
            assert!(
                (a - b).abs() <= 1e-7 * a.max(1e-9 * top * 1000.0),
                "{method} {t}: {a} vs {b}"
            );
        }
    }
}
