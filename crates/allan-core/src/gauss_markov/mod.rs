//! First-order Gauss-Markov (exponentially correlated) noise: a rate with autocovariance
//! `sigma^2 exp(-|h| / T_c)` (IEEE Std 952-1997, Annex C, "exponentially correlated
//! noise"). Its Allan variance, its state-space form for a filter at a step `dt`, an exact
//! simulation, and models that add up to three such terms to the five of the noise
//! polynomial ([`ModelSpec`], [`fit_model`]).
//!
//! The Allan variance here is that of the continuous process averaged over each interval
//! tau (Annex C's closed form). A point-sampled AR(1) (what a simulation by the recursion,
//! or GMWM, models) has the same variance once tau is a few samples and T_c is many; at
//! taus of a few samples the two differ by terms of order `dt / T_c`.

mod fit;
mod spec;

pub use fit::{GaussMarkovFit, ModelError, ModelFit, fit_model};
pub use spec::ModelSpec;

/// One Gauss-Markov term: the rate's standard deviation `sigma` (rate unit) and its
/// correlation time `tau_c_s` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussMarkov {
    /// Standard deviation of the correlated rate, in the rate unit (u/s).
    pub sigma: f64,
    /// Correlation time T_c in seconds (`beta = 1 / T_c`).
    pub tau_c_s: f64,
}

impl GaussMarkov {
    /// The Allan variance of the term at `tau_s` (s), in (u/s)^2 (IEEE 952 Annex C):
    ///
    /// `(q_c T_c^2 / tau) [1 - (T_c / (2 tau)) (3 - 4 exp(-tau/T_c) + exp(-2 tau/T_c))]`
    ///
    /// with `q_c = 2 sigma^2 / T_c`. Like a rate random walk `K^2 tau / 3` with
    /// `K^2 = q_c` well below T_c, like white noise `N^2 / tau` with `N^2 = 2 sigma^2 T_c`
    /// well above. Below `tau = 1e-3 T_c` the bracket is taken from its series, which the
    /// closed form would lose to cancellation.
    pub fn avar(&self, tau_s: f64) -> f64 {
        unit_avar(tau_s / self.tau_c_s) * self.sigma * self.sigma
    }

    /// The continuous driving-noise density `q_c = 2 sigma^2 / T_c`, in (u/s)^2 / Hz
    /// (`dx/dt = -x / T_c + w`, `E[w(t) w(s)] = q_c delta(t - s)`).
    pub fn q_c(&self) -> f64 {
        2.0 * self.sigma * self.sigma / self.tau_c_s
    }

    /// The discrete transition `phi = exp(-dt / T_c)` at a filter step `dt_s` (s).
    pub fn phi(&self, dt_s: f64) -> f64 {
        (-dt_s / self.tau_c_s).exp()
    }

    /// The discrete driving-noise variance `q_d = sigma^2 (1 - phi^2)` at a step `dt_s`,
    /// in (u/s)^2: `x[k+1] = phi x[k] + w[k]`, `var w = q_d`, keeps the variance sigma^2.
    pub fn q_d(&self, dt_s: f64) -> f64 {
        let phi = self.phi(dt_s);
        self.sigma * self.sigma * (1.0 - phi * phi)
    }
}

/// The Allan variance of a unit-variance term at `x = tau / T_c`, `2 f(x)` with
/// `f(x) = (1/x) [1 - (3 - 4 e^-x + e^-2x) / (2x)]`.
pub(crate) fn unit_avar(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return 0.0;
    }
    if x < 1e-3 {
        // 1 - (...)/(2x) = x^2/3 - x^3/4 + 7 x^4/60 - ...
        return 2.0 * (x / 3.0 - x * x / 4.0 + 7.0 * x * x * x / 60.0);
    }
    let bracket = 1.0 - (3.0 - 4.0 * (-x).exp() + (-2.0 * x).exp()) / (2.0 * x);
    2.0 * bracket / x
}

/// `len` rate samples (u/s) every `dt_s` seconds of the term, by the exact AR(1)
/// recursion `x[k+1] = phi x[k] + sqrt(q_d) w[k]` started in its stationary distribution
/// (standard normal `w` from a ChaCha8 generator seeded with `seed`).
pub fn simulate(term: &GaussMarkov, dt_s: f64, len: usize, seed: u64) -> Vec<f64> {
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let phi = term.phi(dt_s);
    let drive = term.q_d(dt_s).sqrt();
    let start: f64 = StandardNormal.sample(&mut rng);
    let mut x = term.sigma * start;
    let mut out = Vec::with_capacity(len);
    for _ in 0..len {
        out.push(x);
        let w: f64 = StandardNormal.sample(&mut rng);
        x = phi * x + drive * w;
    }
    out
}
