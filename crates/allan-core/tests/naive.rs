//! The fast estimators against a naive reference: cluster averages recomputed from scratch
//! at every tau, straight from the textbook definitions (IEEE Std 952 Annex C, SP 1065).

use allan_core::{AnalysisOptions, Estimator, SampleKind, Series, TauGrid, analyze};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Average of `y[k..k+m]`, summed afresh (Neumaier-compensated, so that the reference is
/// accurate to a few ulps of the cluster mean).
fn cluster(y: &[f64], k: usize, m: usize) -> f64 {
    let (mut s, mut c) = (0.0f64, 0.0f64);
    for &x in &y[k..k + m] {
        let t = s + x;
        c += if s.abs() >= x.abs() {
            (s - t) + x
        } else {
            (x - t) + s
        };
        s = t;
    }
    (s + c) / m as f64
}

fn naive(est: Estimator, y: &[f64], m: usize) -> f64 {
    let l = y.len();
    let mean_sq = |v: Vec<f64>| v.iter().map(|d| d * d).sum::<f64>() / v.len() as f64;
    match est {
        Estimator::Overlapping => {
            mean_sq(
                (0..=l - 2 * m)
                    .map(|k| cluster(y, k + m, m) - cluster(y, k, m))
                    .collect(),
            ) / 2.0
        }
        Estimator::NonOverlapping => {
            let c: Vec<f64> = (0..l / m).map(|j| cluster(y, j * m, m)).collect();
            mean_sq(c.windows(2).map(|w| w[1] - w[0]).collect()) / 2.0
        }
        Estimator::Modified => {
            let inner = |j: usize| {
                (j..j + m)
                    .map(|i| cluster(y, i + m, m) - cluster(y, i, m))
                    .sum::<f64>()
                    / m as f64
            };
            mean_sq((0..=l + 1 - 3 * m).map(inner).collect()) / 2.0
        }
        Estimator::OverlappingHadamard => {
            mean_sq(
                (0..=l - 3 * m)
                    .map(|k| {
                        cluster(y, k + 2 * m, m) - 2.0 * cluster(y, k + m, m) + cluster(y, k, m)
                    })
                    .collect(),
            ) / 6.0
        }
        Estimator::Hadamard => {
            let c: Vec<f64> = (0..l / m).map(|j| cluster(y, j * m, m)).collect();
            mean_sq(c.windows(3).map(|w| w[2] - 2.0 * w[1] + w[0]).collect()) / 6.0
        }
        _ => unreachable!("the total and Theo estimators are checked in long_tau.rs"),
    }
}

fn allan_family() -> impl Iterator<Item = Estimator> {
    Estimator::ALL
        .into_iter()
        .filter(|e| e.family() == allan_core::Family::Allan)
}

#[test]
fn float_rates_agree_with_naive_to_1e12() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut walk = 0.0;
    // White noise, a random walk and a bias.
    let y: Vec<f64> = (0..3000)
        .map(|_| {
            walk += 0.01 * (rng.random::<f64>() - 0.5);
            3.7 + walk + (rng.random::<f64>() - 0.5)
        })
        .collect();
    let dt = 0.004;
    let series = Series::new(y.clone(), dt, SampleKind::Rate).unwrap();
    let factors = vec![1, 2, 3, 7, 16, 50, 128, 333, 999];
    let mut worst = 0.0f64;
    for est in allan_family() {
        let grid = TauGrid::List(
            factors
                .iter()
                .copied()
                .filter(|&m| m <= est.max_m(3000))
                .collect(),
        );
        let curve = analyze(
            &series,
            &AnalysisOptions {
                estimator: est,
                grid,
                confidence: None,
            },
        )
        .unwrap();
        for pt in &curve.points {
            let want = naive(est, &y, pt.m);
            let rel = (pt.avar / want - 1.0).abs();
            worst = worst.max(rel);
            assert!(
                rel < 1e-12,
                "{est} m = {}: {} vs naive {want} ({rel:.1e})",
                pt.m,
                pt.avar
            );
        }
    }
    eprintln!("worst relative difference from the naive reference: {worst:.1e}");
}

#[test]
fn integer_codes_agree_with_exact_arithmetic() {
    // Code increments with a large bias (a gyro seeing the Earth rate): the naive reference
    // sums them exactly in i128.
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let codes: Vec<i64> = (0..2000)
        .map(|_| 1_000_000_000 + rng.random_range(-50..=50))
        .collect();
    let dt = 0.004;
    let series = Series::from_codes(codes.clone(), dt, SampleKind::Increments).unwrap();
    let mut prefix = vec![0i128];
    for &c in &codes {
        prefix.push(prefix.last().unwrap() + c as i128);
    }
    let sum = |k: usize, m: usize| prefix[k + m] - prefix[k];
    for m in [1usize, 2, 5, 13, 40, 100, 400, 999] {
        let n = codes.len() + 1 - 2 * m;
        let total: i128 = (0..n).map(|k| (sum(k + m, m) - sum(k, m)).pow(2)).sum();
        // Rate = codes / dt; cluster mean difference = (sum diff) / (m dt).
        let want = total as f64 / (2.0 * n as f64 * (m as f64 * dt).powi(2));
        let curve = analyze(
            &series,
            &AnalysisOptions {
                estimator: Estimator::Overlapping,
                grid: TauGrid::List(vec![m]),
                confidence: None,
            },
        )
        .unwrap();
        let got = curve.points[0].avar;
        assert!((got / want - 1.0).abs() < 1e-13, "m = {m}: {got} vs {want}");
    }
}
