//! A noise model fitted to the whole curve: the polynomial's terms of the model and its
//! Gauss-Markov terms at once, in the log domain, each point weighted by its own
//! uncertainty with a 5 % model floor. The variances enter linearly, so only the
//! correlation times are searched, globally: every combination on a log grid over the
//! resolved tau range, then refined; for each, the variances by Gauss-Newton steps on the
//! log residuals with non-negative least squares.

use super::{GaussMarkov, ModelSpec, unit_avar};
use crate::analysis::AllanVariance;
use crate::fit::{FitError, FitOptions, MODEL_FLOOR, fit_selection};
use crate::model::{Coefficients, Term};
use crate::readout::log_standard_error;

/// One fitted Gauss-Markov term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussMarkovFit {
    /// sigma (rate unit) and T_c (s).
    pub term: GaussMarkov,
    /// sigma > 0 and T_c lies within the taus of the points fitted: outside them the curve
    /// shows only one side of the term (it reads as a rate random walk above, white noise
    /// below) and T_c is not measured; with sigma 0 the data show no such term.
    pub resolved: bool,
}

/// A model fitted to a curve.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelFit {
    /// The model.
    pub spec: ModelSpec,
    /// The polynomial's terms of the model (in the curve's units; `None`: not in it).
    pub coefficients: Coefficients,
    /// The Gauss-Markov terms, by increasing T_c.
    pub gauss_markov: Vec<GaussMarkovFit>,
    /// The points fitted (within the bound and tau range, as the polynomial's fit).
    pub used: Vec<bool>,
    /// `ln avar - ln model` at each point (`None` where either is not positive).
    pub residuals: Vec<Option<f64>>,
    /// The largest `|residual|` over the used points in units of its standard error with
    /// the method's 5 % model accuracy added in quadrature, as the polynomial's
    /// [`crate::Fit::misfit`].
    pub misfit: f64,
    /// The weighted sum of squared log residuals minimised.
    pub cost: f64,
}

impl ModelFit {
    /// The model's Allan variance at `tau_s`, (u/s)^2 (the polynomial's terms as the
    /// overlapping Allan variance sees them at long records, [`Coefficients::model`]).
    pub fn avar(&self, tau_s: f64) -> f64 {
        self.coefficients.model(tau_s) + self.gauss_markov_avar(tau_s)
    }

    /// The model at the point `p` of the curve it was fitted to, with the estimator's
    /// response to each polynomial term there (what the fit minimised).
    pub fn avar_at(&self, p: &crate::AllanPoint) -> f64 {
        self.coefficients.model_with(p.tau_s, &p.response) + self.gauss_markov_avar(p.tau_s)
    }

    fn gauss_markov_avar(&self, tau_s: f64) -> f64 {
        self.gauss_markov.iter().map(|g| g.term.avar(tau_s)).sum()
    }
}

/// Why a model was not fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The points could not be selected (bound, tau range, a constant curve).
    #[error(transparent)]
    Fit(#[from] FitError),
    /// The estimator's response to a Gauss-Markov term is not known here.
    #[error(
        "a Gauss-Markov model is fitted to the Allan variance (oavar, avar) only, not to the {0} curve"
    )]
    Estimator(crate::Estimator),
    /// Fewer points than the model's parameters.
    #[error("{used} points within the bound for the {parameters} parameters of {spec}")]
    TooFewPoints {
        /// Points within the bound.
        used: usize,
        /// Parameters of the model (a variance per term, and each T_c).
        parameters: usize,
        /// The model.
        spec: ModelSpec,
    },
}

/// The points a model is fitted to: log-variance, weight, and each term's column.
struct Points {
    tau: Vec<f64>,
    ln_y: Vec<f64>,
    weight: Vec<f64>,
    /// The polynomial's columns (`C_n tau^n` at unit coefficient), one per model term.
    poly: Vec<Vec<f64>>,
}

impl Points {
    /// The model's columns with Gauss-Markov terms at `tau_c`.
    fn columns(&self, tau_c: &[f64]) -> Vec<Vec<f64>> {
        let mut cols = self.poly.clone();
        cols.extend(
            tau_c
                .iter()
                .map(|&t| self.tau.iter().map(|&tau| unit_avar(tau / t)).collect()),
        );
        cols
    }

