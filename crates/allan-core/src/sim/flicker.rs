//! Flicker (1/f) noise by N. J. Kasdin's method ("Discrete simulation of colored noise and
//! stochastic processes and 1/f^alpha power law noise generation", Proc. IEEE 83(5), 1995):
//! white noise filtered by the fractional integrator `(1 - z^-1)^(-alpha/2)` with alpha = 1,
//! whose impulse response is `h_0 = 1, h_k = h_{k-1} (k - 1 + alpha/2) / k`, applied by FFT
//! convolution.
//!
//! With unit-variance innovations the two-sided PSD is `dt / |2 sin(pi f dt)|`, so the
//! one-sided PSD tends to `1 / (pi f)` at low frequencies, independent of `dt`, and the
//! Allan variance of the output tends to `2 ln 2 / pi`.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rustfft::{FftPlanner, num_complex::Complex};

/// `len` samples of unit-level flicker noise from `seed`.
pub fn flicker(len: usize, seed: u64) -> Vec<f64> {
    if len == 0 {
        return Vec::new();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let size = (2 * len).next_power_of_two();
    let mut h = vec![Complex::new(0.0, 0.0); size];
    let mut w = vec![Complex::new(0.0, 0.0); size];
    let mut hk = 1.0f64;
    for k in 0..len {
        if k > 0 {
            hk *= (k as f64 - 0.5) / k as f64;
        }
        h[k].re = hk;
        let g: f64 = StandardNormal.sample(&mut rng);
        w[k].re = g;
    }
    let mut planner = FftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(size);
    let inv = planner.plan_fft_inverse(size);
    fwd.process(&mut h);
    fwd.process(&mut w);
    for (a, b) in w.iter_mut().zip(&h) {
        *a *= b;
    }
    inv.process(&mut w);
    let norm = 1.0 / size as f64;
    w[..len].iter().map(|c| c.re * norm).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_direct_convolution() {
        let n = 64;
        let y = flicker(n, 9);
        // Rebuild the innovations and the filter, convolve directly.
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let w: Vec<f64> = (0..n).map(|_| StandardNormal.sample(&mut rng)).collect();
        let mut h = vec![1.0f64; n];
        for k in 1..n {
            h[k] = h[k - 1] * (k as f64 - 0.5) / k as f64;
        }
        for i in 0..n {
            let direct: f64 = (0..=i).map(|k| h[k] * w[i - k]).sum();
            assert!((y[i] - direct).abs() < 1e-10, "{i}");
        }
    }
}
