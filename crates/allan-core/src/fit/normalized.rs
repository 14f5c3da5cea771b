//! The fit problem in normalised variables, shared by MPO and the least-squares fits.

use super::nnls;
use crate::model::{Coefficients, Term, TermSet};

/// The fit in normalised variables: `t = tau / tau_g`, `v = sigma^2 / s`, and
/// `v ~ sum_n d_n t^n r_n`, so that `C_n = d_n s / tau_g^n` (`r_n` the estimator's
/// response to term `n` at the point, [`crate::response`]).
pub(crate) struct Normalized {
    pub terms: Vec<Term>,
    /// `t_k^n r_kn` for every point and every one of the five exponents.
    pub powers: Vec<[f64; 5]>,
    pub v: Vec<f64>,
    tau_g: f64,
    s: f64,
}

impl Normalized {
    pub fn new(tau_s: &[f64], avar: &[f64], response: &[[f64; 5]], terms: TermSet) -> Self {
        let geo = |x: &[f64]| (x.iter().map(|v| v.ln()).sum::<f64>() / x.len() as f64).exp();
        let tau_g = geo(tau_s);
        let s = geo(avar);
        let powers = tau_s
            .iter()
            .zip(response)
            .map(|(&t, r)| {
                let x = t / tau_g;
                let p = [1.0 / (x * x), 1.0 / x, 1.0, x, x * x];
                std::array::from_fn(|n| p[n] * r[n])
            })
            .collect();
        Self {
            terms: terms.iter().collect(),
            powers,
            v: avar.iter().map(|a| a / s).collect(),
            tau_g,
            s,
        }
    }

    /// Column of term `t` (its `t_k^n` over the points).
    pub fn column(&self, t: Term) -> Vec<f64> {
        self.powers.iter().map(|p| p[t.index()]).collect()
    }

    /// NNLS on the variances, unweighted (`relative == false`) or relative.
    pub fn nnls(&self, relative: bool) -> Vec<f64> {
        let w: Vec<f64> = self
            .v
            .iter()
            .map(|&v| if relative { 1.0 / v } else { 1.0 })
            .collect();
        let cols: Vec<Vec<f64>> = self
            .terms
            .iter()
            .map(|&t| self.column(t).iter().zip(&w).map(|(a, w)| a * w).collect())
            .collect();
        let b: Vec<f64> = self.v.iter().zip(&w).map(|(v, w)| v * w).collect();
        let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
        nnls::nnls(&refs, &b)
    }

    /// Coefficients from the normalised `d` (one per entry of `terms`).
    pub fn coefficients(&self, d: &[f64]) -> Coefficients {
        let mut c = Coefficients::default();
        for (&t, &dn) in self.terms.iter().zip(d) {
            let poly = dn * self.s / self.tau_g.powi(t.exponent());
            c.set(t, Some(t.from_poly(poly)));
        }
        c
    }
}
