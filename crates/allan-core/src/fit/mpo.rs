//! The method's multi-parameter optimisation (METHOD.md §4):
//!
//! `min_{C >= 0} sum_k | ln sigma^2(tau_k) - ln sum_n C_n tau_k^n |`
//!
//! The objective is non-smooth (an L1 norm) and not convex, and a coefficient at its bound
//! zero is a different model. The search therefore works on *supports* (the set of terms
//! with a positive coefficient). On a support the coefficients are `C_n = exp(u_n)`, which
//! keeps them positive without constraints, and a local minimum is found by Gauss-Newton
//! steps on iteratively reweighted least squares (IRLS, each step accepted only if it lowers
//! the true objective); IRLS can stall at a kink of the L1 norm, so the most promising
//! results are polished with argmin's Nelder-Mead, which crosses kinks. Starting from the
//! relative and unweighted NNLS fits and from each term alone at its L1-optimal level, the
//! supports are searched by adding or dropping one term at a time while that lowers the
//! objective; the best two supports are finished with a fine descent and a thorough
//! polish. Normalised variables make the search independent of the data's units. The
//! tests compare the result with an exhaustive vertex enumeration plus multi-start search.

use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;

use super::Normalized;

/// A point of the search: normalised coefficients (0 for terms off the support).
#[derive(Debug, Clone, Copy)]
struct Candidate {
    d: [f64; 5],
    cost: f64,
    /// Already polished with [`QUICK`] effort or more (polishing again gains nothing).
    polished: bool,
}

impl Candidate {
    fn support(&self) -> Vec<usize> {
        (0..5).filter(|&n| self.d[n] > 0.0).collect()
    }
}

struct Problem<'a> {
    powers: &'a [[f64; 5]],
    y: Vec<f64>,
    enabled: Vec<usize>,
}

impl Problem<'_> {
    fn cost(&self, d: &[f64; 5]) -> f64 {
        let mut total = 0.0;
        for (pw, &y) in self.powers.iter().zip(&self.y) {
            let model = d[0] * pw[0] + d[1] * pw[1] + d[2] * pw[2] + d[3] * pw[3] + d[4] * pw[4];
            if !(model > 0.0 && model.is_finite()) {
                return f64::MAX;
            }
            total += (model.ln() - y).abs();
        }
        total
    }

    fn candidate(&self, d: [f64; 5]) -> Candidate {
        Candidate {
            d,
            cost: self.cost(&d),
            polished: false,
        }
    }

    /// The largest level of term `n` that stays under every point.
    fn level_under_data(&self, n: usize) -> f64 {
        self.powers
            .iter()
            .zip(&self.y)
            .map(|(pw, &y)| y.exp() / pw[n])
            .fold(f64::INFINITY, f64::min)
    }

    /// Term `n` alone at its L1-optimal level: `ln d = median(y_k - ln t_k^n)`.
    fn single_term(&self, n: usize) -> Candidate {
        let mut r: Vec<f64> = self
            .powers
            .iter()
            .zip(&self.y)
            .map(|(pw, &y)| y - pw[n].ln())
            .collect();
        r.sort_by(f64::total_cmp);
        let mut d = [0.0; 5];
        d[n] = r[r.len() / 2].exp();
        self.candidate(d)
    }
}

/// The cost on one support, in log coordinates.
struct SupportCost<'a> {
    problem: &'a Problem<'a>,
    support: &'a [usize],
}

impl SupportCost<'_> {
    fn expand(&self, u: &[f64]) -> [f64; 5] {
        let mut d = [0.0; 5];
        for (&n, &un) in self.support.iter().zip(u) {
            d[n] = un.exp();
        }
        d
    }
}

impl CostFunction for SupportCost<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, u: &Self::Param) -> Result<f64, Error> {
        Ok(self.problem.cost(&self.expand(u)))
    }
}

/// How hard [`polish`] works.
#[derive(Clone, Copy)]
struct Effort {
    /// Initial simplex edge in ln(coefficient).
    step: f64,
    rounds: usize,
    sd_tolerance: f64,
    iters_per_dim: u64,
}

/// Inside the support search: near a descent's result, a quick look across kinks.
const QUICK: Effort = Effort {
    step: 0.05,
    rounds: 1,
    sd_tolerance: 1e-10,
    iters_per_dim: 60,
};
/// On the final answer.
const THOROUGH: Effort = Effort {
    step: 0.05,
    rounds: 3,
    sd_tolerance: 1e-13,
    iters_per_dim: 80,
};

