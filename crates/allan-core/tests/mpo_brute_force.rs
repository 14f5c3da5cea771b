//! MPO against a brute-force search on the same points, written from the definition and
//! sharing no code with the library.

mod common;

use allan_core::fit::fit_points;
use allan_core::{FitMethod, Term, TermSet};
use common::cases;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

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
#[allow(clippy::needless_range_loop)]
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

#[test]
fn mpo_equals_brute_force_on_more_seeds() {
    use allan_core::TauGrid;
    use allan_core::sim::NoiseSpec;
    let specs = [
        NoiseSpec {
            q: 0.13,
            n: 1.0,
            b: 0.67,
            k: 0.02,
            r: 0.0,
        },
        NoiseSpec {
            q: 2e-3,
            n: 3e-5,
            b: 2e-4,
            k: 0.0,
            r: 1e-7,
        },
        NoiseSpec {
            q: 0.0,
            n: 0.3,
            b: 0.2,
            k: 0.05,
            r: 0.0,
        },
    ];
    for seed in 10..16u64 {
        let spec = specs[seed as usize % 3];
        let grid = if seed % 2 == 0 {
            TauGrid::Octave
        } else {
            TauGrid::PerDecade(5)
        };
        let (tau, avar) = common::points(spec, 0.01, 1 << 16, grid, seed);
        for terms in ["QNBK", "QNBKR"] {
            let terms: TermSet = terms.parse().unwrap();
            let (_, ours) = fit_points(&tau, &avar, FitMethod::Mpo, terms).unwrap();
            let brute = brute_force_mpo(&tau, &avar, terms);
            eprintln!(
                "seed {seed} {terms}: MPO {ours:.9} brute force {brute:.9} ({} points)",
                tau.len()
            );
            assert!(
                ours <= brute * (1.0 + 1e-7) + 1e-12,
                "seed {seed} {terms}: MPO {ours} > brute force {brute}"
            );
        }
    }
}
