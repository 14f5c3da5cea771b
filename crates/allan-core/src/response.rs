//! What each estimator expects of each noise term: the model an estimator's curve is
//! fitted with, so that every estimator estimates the same Q N B K R.
//!
//! Every estimator of the crate is a quadratic form of the cumulative output `x` (`TheoBR` is
//! Theo1 times a constant of the record), a mean of squared linear combinations
//! `c . x = sum_a c_a x_{p_a}`, each of which annihilates a constant and a line. For such a
//! combination the expectation under a term with generalised covariance `G` is exact:
//!
//! `E[(c . x)^2] = sum_a sum_b c_a c_b G(p_a - p_b)`
//!
//! with, per unit coefficient and the lag `h` in seconds (the covariance of a process with
//! stationary increments of order one or two, defined up to a polynomial of degree 2 that
//! such combinations annihilate):
//!
//! | term | process | `G(h)` |
//! |---|---|---|
//! | Q | white error of the output, variance `Q^2` | `1` at `h = 0`, else 0 |
//! | N | white rate, two-sided PSD `N^2` (Brownian output) | `-|h| / 2` |
//! | B | flicker rate, two-sided PSD `B^2 / (2 pi f)` | `h^2 ln|h| / (2 pi)` |
//! | K | random-walk rate, PSD `K^2 / (2 pi f)^2` (integrated Brownian output) | `|h|^3 / 12` |
//! | R | rate ramp `R t`, deterministic | `E = (sum_a c_a t_a^2 / 2)^2` |
//!
//! (IEEE Std 952-1997 Annex C gives the PSDs; for the overlapping Allan variance these `G`
//! give eq. (2) exactly: `3 Q^2/tau^2, N^2/tau, (2 ln 2/pi) B^2, K^2 tau/3, R^2 tau^2/2`.)
//! The fit's model for a point is `sum_n C_n tau^n r_n`, `C_n tau^n` the Allan polynomial's
//! term and `r_n` this module's response, the estimator's expectation over the Allan
//! variance's (1 for every term of OAVAR and AVAR). A Hadamard variance has `r_R = 0`: it
//! cannot estimate a rate ramp. The response depends on the averaging factor of the data the
//! point was computed on (`m / b` after pre-averaging by `b`, the continuous terms being
//! scale-free) and, for TOTVAR only, on the record's length.
//!
//! Wide combinations are summed exactly up to a size and extrapolated beyond it from the
//! three largest exact sizes (the continuous terms' responses converge like `1/m` or
//! `1/m^2`); TOTVAR's end terms are sampled by blocks beyond 2048.

use std::collections::HashMap;
use std::f64::consts::PI;
use std::sync::{Mutex, OnceLock};

use crate::estimator::Estimator;
use crate::model::Term;
use crate::total::run_differences;

/// A linear combination of the cumulative output: `(position in samples, weight)`.
type Comb = Vec<(i64, f64)>;

/// A quadratic form: `sum_f factor_f E[(c_f . x)^2] / norm`.
struct Form {
    combs: Vec<(f64, Comb)>,
    norm: f64,
    /// `tau / dt` of the point.
    tau: f64,
}

/// The generalised covariance of `term` at lag `h` samples (dt = 1, unit coefficient).
fn gcov(term: Term, h: i64) -> f64 {
    let h = h.unsigned_abs() as f64;
    match term {
        Term::Q => f64::from(h == 0.0),
        Term::N => -0.5 * h,
        Term::B if h == 0.0 => 0.0,
        Term::B => h * h * h.ln() / (2.0 * PI),
        Term::K => h * h * h / 12.0,
        Term::R => unreachable!("the ramp is deterministic"),
    }
}

/// `E[(c . x)^2]` under `term` alone with a unit coefficient.
fn expect(term: Term, c: &Comb) -> f64 {
    match term {
        Term::R => {
            let s: f64 = c.iter().map(|&(p, w)| w * (p * p) as f64 / 2.0).sum();
            s * s
        }
        Term::Q => {
            // Weights on the same sample add before squaring.
            let mut merged: HashMap<i64, f64> = HashMap::with_capacity(c.len());
            for &(p, w) in c {
                *merged.entry(p).or_insert(0.0) += w;
            }
            merged.values().map(|w| w * w).sum()
        }
        _ => {
            let mut total = 0.0;
            for &(pa, wa) in c {
                let row: f64 = c.iter().map(|&(pb, wb)| wb * gcov(term, pa - pb)).sum();
                total += wa * row;
            }
            total
        }
    }
}

impl Form {
    /// The response of every term: expectation over the Allan polynomial's term at `tau`.
    fn response(&self, terms: &[Term]) -> [f64; 5] {
        let mut r = [f64::NAN; 5];
        for &t in terms {
            let e: f64 = self
                .combs
                .iter()
                .map(|(f, c)| f * expect(t, c))
                .sum::<f64>()
                / self.norm;
            r[t.index()] = e / (t.weight() * self.tau.powi(t.exponent()));
        }
        r
    }
}

