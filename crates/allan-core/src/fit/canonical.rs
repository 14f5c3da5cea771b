//! Which point of the MPO optimum is reported where eq. (3) does not single one out.
//!
//! The log-domain L1 objective can be flat at its minimum: with one term on an even number
//! of points any level between the two middle ones is optimal, and a term whose best level
//! is zero leaves `ln C_n -> -inf` a direction along which nothing changes. A search then
//! stops wherever its path took it, and a last-bit change of the data moves the result
//! (a change of 4e-16 in a curve moved N by 0.13 %). The rule, applied to the search's best
//! point, with two costs counted as equal when they differ by at most
//! [`tie_tolerance`] (a relative 1e-10, far above the cost's rounding of about `k 1e-16`
//! and the polish's 1e-13, far below any difference a fit could be judged by):
//!
//! 1. **Fewest terms**: a term is kept only if the best point without it (descended,
//!    vertex-exchanged and polished again) costs more; otherwise it is dropped, one at a
//!    time, the term whose removal costs least first.
//! 2. **One term**: the median, `ln d = (a_(k/2) + a_(k/2+1)) / 2` of the sorted levels
//!    `a_k = ln v_k - ln t_k^n` for even `k` (the middle of the flat stretch), `a_((k+1)/2)`
//!    for odd `k` ([`Problem::single_term`]).
//! 3. **More terms**: the vertex (the polynomial through as many points as it has terms,
//!    a solution of the points alone, not of the search's path), when it costs no more than
//!    the polished point; where vertices next to it cost the same (the optimum is an edge or
//!    a face), the mean of their `ln C_n`, the middle of the flat stretch as for one term,
//!    when that costs no more either.
//!
//! An optimum that is a single sharp vertex, the usual case with two terms or more, is
//! left where it is.

use super::local::{COARSE, FINE, THOROUGH, descend, polish};
use super::problem::{Candidate, Problem};

/// The largest cost difference counted as a tie at cost `cost`: `1e-10 (1 + cost)`.
pub(super) fn tie_tolerance(cost: f64) -> f64 {
    1e-10 * (1.0 + cost)
}

/// The point the rule of this module picks among the optima tied with `best`.
pub(super) fn canonical(problem: &Problem<'_>, best: Candidate) -> Candidate {
    let best = fewest_terms(problem, best);
    let support = best.support();
    let tol = tie_tolerance(best.cost);
    if support.len() == 1 {
        let median = problem.single_term(support[0]);
        return if median.cost <= best.cost + tol {
            median
        } else {
            best
        };
    }
    let Some((vertex, rows)) = problem.best_vertex(&best) else {
        return best;
    };
    if vertex.cost > best.cost + tol || vertex.support() != support {
        return best;
    }
    let tied = problem.neighbours_within(&support, &rows, vertex.cost + tol);
    if tied.is_empty() {
        return vertex;
    }
    // The mean of ln C over the tied vertices (the vertex itself included).
    let mut d = [0.0; 5];
    for &n in &support {
        let sum: f64 = tied.iter().map(|c| c.d[n].ln()).sum::<f64>() + vertex.d[n].ln();
        d[n] = (sum / (tied.len() + 1) as f64).exp();
    }
    let middle = problem.candidate(d);
    if middle.cost <= vertex.cost + tol {
        middle
    } else {
        vertex
    }
}

/// Drops, one at a time, each term whose removal does not raise the cost beyond the tie
/// tolerance (the point without it finished as the search's finalists are).
fn fewest_terms(problem: &Problem<'_>, mut best: Candidate) -> Candidate {
    loop {
        let support = best.support();
        if support.len() <= 1 {
            return best;
        }
        let tol = tie_tolerance(best.cost);
        // A coarse descent first: only a removal that comes within 0.1 % is finished.
        let without = support
            .iter()
            .filter_map(|&n| {
                let mut d = best.d;
                d[n] = 0.0;
                let coarse = descend(problem, problem.candidate(d), COARSE);
                (coarse.cost <= best.cost * 1.001 + tol).then(|| {
                    polish(
                        problem,
                        problem.vertex_exchange(descend(problem, coarse, FINE)),
                        THOROUGH,
                    )
                })
            })
            .min_by(|a, b| a.cost.total_cmp(&b.cost));
        match without {
            Some(c) if c.cost <= best.cost + tol => best = c,
            _ => return best,
        }
    }
}