    /// The variances (non-negative) that minimise the weighted log residuals with the
    /// columns `cols`, and that minimum (infinite where no model is positive everywhere).
    fn solve(&self, cols: &[Vec<f64>]) -> (Vec<f64>, f64) {
        let n = self.tau.len();
        let model = |c: &[f64]| -> Vec<f64> {
            (0..n)
                .map(|i| cols.iter().zip(c).map(|(col, v)| col[i] * v).sum())
                .collect()
        };
        let cost = |m: &[f64]| -> f64 {
            if m.iter().any(|v| v.is_nan() || *v <= 0.0) {
                return f64::INFINITY;
            }
            (0..n)
                .map(|i| self.weight[i] * (self.ln_y[i] - m[i].ln()).powi(2))
                .sum()
        };
        // Start from the relative least squares (the model against the points as they are),
        // then Gauss-Newton steps on ln m, each shortened until the cost falls.
        let root: Vec<f64> = self.weight.iter().map(|w| w.sqrt()).collect();
        let mut m: Vec<f64> = self.ln_y.iter().map(|v| v.exp()).collect();
        let mut c = vec![0.0; cols.len()];
        let mut best = f64::INFINITY;
        for _ in 0..60 {
            // Rows a_ij / m_i, targets 1 + ln(y_i / m_i), weighted: ln m linearised at m.
            let scaled: Vec<Vec<f64>> = cols
                .iter()
                .map(|col| (0..n).map(|i| root[i] * col[i] / m[i]).collect())
                .collect();
            let target: Vec<f64> = (0..n)
                .map(|i| root[i] * (1.0 + self.ln_y[i] - m[i].ln()))
                .collect();
            let refs: Vec<&[f64]> = scaled.iter().map(Vec::as_slice).collect();
            let next = crate::fit::nnls::nnls(&refs, &target);
            // The step from c towards `next` (both >= 0, so every point between is too).
            let mut accepted = None;
            let mut step = 1.0;
            for _ in 0..20 {
                let trial: Vec<f64> = if best.is_finite() {
                    c.iter()
                        .zip(&next)
                        .map(|(a, b)| a + step * (b - a))
                        .collect()
                } else {
                    next.clone()
                };
                let m_trial = model(&trial);
                let f = cost(&m_trial);
                if f < best {
                    accepted = Some((trial, m_trial, f));
                    break;
                }
                if !best.is_finite() {
                    break;
                }
                step /= 2.0;
            }
            let Some((trial, m_trial, f)) = accepted else {
                break;
            };
            let gain = best - f;
            (c, m, best) = (trial, m_trial, f);
            if gain < 1e-12 * f.max(1e-300) {
                break;
            }
        }
        (c, best)
    }
}

/// Log-spaced `count` values from `lo` to `hi`.
fn log_grid(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    let (a, b) = (lo.ln(), hi.ln());
    (0..count)
        .map(|k| (a + (b - a) * k as f64 / (count - 1).max(1) as f64).exp())
        .collect()
}

/// Every increasing `k`-tuple of indices below `n`.
fn combinations(n: usize, k: usize) -> Vec<Vec<usize>> {
    if k == 0 {
        return vec![Vec::new()];
    }
    let mut out = Vec::new();
    let mut idx: Vec<usize> = (0..k).collect();
    if n < k {
        return out;
    }
    loop {
        out.push(idx.clone());
        let mut i = k;
        while i > 0 && idx[i - 1] == n - k + i - 1 {
            i -= 1;
        }
        if i == 0 {
            return out;
        }
        idx[i - 1] += 1;
        for j in i..k {
            idx[j] = idx[j - 1] + 1;
        }
    }
}

