//! The method's multi-parameter optimisation (docs/method.md §4):
//!
//! `min_{C >= 0} sum_k | ln sigma^2(tau_k) - ln sum_n C_n tau_k^n |`
//!
//! The objective is non-smooth (an L1 norm) and not convex, and a coefficient at its bound
//! zero is a different model. The search therefore works on *supports* (the set of terms
//! with a positive coefficient). On a support the coefficients are `C_n = exp(u_n)`, which
//! keeps them positive without constraints, and a local minimum is found by Gauss-Newton
//! steps on iteratively reweighted least squares (IRLS, each step accepted only if it lowers
//! the true objective); IRLS can stall at a kink of the L1 norm, so the most promising
//! results are polished with a Nelder-Mead simplex (`simplex.rs`), which crosses kinks.
//!
//! Every start is descended: the relative and unweighted NNLS fits and each term alone at
//! its L1-optimal level. From each start that beats the best so far, the supports are
//! searched by dropping a term or adding one (at three levels) while that lowers the
//! objective. The best two supports are finished by a fine descent, a *vertex exchange*
//! (an L1 optimum passes exactly through as many points as it has terms; swapping one
//! interpolated point for another walks the vertices, as the simplex method does for L1
//! regression, and finds basins that descents miss) and a thorough polish. Where the
//! objective is flat at its minimum (one term on an even number of points; a term whose
//! best level is zero), the point reported is chosen by a stated rule, not left where the
//! search stopped (`canonical.rs`: fewest terms among tied optima, then the median for one
//! term, the vertex, or the middle of tied vertices). Normalised
//! variables make the search independent of the data's units. The tests compare the result
//! with an exhaustive vertex enumeration plus a multi-start search on 28 problems.

use super::local::{COARSE, FINE, QUICK, THOROUGH, descend, polish};
use super::normalized::Normalized;
use super::problem::{Candidate, Problem};

/// Normalised MPO coefficients, one per entry of `prob.terms`.
pub(crate) fn solve(prob: &Normalized) -> Vec<f64> {
    let enabled: Vec<usize> = prob.terms.iter().map(|t| t.index()).collect();
    let problem = Problem::new(&prob.powers, &prob.v, enabled);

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
    // Every start is descended; the support search runs from those that beat the best so
    // far (a start in a support already searched can still lie in a better basin).
    for start in starts {
        let first = visited.record(descend(&problem, start, COARSE));
        if best.is_some_and(|b| first.cost >= b.cost) {
            continue;
        }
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
    finalists.truncate(2);
    let finish = |c: &Candidate| {
        polish(
            &problem,
            problem.vertex_exchange(descend(&problem, *c, FINE)),
            THOROUGH,
        )
    };
    // The finalists are independent: finished on two threads where there are two.
    let best = crate::util::par_map(&finalists, finish)
        .into_iter()
        .min_by(|a, b| a.cost.total_cmp(&b.cost))
        .unwrap_or(best);
    // Where eq. (3) is flat at its minimum, the point the data pick, not the search's path.
    let best = super::canonical::canonical(&problem, best);
    problem.enabled.iter().map(|&n| best.d[n]).collect()
}

/// The best point found on each support so far.
#[derive(Default)]
struct Visited(Vec<(Vec<usize>, Candidate)>);

impl Visited {
    fn get(&self, support: &[usize]) -> Option<Candidate> {
        self.0.iter().find(|(s, _)| s == support).map(|(_, c)| *c)
    }

    fn descend(&mut self, problem: &Problem<'_>, start: Candidate) -> Candidate {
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
fn support_search(problem: &Problem<'_>, mut best: Candidate, visited: &mut Visited) -> Candidate {
    for _ in 0..10 {
        let support = best.support();
        // Dropping a term starts from the current point without it (cached per support);
        // adding one tries it at three levels, from just under the data to nearly nothing,
        // since a new term can pay off only in a basin of its own.
        let mut coarse: Vec<Candidate> = Vec::new();
        for &n in &problem.enabled {
            let mut d = best.d;
            if d[n] > 0.0 {
                if support.len() == 1 {
                    continue;
                }
                d[n] = 0.0;
                coarse.push(visited.descend(problem, problem.candidate(d)));
            } else {
                let level = problem.level_under_data(n);
                for f in [0.3, 1e-2, 1e-6] {
                    d[n] = f * level;
                    coarse.push(visited.record(descend(problem, problem.candidate(d), COARSE)));
                }
            }
        }
        // Coarse descents rank the moves; the best two within 1 % of the current best are
        // polished, since a small gain can hide behind a kink the coarse descent does not cross.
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
