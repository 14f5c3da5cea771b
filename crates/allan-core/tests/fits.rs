//! The fits against independent solvers: MPO against a brute-force multi-start search on
//! the same points, LS and WLS against an exhaustive NNLS, and all three against a change
//! of units.

use allan_core::fit::{fit_points, objective};
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{
    AnalysisOptions, Coefficients, FitMethod, SampleKind, Series, TauGrid, Term, TermSet, analyze,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// (tau, avar) of the points with eq. (1) error <= 0.1 of a simulated run.
fn points(spec: NoiseSpec, dt: f64, len: usize, grid: TauGrid, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let series = Series::new(simulate(&spec, dt, len, seed), dt, SampleKind::Increments).unwrap();
    let c = analyze(
        &series,
        &AnalysisOptions {
            grid,
            confidence: None,
            ..Default::default()
        },
    )
    .unwrap();
    c.points
        .iter()
        .filter(|p| p.rel_error <= 0.1)
        .map(|p| (p.tau_s, p.avar))
        .unzip()
}

fn cases() -> Vec<(&'static str, Vec<f64>, Vec<f64>)> {
    let gyro = NoiseSpec {
        q: 0.13,
        n: 1.0,
        b: 0.67,
        k: 0.0,
        r: 0.0,
    };
    let accel = NoiseSpec {
        q: 2e-3,
        n: 1e-5,
        b: 2e-4,
        k: 2e-6,
        r: 0.0,
    };
    let all = NoiseSpec {
        q: 0.05,
        n: 0.3,
        b: 0.1,
        k: 0.02,
        r: 0.002,
    };
    let (a, b) = points(gyro, 0.004, 1 << 18, TauGrid::Octave, 1);
    let (c, d) = points(gyro, 0.004, 1 << 18, TauGrid::PerDecade(8), 2);
    let (e, f) = points(accel, 0.004, 1 << 17, TauGrid::Octave, 3);
    let (g, h) = points(all, 0.01, 1 << 17, TauGrid::PerDecade(5), 4);
    vec![
        ("gyro octave", a, b),
        ("gyro 8/decade", c, d),
        ("accelerometer", e, f),
        ("all five terms", g, h),
    ]
}

/// Hooke-Jeeves pattern search of `f` from `x`, steps from 1 down to 1e-9, with a budget.
fn pattern_search(f: &dyn Fn(&[f64]) -> f64, mut x: Vec<f64>) -> (Vec<f64>, f64) {
    let mut fx = f(&x);
    let mut step = 1.0;
    let mut budget = 20_000;
    while step > 1e-9 && budget > 0 {
        let mut improved = false;
        for i in 0..x.len() {
            for dir in [1.0, -1.0] {
                let mut y = x.clone();
                y[i] += dir * step;
                let fy = f(&y);
                budget -= 1;
                if fy < fx {
                    x = y;
                    fx = fy;
                    improved = true;
                    break;
                }
            }
        }
        if !improved {
            step *= 0.5;
        } else {
            step *= 1.5;
        }
    }
    (x, fx)
}

/// Solves the s x s system `a x = b` by Gaussian elimination with partial pivoting.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for k in c..n {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        x[i] = (b[i] - (i + 1..n).map(|k| a[i][k] * x[k]).sum::<f64>()) / a[i][i];
    }
    Some(x)
}

/// Every k-subset of 0..n, in lexicographic order.
fn subsets(n: usize, k: usize, f: &mut dyn FnMut(&[usize])) {
    let mut idx: Vec<usize> = (0..k).collect();
    if k > n {
        return;
    }
    loop {
        f(&idx);
        let Some(i) = (0..k).rev().find(|&i| idx[i] != i + n - k) else {
            return;
        };
        idx[i] += 1;
        for j in i + 1..k {
            idx[j] = idx[j - 1] + 1;
        }
    }
}

/// Brute force, written from the definition and sharing no code with the library:
/// for every support of the enabled terms, (a) every polynomial that passes exactly
/// through as many points as it has terms (the vertices where an L1 optimum lies), and
/// (b) 12 random starts; each candidate is polished by a pattern search in ln(C_n).
fn brute_force_mpo(tau: &[f64], avar: &[f64], terms: TermSet) -> f64 {
    let list: Vec<Term> = terms.iter().collect();
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut best = f64::INFINITY;
    // Normalised variables keep the vertex systems well conditioned.
    let tg = (tau.iter().map(|t| t.ln()).sum::<f64>() / tau.len() as f64).exp();
    let y: Vec<f64> = avar.iter().map(|v| v.ln()).collect();
    for mask in 1u32..(1 << list.len()) {
        let support: Vec<Term> = (0..list.len())
            .filter(|i| mask & (1 << i) != 0)
            .map(|i| list[i])
            .collect();
        let pw: Vec<Vec<f64>> = tau
            .iter()
            .map(|&t| {
                support
                    .iter()
                    .map(|s| (t / tg).powi(s.exponent()))
                    .collect()
            })
            .collect();
        let f = |u: &[f64]| -> f64 {
            let c: Vec<f64> = u.iter().map(|v| v.exp()).collect();
            pw.iter()
                .zip(&y)
                .map(|(p, &yk)| {
                    let model: f64 = p.iter().zip(&c).map(|(a, b)| a * b).sum();
                    if model > 0.0 {
                        (model.ln() - yk).abs()
                    } else {
                        f64::INFINITY
                    }
                })
                .sum()
        };
        let mut starts: Vec<(f64, Vec<f64>)> = Vec::new();
        subsets(tau.len(), support.len(), &mut |rows| {
            let a: Vec<Vec<f64>> = rows.iter().map(|&r| pw[r].clone()).collect();
            let b: Vec<f64> = rows.iter().map(|&r| avar[r]).collect();
            if let Some(c) = solve(a, b)
                && c.iter().all(|&v| v > 0.0)
            {
                let u: Vec<f64> = c.iter().map(|v| v.ln()).collect();
                starts.push((f(&u), u));
            }
        });
        let level: Vec<f64> = (0..support.len())
            .map(|j| {
                pw.iter()
                    .zip(&y)
                    .map(|(p, &yk)| yk - p[j].ln())
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        for _ in 0..12 {
            let u: Vec<f64> = level
                .iter()
                .map(|l| l + rng.random_range(-14.0..0.5))
                .collect();
            starts.push((f(&u), u));
        }
        // Polish the best few vertices and every random start.
        starts.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (i, (fu, u)) in starts.into_iter().enumerate() {
            best = best.min(fu);
            if i < 20 || fu.is_infinite() {
                best = best.min(pattern_search(&f, u).1);
            }
        }
    }
    best
}

#[test]
fn mpo_equals_brute_force_search() {
    for (name, tau, avar) in cases() {
        for terms in ["QNB", "QNBK", "QNBKR", "NB"] {
            let terms: TermSet = terms.parse().unwrap();
            let (coef, ours) = fit_points(&tau, &avar, FitMethod::Mpo, terms).unwrap();
            let brute = brute_force_mpo(&tau, &avar, terms);
            eprintln!(
                "{name} {terms}: MPO {ours:.9} brute force {brute:.9} ({} points) {coef:?}",
                tau.len()
            );
            assert!(
                ours <= brute * (1.0 + 1e-7) + 1e-12,
                "{name} {terms}: MPO {ours} > brute force {brute}"
            );
            assert!(
                ours >= brute * (1.0 - 1e-6),
                "{name} {terms}: the brute force missed the optimum {ours} (found {brute})"
            );
        }
    }
}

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
