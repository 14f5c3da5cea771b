//! Power-law noise identification by the lag-1 autocorrelation (W. J. Riley and
//! C. A. Greenhall, "Power law noise identification using the lag 1 autocorrelation",
//! EFTF 2004; NIST SP 1065 §5.6): the noise type alpha (`S_y(f) ~ f^alpha`) that picks
//! the EDF of each point.

/// Fewest values the method is applied to (Riley and Greenhall recommend about 30).
pub const MIN_POINTS: usize = 30;

/// Result of the identification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseId {
    /// Integer power-law exponent of the frequency (rate) PSD, 2 (white PM) .. -4.
    pub alpha: i32,
    /// The unrounded estimate `p (+2 for phase data)`.
    pub alpha_estimate: f64,
    /// Number of differences taken.
    pub differences: usize,
}

/// Identifies the noise of `x`, phase data (`is_phase`) or frequency data, already
/// decimated or averaged to the averaging factor of interest. Returns `None` when `x` has
/// fewer than [`MIN_POINTS`] values or is constant.
///
/// Phase data lose their quadratic trend, frequency data their linear one; then the series
/// is differenced until `delta = r1 / (1 + r1) < 0.25` (or `dmax` differences), and
/// `alpha = -round(2 delta) - 2 d` (+2 for phase data).
pub fn identify(x: &[f64], is_phase: bool, dmax: usize) -> Option<NoiseId> {
    if x.len() < MIN_POINTS {
        return None;
    }
    let mut v = detrend(x, if is_phase { 2 } else { 1 });
    let mut d = 0;
    loop {
        let r1 = lag1_acf(&v)?;
        let delta = r1 / (1.0 + r1);
        if delta < 0.25 || d >= dmax {
            let add = if is_phase { 2.0 } else { 0.0 };
            return Some(NoiseId {
                alpha: (-(2.0 * delta).round() - 2.0 * d as f64 + add) as i32,
                alpha_estimate: -2.0 * (delta + d as f64) + add,
                differences: d,
            });
        }
        v = v.windows(2).map(|w| w[1] - w[0]).collect();
        d += 1;
        if v.len() < 2 {
            return None;
        }
    }
}

/// Lag-1 autocorrelation `sum (x_n - mu)(x_{n+1} - mu) / sum (x_n - mu)^2`.
///
/// The sums run in four lanes (independent additions vectorise; one running sum waits
/// on each addition), the numerator and denominator in one pass.
pub fn lag1_acf(x: &[f64]) -> Option<f64> {
    const LANES: usize = 4;
    let n = x.len();
    if n < 2 {
        return None;
    }
    let mu = crate::phase::mean(x);
    let (mut den, mut num) = ([0.0f64; LANES], [0.0f64; LANES]);
    // Pairs (x_j, x_{j+1}) for j < n - 1, four at a time.
    let pairs = n - 1;
    let whole = pairs / LANES * LANES;
    for j in (0..whole).step_by(LANES) {
        for l in 0..LANES {
            let (a, b) = (x[j + l] - mu, x[j + l + 1] - mu);
            den[l] += a * a;
            num[l] += a * b;
        }
    }
    let (mut den_rest, mut num_rest) = (0.0, 0.0);
    for j in whole..pairs {
        let (a, b) = (x[j] - mu, x[j + 1] - mu);
        den_rest += a * a;
        num_rest += a * b;
    }
    let last = x[n - 1] - mu;
    let den = den.iter().sum::<f64>() + den_rest + last * last;
    let num = num.iter().sum::<f64>() + num_rest;
    (den > 0.0).then(|| num / den)
}

/// `x` minus its least-squares polynomial of degree `deg` (1 or 2) in the index.
fn detrend(x: &[f64], deg: usize) -> Vec<f64> {
    let n = x.len();
    let half = (n as f64 - 1.0) / 2.0;
    let scale = if half > 0.0 { half } else { 1.0 };
    let t = |j: usize| (j as f64 - half) / scale; // in [-1, 1]
    let k = deg + 1;
    // Normal equations in the well-conditioned variable t.
    let mut a = [[0.0f64; 4]; 3];
    for (j, &xv) in x.iter().enumerate() {
        let tj = t(j);
        let pw = [1.0, tj, tj * tj];
        for r in 0..k {
            for c in 0..k {
                a[r][c] += pw[r] * pw[c];
            }
            a[r][3] += pw[r] * xv;
        }
    }
    let coef = solve_small(a, k);
    x.iter()
        .enumerate()
        .map(|(j, &xv)| {
            let tj = t(j);
            let fit = coef[0] + coef[1] * tj + if k == 3 { coef[2] * tj * tj } else { 0.0 };
            xv - fit
        })
        .collect()
}

/// Gauss-Jordan with partial pivoting on a k x (k+1) augmented matrix (k <= 3).
#[allow(clippy::needless_range_loop)] // index loops read best for a 3 x 4 elimination
fn solve_small(mut a: [[f64; 4]; 3], k: usize) -> [f64; 3] {
    for col in 0..k {
        let piv = (col..k)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, piv);
        let p = a[col][col];
        if p == 0.0 {
            return [0.0; 3];
        }
        for row in 0..k {
            if row != col {
                let f = a[row][col] / p;
                for c in col..k {
                    a[row][c] -= f * a[col][c];
                }
                a[row][3] -= f * a[col][3];
            }
        }
    }
    let mut out = [0.0; 3];
    for i in 0..k {
        out[i] = a[i][3] / a[i][i];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn white(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n).map(|_| rng.random::<f64>() - 0.5).collect()
    }

    fn cumsum(v: &[f64]) -> Vec<f64> {
        let mut acc = 0.0;
        v.iter()
            .map(|x| {
                acc += x;
                acc
            })
            .collect()
    }

    #[test]
    fn identifies_white_and_random_walk() {
        let w = white(4000, 1);
        assert_eq!(identify(&w, false, 2).unwrap().alpha, 0); // white FM as frequency
        assert_eq!(identify(&w, true, 2).unwrap().alpha, 2); // white PM as phase
        let rw = cumsum(&w);
        assert_eq!(identify(&rw, true, 2).unwrap().alpha, 0); // white FM as phase
        assert_eq!(identify(&rw, false, 2).unwrap().alpha, -2); // random-walk FM
        assert_eq!(identify(&w[..29], false, 2), None);
    }

    #[test]
    fn detrend_removes_a_parabola() {
        let x: Vec<f64> = (0..50)
            .map(|j| 3.0 - 0.5 * j as f64 + 0.01 * (j * j) as f64)
            .collect();
        assert!(detrend(&x, 2).iter().all(|r| r.abs() < 1e-10));
    }
}