/// Second (or third) difference with spacing `m` from position `at`.
fn difference(at: i64, m: i64, weights: &[f64]) -> Comb {
    weights
        .iter()
        .enumerate()
        .map(|(j, &w)| (at + j as i64 * m, w))
        .collect()
}

const ALLAN: [f64; 3] = [1.0, -2.0, 1.0];
const HADAMARD: [f64; 4] = [-1.0, 3.0, -3.0, 1.0];

/// The form of `est` at averaging factor `m` on `n_phase` points (TOTVAR's ends need it).
fn form(est: Estimator, m: usize, n_phase: usize) -> Form {
    let mi = m as i64;
    let mf = m as f64;
    let one = |c: Comb, norm: f64| Form {
        combs: vec![(1.0, c)],
        norm,
        tau: mf,
    };
    match est {
        Estimator::Overlapping | Estimator::NonOverlapping => {
            one(difference(0, mi, &ALLAN), 2.0 * mf * mf)
        }
        Estimator::OverlappingHadamard | Estimator::Hadamard => {
            one(difference(0, mi, &HADAMARD), 6.0 * mf * mf)
        }
        Estimator::HadamardTotal if m == 1 => one(difference(0, 1, &HADAMARD), 6.0),
        Estimator::Modified => {
            let c = (0..mi)
                .flat_map(|j| difference(j, mi, &ALLAN))
                .collect::<Comb>();
            one(c, 2.0 * mf.powi(4))
        }
        Estimator::Total => total_form(m, n_phase),
        Estimator::ModifiedTotal | Estimator::HadamardTotal => reflected_form(est, m),
        Estimator::Theo1 | Estimator::TheoBr | Estimator::TheoH => {
            let h = mi / 2;
            let combs = (0..h)
                .map(|d| {
                    let c = vec![(0, 1.0), (h - d, -1.0), (mi, 1.0), (h + d, -1.0)];
                    (1.0 / (h - d) as f64, c)
                })
                .collect();
            Form {
                combs,
                norm: 0.75 * mf * mf,
                tau: 0.75 * mf,
            }
        }
    }
}

/// TOTVAR: the `N - 2m` interior terms are the Allan second difference; each of the `m - 1`
/// terms at an end reaches into the inverted reflection `x*_{-j} = 2 x_0 - x_j` (the right
/// end mirrors the left: the terms' increments are stationary). Beyond 2048 end terms, blocks
/// of them are represented by their middle term.
fn total_form(m: usize, n_phase: usize) -> Form {
    let mi = m as i64;
    let interior = n_phase.saturating_sub(2 * m) as f64;
    let mut combs = vec![(interior, difference(0, mi, &ALLAN))];
    let ends = m.saturating_sub(1);
    let block = ends.div_ceil(2048).max(1);
    let mut i = 1;
    while i <= ends {
        let len = block.min(ends + 1 - i);
        let c = (i + (len - 1) / 2) as i64;
        combs.push((
            2.0 * len as f64,
            vec![(0, 2.0), (mi - c, -1.0), (c, -2.0), (c + mi, 1.0)],
        ));
        i += len;
    }
    let mf = m as f64;
    Form {
        combs,
        norm: 2.0 * mf * mf * (n_phase - 2) as f64,
        tau: mf,
    }
}

/// MTOT and HTOT: every run of `3m` values gives the same expectation, the mean of its
/// `6m` squared differences ([`run_differences`], a linear map applied here to the unit
/// vectors). MTOT's runs are of the output, HTOT's of the rate `x_{j+1} - x_j`.
fn reflected_form(est: Estimator, m: usize) -> Form {
    let w = 3 * m;
    let half = w / 2;
    let mut weights = vec![vec![0.0; w]; 2 * w];
    let mut unit = vec![0.0; w];
    let mut ext = vec![0.0; w];
    for j in 0..w {
        unit[j] = 1.0;
        let mean1 = if j < half { 1.0 / half as f64 } else { 0.0 };
        let mean2 = if j >= w - half {
            1.0 / half as f64
        } else {
            0.0
        };
        let mut t = 0;
        run_differences(&unit, (mean1, mean2), m, &mut ext, |d| {
            weights[t][j] = d;
            t += 1;
        });
        unit[j] = 0.0;
    }
    let rate = est == Estimator::HadamardTotal;
    let combs = weights
        .into_iter()
        .map(|row| {
            let c: Comb = if rate {
                // sum_j u_j (x_{j+1} - x_j) on the output.
                (0..=w)
                    .map(|p| {
                        let up = if p < w { row[p] } else { 0.0 };
                        let down = if p > 0 { row[p - 1] } else { 0.0 };
                        (p as i64, down - up)
                    })
                    .collect()
            } else {
                row.iter()
                    .enumerate()
                    .map(|(p, &v)| (p as i64, v))
                    .collect()
            };
            (1.0 / (2 * w) as f64, c)
        })
        .collect();
    let mf = m as f64;
    let norm = if rate {
        6.0 * mf * mf
    } else {
        2.0 * mf.powi(4)
    };
    Form {
        combs,
        norm,
        tau: mf,
    }
}