/// Nelder-Mead on the support of `start`, restarted with shrinking simplices until a run
/// no longer improves; terms that end up negligible everywhere are dropped.
fn polish(problem: &Problem, start: Candidate, effort: Effort) -> Candidate {
    let support = start.support();
    if support.is_empty() || (start.polished && effort.rounds <= QUICK.rounds) {
        return start;
    }
    let sc = SupportCost {
        problem,
        support: &support,
    };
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
        let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(effort.sd_tolerance) else {
            break;
        };
        let run = Executor::new(
            SupportCost {
                problem,
                support: &support,
            },
            solver,
        )
        .configure(|s| s.max_iters(effort.iters_per_dim * dim as u64 + 50))
        .run();
        let Ok(res) = run else { break };
        let state = res.state();
        let cost = state.get_best_cost();
        let gain = best_cost - cost;
        if let Some(u) = state.get_best_param()
            && cost < best_cost
        {
            best_u = u.clone();
            best_cost = cost;
        }
        if gain <= 1e-12 * (1.0 + best_cost) && step < effort.step {
            break;
        }
        step *= 0.3;
    }
    let mut best = Candidate {
        d: sc.expand(&best_u),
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
fn descend(problem: &Problem, start: Candidate, eps_min: f64) -> Candidate {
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
            let sw = 1.0 / (r * r + eps * eps).sqrt().sqrt();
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
const COARSE: f64 = 1e-6;
const FINE: f64 = 1e-13;

/// Normalised MPO coefficients, one per entry of `prob.terms`.
pub(crate) fn solve(prob: &Normalized) -> Vec<f64> {
    let enabled: Vec<usize> = prob.terms.iter().map(|t| t.index()).collect();
    let problem = Problem {
        powers: &prob.powers,
        y: prob.v.iter().map(|v| v.ln()).collect(),
        enabled,
    };

    let from_terms = |x: &[f64]| -> [f64; 5] {
        let mut d = [0.0; 5];
        for (&n, &v) in problem.enabled.iter().zip(x) {
            d[n] = v;
        }
        d
    };
    let mut starts: Vec<Candidate> = Vec::new();
    for relative in [true, false] {
        let d = from_terms(&prob.nnls(relative));
        if d.iter().any(|&v| v > 0.0) {
            starts.push(problem.candidate(d));
        }
    }
    starts.extend(problem.enabled.iter().map(|&n| problem.single_term(n)));

    let mut best: Option<Candidate> = None;
    let mut visited = Visited::default();
    for start in starts {
        if visited.get(&start.support()).is_some() {
            continue;
        }
        let first = visited.descend(&problem, start);
        let c = support_search(&problem, first, &mut visited);
        if best.is_none_or(|b| c.cost < b.cost) {
            best = Some(c);
        }
    }
    let best = best.expect("at least one start");
    // The two best supports within 1 % are finished thoroughly: a term whose best level is
    // almost zero leaves two near-equal supports, and the smaller one converges better.
    let mut finalists: Vec<Candidate> = visited
        .0
        .iter()
        .map(|(_, c)| *c)
        .filter(|c| c.cost <= best.cost * 1.01)
        .collect();
    finalists.sort_by(|a, b| a.cost.total_cmp(&b.cost));
    let best = finalists
        .into_iter()
        .take(2)
        .map(|c| polish(&problem, descend(&problem, c, FINE), THOROUGH))
        .min_by(|a, b| a.cost.total_cmp(&b.cost))
        .unwrap_or(best);
    problem.enabled.iter().map(|&n| best.d[n]).collect()
}

/// The best point found on each support so far.
#[derive(Default)]
struct Visited(Vec<(Vec<usize>, Candidate)>);

impl Visited {
    fn get(&self, support: &[usize]) -> Option<Candidate> {
        self.0.iter().find(|(s, _)| s == support).map(|(_, c)| *c)
    }

    fn descend(&mut self, problem: &Problem, start: Candidate) -> Candidate {
        let support = start.support();
        // A support is descended again only from a start already better than what it gave.
        if let Some(c) = self.get(&support)
            && c.cost <= start.cost
        {
            return c;
        }
        self.record(descend(problem, start, COARSE))
    }

    /// Keeps `c` if it is the best on its support.
    fn record(&mut self, c: Candidate) -> Candidate {
        let support = c.support();
        match self.0.iter_mut().find(|(s, _)| *s == support) {
            Some((_, old)) if c.cost < old.cost || (c.cost == old.cost && c.polished) => *old = c,
            Some(_) => {}
            None => self.0.push((support, c)),
        }
        c
    }
}

/// Adds or drops one term at a time while that lowers the objective.
fn support_search(problem: &Problem, mut best: Candidate, visited: &mut Visited) -> Candidate {
    for _ in 0..10 {
        let support = best.support();
        let mut moves: Vec<Candidate> = Vec::new();
        for &n in &problem.enabled {
            let mut d = best.d;
            if d[n] > 0.0 {
                if support.len() == 1 {
                    continue;
                }
                d[n] = 0.0;
            } else {
                d[n] = 1e-6 * problem.level_under_data(n);
            }
            moves.push(problem.candidate(d));
        }
        // Coarse descents rank the moves; the best two within 1 % of the current best are
        // polished, since a small gain can hide behind a kink the coarse descent does not cross.
        let mut coarse: Vec<Candidate> = moves
            .into_iter()
            .map(|c| visited.descend(problem, c))
            .collect();
        coarse.sort_by(|a, b| a.cost.total_cmp(&b.cost));
        let next = coarse
            .into_iter()
            .enumerate()
            .map(|(i, c)| {
                if i < 2 && c.cost <= best.cost * 1.01 {
                    visited.record(polish(problem, c, QUICK))
                } else {
                    c
                }
            })
            .min_by(|a, b| a.cost.total_cmp(&b.cost));
        match next {
            Some(c) if c.cost < best.cost - 1e-12 * (1.0 + best.cost) => best = c,
            _ => break,
        }
    }
    best
}
