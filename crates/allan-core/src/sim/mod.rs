//! Seedable simulator (`ChaCha8`, so a seed gives the same run on every platform and
//! version) of the five noise terms, each calibrated so that alone it gives its
//! term of the polynomial (docs/method.md eq. (2)) in expectation:
//!
//! * **Q** — a white, uniformly distributed error of the cumulative output with standard
//!   deviation Q (the increments are its first difference): `sigma^2 = 3 Q^2 / tau^2`
//!   exactly for every m >= 1.
//! * **N** — white rate noise of variance `N^2 / dt`: `sigma^2 = N^2 / tau` exactly.
//! * **B** — flicker rate noise, Kasdin's fractional-difference generator with one-sided
//!   PSD `B^2 / (pi f)` at low frequencies: `sigma^2 -> (2 ln 2 / pi) B^2` (exact only
//!   asymptotically; at m = 1 the discrete process gives 2/pi B^2, 44 % more).
//! * **K** — the rate is a Brownian motion with diffusion `K^2` per second, integrated
//!   exactly over each step: `sigma^2 = K^2 tau / 3` exactly.
//! * **R** — a rate ramp `R t`, integrated exactly: `sigma^2 = R^2 tau^2 / 2` exactly.
//!
//! Units: for a rate in u/s, Q in u, N in u/sqrt(s), B in u/s, K in u/s^1.5, R in u/s^2;
//! the output is the increment per sample in u.

mod flicker;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

pub use flicker::flicker;

use crate::model::{Coefficients, Term};

/// Amplitudes of the five terms (0 for a term absent).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoiseSpec {
    /// Quantization noise Q (u): the cumulative output's white uniform error has this
    /// standard deviation.
    pub q: f64,
    /// Angle/velocity random walk N (u/sqrt(s)): white rate noise of variance `N^2 / dt`.
    pub n: f64,
    /// Bias instability B (u/s): flicker rate noise of one-sided PSD `B^2 / (pi f)`.
    pub b: f64,
    /// Rate random walk K (u/s^1.5): the rate's Brownian diffusion is `K^2` per second.
    pub k: f64,
    /// Rate ramp R (u/s^2): the rate grows as `R t`.
    pub r: f64,
}

impl NoiseSpec {
    /// The expected polynomial, as coefficients with every term on.
    pub fn coefficients(&self) -> Coefficients {
        Coefficients([
            Some(self.q),
            Some(self.n),
            Some(self.b),
            Some(self.k),
            Some(self.r),
        ])
    }

    /// The amplitude of term `t`.
    pub fn get(&self, t: Term) -> f64 {
        [self.q, self.n, self.b, self.k, self.r][t.index()]
    }
}

/// `len` increments (u per sample) at interval `dt_s` of the noise `spec`, from `seed`.
pub fn simulate(spec: &NoiseSpec, dt_s: f64, len: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = vec![0.0; len];
    if spec.q > 0.0 {
        let half_width = 3f64.sqrt() * spec.q;
        let mut prev: f64 = rng.random_range(-half_width..half_width);
        for x in &mut out {
            let e: f64 = rng.random_range(-half_width..half_width);
            *x += e - prev;
            prev = e;
        }
    }
    if spec.n > 0.0 {
        let sd = spec.n * dt_s.sqrt();
        for x in &mut out {
            let g: f64 = StandardNormal.sample(&mut rng);
            *x += sd * g;
        }
    }
    if spec.b > 0.0 {
        let y = flicker(len, rng.random());
        for (x, yi) in out.iter_mut().zip(y) {
            *x += spec.b * yi * dt_s;
        }
    }
    if spec.k > 0.0 {
        // Rate B(t) with E[(B(t+h) - B(t))^2] = K^2 h; over one step the pair
        // (dB, J = int_0^dt (B(t_i + s) - B(t_i)) ds) is Gaussian with Var dB = K^2 dt,
        // Var J = K^2 dt^3 / 3, Cov = K^2 dt^2 / 2.
        let mut rate = 0.0;
        let (sq, s3) = (dt_s.sqrt(), dt_s.powf(1.5));
        for x in &mut out {
            let g1: f64 = StandardNormal.sample(&mut rng);
            let g2: f64 = StandardNormal.sample(&mut rng);
            let db = spec.k * sq * g1;
            let j = spec.k * s3 * (0.5 * g1 + g2 / (2.0 * 3f64.sqrt()));
            *x += rate * dt_s + j;
            rate += db;
        }
    }
    if spec.r > 0.0 {
        for (i, x) in out.iter_mut().enumerate() {
            let t0 = i as f64 * dt_s;
            *x += spec.r * (t0 * dt_s + 0.5 * dt_s * dt_s);
        }
    }
    out
}

/// Integer code increments of a sensor with code weight `code_u` (u per code) that
/// quantises its cumulative output: `codes_i = floor(theta_{i+1}/q + phi) - floor(theta_i/q + phi)`
/// with a random phase `phi`. Adds a quantisation error of about `code_u / sqrt(12)` to Q.
pub fn quantize(increments: &[f64], code_u: f64, seed: u64) -> Vec<i64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let phi: f64 = rng.random();
    let mut theta = 0.0f64;
    let mut prev = (phi).floor() as i64;
    increments
        .iter()
        .map(|&inc| {
            theta += inc;
            let now = (theta / code_u + phi).floor() as i64;
            let d = now - prev;
            prev = now;
            d
        })
        .collect()
}
