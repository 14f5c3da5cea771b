//! A run cut into pieces: white noise with a random walk of the rate, and the naive
//! overlapping Allan variance of the differences that lie wholly inside kept pieces (the
//! reference of the gap-resistant variance).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

pub const DT: f64 = 0.01;

/// White noise plus a random walk of the rate.
pub fn rate(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut walk = 0.0;
    (0..n)
        .map(|_| {
            let w: f64 = StandardNormal.sample(&mut rng);
            let s: f64 = StandardNormal.sample(&mut rng);
            walk += 0.01 * s;
            w + walk
        })
        .collect()
}

/// The naive overlapping Allan variance at `m` of `rate`, from the differences of its
/// cumulative angle whose span `[i, i + 2m]` (in samples) lies in one of `keep` (ranges of
/// the clean run's samples): `sum (x[i+2m] - 2 x[i+m] + x[i])^2 / (2 tau^2 count)`.
pub fn naive_oavar(rate: &[f64], keep: &[(usize, usize)], m: usize) -> Option<f64> {
    let mut x = vec![0.0];
    for r in rate {
        x.push(x.last().unwrap() + r * DT);
    }
    let (mut sum, mut count) = (0.0, 0usize);
    for &(a, b) in keep {
        // Angle points a..=b belong to the samples a..b.
        for i in a..=b {
            if i + 2 * m > b {
                break;
            }
            let d = x[i + 2 * m] - 2.0 * x[i + m] + x[i];
            sum += d * d;
            count += 1;
        }
    }
    let tau = m as f64 * DT;
    (count > 0).then(|| sum / (2.0 * tau * tau * count as f64))
}