/// Largest averaging factor whose form is summed exactly (`None`: always exact), and the
/// terms that limit applies to.
fn exact_limit(est: Estimator) -> Option<(usize, &'static [Term])> {
    const CONTINUOUS: &[Term] = &[Term::N, Term::B, Term::K];
    match est {
        // Q and R too: white phase is an exact power law (1/m) and the ramp exactly 1, which
        // the extrapolation keeps, and a combination of 3m samples is not built at m = L/3.
        Estimator::Modified => Some((256, &Term::ALL)),
        Estimator::Theo1 | Estimator::TheoBr => Some((1 << 14, CONTINUOUS)),
        Estimator::ModifiedTotal | Estimator::HadamardTotal => Some((32, &Term::ALL)),
        _ => None,
    }
}

/// A cached response: the estimator, `m`, and the record's points (TOTVAR only, else 0).
type Key = (Estimator, usize, usize);

/// The response of every term to `est` at averaging factor `m` (after pre-averaging) on a
/// record of `n_phase` points, without `TheoBR`'s ratio: `E[est] / (C_n tau^n)` per unit
/// `C_n`. Cached: the channels of a run share their grid.
pub fn response(est: Estimator, m: usize, n_phase: usize) -> [f64; 5] {
    static CACHE: OnceLock<Mutex<HashMap<Key, [f64; 5]>>> = OnceLock::new();
    let est = match est {
        Estimator::NonOverlapping => Estimator::Overlapping,
        Estimator::Hadamard => Estimator::OverlappingHadamard,
        // TheoH's Allan points are asked for as OAVAR; its others are TheoBR's.
        Estimator::TheoBr | Estimator::TheoH => Estimator::Theo1,
        e => e,
    };
    let key = (est, m, if est == Estimator::Total { n_phase } else { 0 });
    let cache = CACHE.get_or_init(Default::default);
    if let Some(r) = cache.lock().map(|c| c.get(&key).copied()).ok().flatten() {
        return r;
    }
    // A response below 1e-9 is a term the estimator cancels (HTOT's removed line leaves
    // the ramp in rounding only); the Hadamard variances cancel it by construction.
    let mut r = compute(est, m, n_phase).map(|v| if v.abs() < 1e-9 { 0.0 } else { v });
    if est.difference_order() == 3 {
        r[Term::R.index()] = 0.0;
    }
    if let Ok(mut c) = cache.lock() {
        c.insert(key, r);
    }
    r
}

fn compute(est: Estimator, m: usize, n_phase: usize) -> [f64; 5] {
    let Some((limit, capped)) = exact_limit(est).filter(|&(limit, _)| m > limit) else {
        return form(est, m, n_phase).response(&Term::ALL);
    };
    let exact: Vec<Term> = Term::ALL
        .into_iter()
        .filter(|t| !capped.contains(t))
        .collect();
    let mut r = form(est, m, n_phase).response(&exact);
    let at = |f: usize| response(est, f, n_phase);
    let (r4, r2, r1) = (at(limit / 4), at(limit / 2), at(limit));
    for &t in capped {
        let i = t.index();
        r[i] = extrapolate([r4[i], r2[i], r1[i]], limit as f64, m as f64);
    }
    r
}

/// The response at `m` from its values at `limit / 4`, `limit / 2` and `limit`: its
/// leading power `m^-s` (`s` the nearest integer to the last step's, 1 for white phase
/// under the modified variances, 0 for a response that settles) taken out, the rest taken
/// to converge like `q + a m^-p` with `p` from the ratio of the two steps (Richardson).
fn extrapolate(r: [f64; 3], limit: f64, m: f64) -> f64 {
    let s = if r[1] > 0.0 && r[2] > 0.0 {
        (r[1] / r[2]).log2().round()
    } else {
        0.0
    };
    let sizes = [limit / 4.0, limit / 2.0, limit];
    let [q4, q2, q1]: [f64; 3] = std::array::from_fn(|i| r[i] * sizes[i].powf(s));
    let (d1, d2) = (q4 - q2, q2 - q1);
    let ratio = d1 / d2;
    let q = if d2 != 0.0 && ratio > 1.05 && ratio.is_finite() {
        let p = ratio.log2();
        q1 - d2 * (1.0 - (limit / m).powf(p)) / (2f64.powf(p) - 1.0)
    } else {
        q1
    };
    q / m.powf(s)
}

#[cfg(test)]
#[path = "response_tests.rs"]
mod tests;
