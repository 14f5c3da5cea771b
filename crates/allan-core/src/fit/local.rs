//! Local minimisation of the MPO objective on one support (see [`super::mpo`]): a fast
//! IRLS descent and a Nelder-Mead polish that crosses the kinks of the L1 norm.

use super::problem::{Candidate, Problem};
use super::simplex::{Stop, minimise};

/// The coefficients on `support` from their logarithms `u` (the polish's variables).
fn expand(support: &[usize], u: &[f64]) -> [f64; 5] {
    let mut d = [0.0; 5];
    for (&n, &un) in support.iter().zip(u) {
        d[n] = un.exp();
    }
    d
}

/// How hard [`polish`] works.
#[derive(Clone, Copy)]
pub(super) struct Effort {
    /// Initial simplex edge in ln(coefficient).
    step: f64,
    rounds: usize,
    sd_tolerance: f64,
    iters_per_dim: u64,
}

/// Inside the support search: near a descent's result, a quick look across kinks.
pub(super) const QUICK: Effort = Effort {
    step: 0.05,
    rounds: 1,
    sd_tolerance: 1e-10,
    iters_per_dim: 60,
};
/// On the final answer.
pub(super) const THOROUGH: Effort = Effort {
    step: 0.05,
    rounds: 3,
    sd_tolerance: 1e-13,
    iters_per_dim: 80,
};

/// Nelder-Mead on the support of `start`, restarted with shrinking simplices until a run
/// no longer improves; terms that end up negligible everywhere are dropped.
pub(super) fn polish(problem: &Problem<'_>, start: Candidate, effort: Effort) -> Candidate {
    let support = start.support();
    if support.is_empty() || (start.polished && effort.rounds <= QUICK.rounds) {
        return start;
    }
    let mut best_u: Vec<f64> = support.iter().map(|&n| start.d[n].ln()).collect();
    let mut best_cost = problem.cost(&start.d);
    let dim = support.len();
    let mut step = effort.step;
    for _round in 0..effort.rounds {
        let mut simplex = vec![best_u.clone()];
        for i in 0..dim {
            let mut v = best_u.clone();
            v[i] += step;
            simplex.push(v);
        }
        let stop = Stop {
            sd_tolerance: effort.sd_tolerance,
            max_iters: effort.iters_per_dim * dim as u64 + 50,
        };
        let (u, cost) = minimise(|u| problem.cost(&expand(&support, u)), &simplex, stop);
        let gain = best_cost - cost;
        if cost < best_cost {
            best_u = u;
            best_cost = cost;
        }
        if gain <= 1e-12 * (1.0 + best_cost) && step < effort.step {
            break;
        }
        step *= 0.3;
    }
    let mut best = Candidate {
        d: expand(&support, &best_u),
        cost: best_cost,
        polished: true,
    };
    // Drop terms whose contribution is negligible at every point.
    for n in best.support() {
        let negligible = problem.powers.iter().all(|pw| {
            let model: f64 = (0..5).map(|j| best.d[j] * pw[j]).sum();
            best.d[n] * pw[n] < 1e-10 * model
        });
        if negligible && best.support().len() > 1 {
            let mut d = best.d;
            d[n] = 0.0;
            let c = problem.candidate(d);
            if c.cost <= best.cost + 1e-12 * (1.0 + best.cost) {
                best = Candidate {
                    polished: true,
                    ..c
                };
            }
        }
    }
    best
}

/// Local descent on the support of `start`: Gauss-Newton steps on iteratively reweighted
/// least squares (weights `1 / sqrt(r_k^2 + eps^2)`, eps shrinking), each step accepted
/// only if it lowers the true L1 objective. Fast and accurate to about 1e-9; the final
/// answer is polished by [`polish`].
pub(super) fn descend(problem: &Problem<'_>, start: Candidate, eps_min: f64) -> Candidate {
    let support = start.support();
    let s = support.len();
    if s == 0 {
        return start;
    }
    let k = problem.y.len();
    let mut best = start;
    // Smoothing starts at a tenth of the mean |residual|: near an optimum the descent stays
    // near it, and points with zero residual keep their large weight.
    let mut eps = 0.1 * start.cost / k as f64;
    let mut cols: Vec<Vec<f64>> = vec![vec![0.0; k]; s];
    let mut rhs = vec![0.0; k];
    for _ in 0..80 {
        for (row, (pw, &y)) in problem.powers.iter().zip(&problem.y).enumerate() {
            let model: f64 = (0..5).map(|n| best.d[n] * pw[n]).sum();
            let r = model.ln() - y;
            let sw = 1.0 / r.hypot(eps).sqrt();
            for (j, &n) in support.iter().enumerate() {
                cols[j][row] = sw * best.d[n] * pw[n] / model;
            }
            rhs[row] = -sw * r;
        }
        let refs: Vec<&[f64]> = cols.iter().map(|c| c.as_slice()).collect();
        let Some(step) = super::nnls::lstsq(&refs, &rhs) else {
            break;
        };
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..20 {
            let mut d = best.d;
            for (j, &n) in support.iter().enumerate() {
                d[n] = best.d[n] * (lambda * step[j]).clamp(-30.0, 30.0).exp();
            }
            let c = problem.candidate(d);
            if c.cost < best.cost {
                accepted = Some(c);
                break;
            }
            lambda *= 0.5;
        }
        match accepted {
            Some(c) => {
                best = c;
                eps *= 0.6;
            }
            None => eps *= 0.1,
        }
        if eps < eps_min {
            break;
        }
    }
    best
}

/// Smoothing at which the search stops descending a support, and at which the final
/// descent stops.
pub(super) const COARSE: f64 = 1e-6;
pub(super) const FINE: f64 = 1e-13;