/// Fits `spec` to the points of `curve` that `options` selects (its bound and tau range;
/// its method and terms do not apply). The correlation times are searched over
/// `[tau_min / 4, 4 tau_max]` of the points fitted; one outside `[tau_min, tau_max]` is
/// not resolved ([`GaussMarkovFit::resolved`]).
pub fn fit_model(
    curve: &AllanVariance,
    spec: ModelSpec,
    options: &FitOptions,
) -> Result<ModelFit, ModelError> {
    let used = fit_selection(curve, options)?;
    // The closed form is the Allan variance's expectation (overlapping or not).
    let allan = matches!(
        curve.estimator,
        crate::Estimator::Overlapping | crate::Estimator::NonOverlapping
    );
    if spec.gauss_markov > 0 && !allan {
        return Err(ModelError::Estimator(curve.estimator));
    }
    let chosen = crate::fit::curve::points_used(curve, &used);
    let terms: Vec<Term> = spec.terms.iter().collect();
    let parameters = terms.len() + 2 * spec.gauss_markov;
    if chosen.len() < parameters.max(1) {
        return Err(ModelError::TooFewPoints {
            used: chosen.len(),
            parameters,
            spec,
        });
    }
    let points = Points {
        tau: chosen.iter().map(|p| p.tau_s).collect(),
        ln_y: chosen.iter().map(|p| p.avar.ln()).collect(),
        weight: chosen
            .iter()
            .map(|p| log_standard_error(p).hypot(MODEL_FLOOR).powi(-2))
            .collect(),
        poly: terms
            .iter()
            .map(|t| {
                chosen
                    .iter()
                    .map(|p| t.value(1.0, p.tau_s) * p.response[t.index()])
                    .collect()
            })
            .collect(),
    };
    let (tau_lo, tau_hi) = (points.tau[0], points.tau[points.tau.len() - 1]);
    let (tau_c, c, cost) = search(&points, spec.gauss_markov, tau_lo, tau_hi);
    let mut coefficients = Coefficients::default();
    // The columns are `C_n tau^n` at a unit coefficient: the variance found is the
    // coefficient squared.
    for (t, v) in terms.iter().zip(&c) {
        coefficients.set(*t, Some(v.max(0.0).sqrt()));
    }
    let mut gauss_markov: Vec<GaussMarkovFit> = tau_c
        .iter()
        .zip(&c[terms.len()..])
        .map(|(&t, &v)| GaussMarkovFit {
            term: GaussMarkov {
                sigma: v.max(0.0).sqrt(),
                tau_c_s: t,
            },
            resolved: v > 0.0 && t >= tau_lo && t <= tau_hi,
        })
        .collect();
    gauss_markov.sort_by(|a, b| a.term.tau_c_s.total_cmp(&b.term.tau_c_s));
    let mut fit = ModelFit {
        spec,
        coefficients,
        gauss_markov,
        used,
        residuals: Vec::new(),
        misfit: 0.0,
        cost,
    };
    fit.residuals = curve
        .points
        .iter()
        .map(|p| {
            let m = fit.avar_at(p);
            (p.avar > 0.0 && m > 0.0).then(|| p.avar.ln() - m.ln())
        })
        .collect();
    fit.misfit = curve
        .points
        .iter()
        .zip(&fit.used)
        .zip(&fit.residuals)
        .filter(|((_, u), _)| **u)
        .filter_map(|((p, _), r)| r.map(|r| r.abs() / log_standard_error(p).hypot(MODEL_FLOOR)))
        .fold(0.0, f64::max);
    Ok(fit)
}

/// The correlation times (for `count` terms), the variances (the polynomial's, then the
/// Gauss-Markov terms') and the cost of the best model over the grid, refined.
fn search(points: &Points, count: usize, tau_lo: f64, tau_hi: f64) -> (Vec<f64>, Vec<f64>, f64) {
    if count == 0 {
        let (c, f) = points.solve(&points.columns(&[]));
        return (Vec::new(), c, f);
    }
    let per = [0, 36, 24, 14][count];
    let grid = log_grid(tau_lo / 4.0, tau_hi * 4.0, per);
    let mut best: Option<(Vec<f64>, Vec<f64>, f64)> = None;
    for idx in combinations(grid.len(), count) {
        let t: Vec<f64> = idx.iter().map(|&i| grid[i]).collect();
        let (c, f) = points.solve(&points.columns(&t));
        if best.as_ref().is_none_or(|b| f < b.2) {
            best = Some((t, c, f));
        }
    }
    let (mut t, mut c, mut f) = best.expect("a grid of at least one combination");
    // Refine each T_c in turn, in log steps that halve from the grid's spacing.
    let mut step = (grid[1] / grid[0]).ln();
    for _ in 0..10 {
        for k in 0..count {
            for dir in [-1.0, 1.0] {
                let mut trial = t.clone();
                trial[k] *= (dir * step).exp();
                if trial[k] < tau_lo / 8.0 || trial[k] > tau_hi * 8.0 {
                    continue;
                }
                let (tc, tf) = points.solve(&points.columns(&trial));
                if tf < f {
                    (t, c, f) = (trial, tc, tf);
                }
            }
        }
        step /= 2.0;
    }
    (t, c, f)
}
