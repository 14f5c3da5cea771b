//! How long to record: the uncertainty of each fitted coefficient predicted from the EDF of
//! the points the fit uses, and the recording length that brings it under a target (one
//! concern, the planner; at 400 lines with the target parser).
//!
//! On a record of `L` samples the curve's points are the octave grid up to the estimator's
//! limit, kept where their reliability (eq. (1), or `1 / sqrt(2 edf)`) is within the fit's
//! bound. At each kept point `i` the expected variance is the polynomial
//! `p(tau_i) = sum_X C_X^2 g_X(tau_i)`, and its estimate has the variance `2 p_i^2 / edf_i`,
//! `edf_i` the estimator's EDF for the noise type of the term leading there. The fit is
//! linear in the `C_X^2` with weights `v_i` (`1 / p_i^2` for WLS and, as its log-domain
//! counterpart, MPO; 1 for LS), so their covariance is the sandwich
//! `A^-1 B A^-1`, `A = G' V G`, `B = G' V S V G`, `G_iX = g_X(tau_i)`,
//! `S = diag(2 p_i^2 / edf_i)`, and the relative uncertainty of `C_X` is half that of
//! `C_X^2`:
//!
//! `u(C_X) = sqrt((A^-1 B A^-1)_XX) / (2 C_X^2)`.
//!
//! The points are taken as independent (neighbouring octave points of an overlapping
//! estimator are not quite); the planner test measures the prediction against the scatter
//! over simulated runs.

use crate::edf::point_edf;
use crate::estimator::{Estimator, Family};
use crate::fit::FitMethod;
use crate::grid::TauGrid;
use crate::model::{Coefficients, Term};

/// What the plan assumes of the analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOptions {
    /// The sample interval the run would be recorded at (s).
    pub dt_s: f64,
    /// The estimator the run would be analysed with (its EDF enters the uncertainty).
    pub estimator: Estimator,
    /// The fit's reliability bound (docs/method.md: 0.1).
    pub max_error: f64,
    /// The fit method (its weights).
    pub method: FitMethod,
}

/// Why no plan could be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A term or target that does not parse.
    #[error(transparent)]
    Parse(#[from] crate::ParseError),
    /// A sample interval that is not finite and > 0 (s).
    #[error("the sample interval dt = {0} s must be a finite number > 0")]
    Interval(f64),
    /// A reliability bound that is NaN or <= 0.
    #[error("the reliability bound {0} must be a number > 0")]
    Bound(f64),
    /// A term has a target but no level (0 or none) to predict from.
    #[error("term {0} has no level: give its coefficient (or fit a run that has it)")]
    NoLevel(Term),
    /// A term's level that is negative or not finite.
    #[error("the level of {0} must be a finite number >= 0 (0: the term is absent), not {1}")]
    Level(Term, f64),
    /// A term's target (relative uncertainty) outside (0, 1).
    #[error("the target for {0} must lie between 0 and 1 (a relative uncertainty), not {1}")]
    Target(Term, f64),
    /// The target would take more than [`MAX_SAMPLES`] samples.
    #[error(
        "{term} within {:.0} % needs more than {max_samples} samples ({:.0} h): its level is too low against the other terms",
        100.0 * target,
        hours
    )]
    TooLong {
        /// The term.
        term: Term,
        /// Its target, a relative standard uncertainty.
        target: f64,
        /// The most samples a plan considers ([`MAX_SAMPLES`]).
        max_samples: usize,
        /// That many samples in hours at the plan's interval.
        hours: f64,
    },
}

/// The noise type (alpha of `S_y ~ f^alpha`) of a term, for the EDF.
fn alpha_of(term: Term) -> i32 {
    match term {
        Term::Q => 2,
        Term::N => 0,
        Term::B => -1,
        // Rate ramp has no power-law alpha the Allan EDF accepts: the random walk's.
        Term::K | Term::R => -2,
    }
}

/// Predicted relative standard uncertainty of each coefficient of `levels` (Q N B K R
/// order; `None` for a term without level or no point) from a record of `samples`.
pub fn predicted_uncertainty(
    levels: &Coefficients,
    samples: usize,
    options: &PlanOptions,
) -> [Option<f64>; 5] {
    let est = options.estimator;
    let active: Vec<Term> = Term::ALL
        .into_iter()
        .filter(|&t| levels.get(t).is_some_and(|c| c > 0.0))
        .collect();
    let k = active.len();
    let factors = TauGrid::Octave
        .factors(est.max_m(samples), samples)
        .unwrap_or_default();
    // The fit's normal matrix A = G' V G and the middle of the sandwich B = G' V S V G,
    // V its weights and S = diag(2 p^2 / edf) the points' variances.
    let mut normal = vec![vec![0.0f64; k]; k];
    let mut middle = vec![vec![0.0f64; k]; k];
    for m in factors {
        let tau = est.tau_ratio() * m as f64 * options.dt_s;
        let g: Vec<f64> = active.iter().map(|&t| t.value(1.0, tau)).collect();
        let parts: Vec<f64> = active
            .iter()
            .zip(&g)
            .map(|(&t, gi)| levels.get(t).map_or(0.0, |c| c * c) * gi)
            .collect();
        let total: f64 = parts.iter().sum();
        let Some(lead) = (0..k).max_by(|&a, &b| parts[a].total_cmp(&parts[b])) else {
            continue;
        };
        let Some(edf) = point_edf(est, alpha_of(active[lead]), m, samples, 1) else {
            continue;
        };
        let reliability = match est.family() {
            Family::Allan => crate::confidence::relative_error(samples, m),
            _ => 1.0 / (2.0 * edf).sqrt(),
        };
        if reliability > options.max_error {
            continue;
        }
        let v = match options.method {
            FitMethod::Ls => 1.0,
            FitMethod::Mpo | FitMethod::Wls => 1.0 / (total * total),
        };
        let var = 2.0 * total * total / edf;
        for a in 0..k {
            for b in 0..k {
                normal[a][b] += v * g[a] * g[b];
                middle[a][b] += v * v * var * g[a] * g[b];
            }
        }
    }
    let cov = invert(normal).map(|inv| product(&product(&inv, &middle), &inv));
    let mut out = [None; 5];
    for (a, &t) in active.iter().enumerate() {
        let c2 = levels.get(t).map_or(0.0, |c| c * c);
        out[t.index()] = cov
            .as_ref()
            .and_then(|cov| (cov[a][a] > 0.0).then(|| 0.5 * cov[a][a].sqrt() / c2));
    }
    out
}

fn product(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = a.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| (0..n).map(|l| a[i][l] * b[l][j]).sum())
                .collect()
        })
        .collect()
}

/// The inverse of a small symmetric matrix by Gauss-Jordan elimination with partial
/// pivoting; `None` when it is singular (a term no kept point sees).
fn invert(mut a: Vec<Vec<f64>>) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let mut inv: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect();
    let scale = a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for col in 0..n {
        let pivot = (col..n).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
        if a[pivot][col].abs() <= 1e-13 * scale {
            return None;
        }
        a.swap(col, pivot);
        inv.swap(col, pivot);
        let p = a[col][col];
        for j in 0..n {
            a[col][j] /= p;
            inv[col][j] /= p;
        }
        for row in 0..n {
            if row != col {
                let f = a[row][col];
                for j in 0..n {
                    a[row][j] -= f * a[col][j];
                    inv[row][j] -= f * inv[col][j];
                }
            }
        }
    }
    Some(inv)
}

/// The length of `samples` at `dt_s` in words: hours from 2 h on, else minutes.
pub fn duration(samples: usize, dt_s: f64) -> String {
    let s = samples as f64 * dt_s;
    if s >= 2.0 * 3600.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.1} min", s / 60.0)
    }
}

/// Whether `options` can be planned with: an interval and a bound that are numbers > 0.
pub fn check(options: &PlanOptions) -> Result<(), PlanError> {
    if !(options.dt_s.is_finite() && options.dt_s > 0.0) {
        return Err(PlanError::Interval(options.dt_s));
    }
    if options.max_error.is_nan() || options.max_error <= 0.0 {
        return Err(PlanError::Bound(options.max_error));
    }
    Ok(())
}

/// The expected levels `[q, n, b, k, r]` as coefficients (0: the term is absent), each a
/// finite number >= 0.
pub fn levels(values: [f64; 5]) -> Result<Coefficients, PlanError> {
    for (t, &v) in Term::ALL.iter().zip(&values) {
        if !(v.is_finite() && v >= 0.0) {
            return Err(PlanError::Level(*t, v));
        }
    }
    Ok(Coefficients(values.map(|c| (c > 0.0).then_some(c))))
}

/// Most samples a plan looks at (2^34: 2 years at 250 Hz).
pub const MAX_SAMPLES: usize = 1 << 34;

/// The shortest record (samples, to about 2 %) at which every `(term, target)` is predicted
/// within its target.
pub fn required_samples(
    levels: &Coefficients,
    targets: &[(Term, f64)],
    options: &PlanOptions,
) -> Result<usize, PlanError> {
    check(options)?;
    for &(t, u) in targets {
        if !levels.get(t).is_some_and(|c| c > 0.0) {
            return Err(PlanError::NoLevel(t));
        }
        if !(u > 0.0 && u < 1.0) {
            return Err(PlanError::Target(t, u));
        }
    }
    let met = |n: usize| -> Option<Term> {
        let u = predicted_uncertainty(levels, n, options);
        targets
            .iter()
            .find(|(t, target)| u[t.index()].is_none_or(|v| v > *target))
            .map(|(t, _)| *t)
    };
    // Doubling to the first length that meets every target, then bisection in log length.
    let mut hi = 1024usize;
    let mut failing = met(hi);
    while let Some(term) = failing {
        if hi >= MAX_SAMPLES {
            let target = targets.iter().find(|t| t.0 == term).map_or(0.0, |t| t.1);
            return Err(PlanError::TooLong {
                term,
                target,
                max_samples: MAX_SAMPLES,
                hours: MAX_SAMPLES as f64 * options.dt_s / 3600.0,
            });
        }
        hi *= 2;
        failing = met(hi);
    }
    let mut lo = hi / 2;
    while hi as f64 > lo as f64 * 1.02 {
        let mid = ((lo as f64 * hi as f64).sqrt()) as usize;
        if met(mid).is_none() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(hi)
}

/// Where a run stands against one target: [`target_status`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetStatus {
    /// The term the target is for.
    pub term: Term,
    /// The relative standard uncertainty wanted.
    pub target: f64,
    /// The uncertainty predicted for the record so far from the fitted levels; `None` while
    /// the term has no level (not resolved yet).
    pub now: Option<f64>,
    /// Samples still to record: 0 once met; `None` while the term has no level, or when
    /// the target lies beyond what a plan looks at ([`MAX_SAMPLES`]).
    pub samples_needed: Option<usize>,
}

impl TargetStatus {
    /// Whether the target is met already (no more samples needed).
    pub fn met(&self) -> bool {
        self.samples_needed == Some(0)
    }
}

/// Each `(term, target)` for a record of `samples` whose fit found `levels`: the
/// uncertainty it is predicted to have now, and how many more samples bring it within its
/// target ([`required_samples`] with these levels, less those recorded).
pub fn target_status(
    levels: &Coefficients,
    samples: usize,
    targets: &[(Term, f64)],
    options: &PlanOptions,
) -> Vec<TargetStatus> {
    target_status_with(levels, samples, targets, options, |term, target| {
        required_samples(levels, &[(term, target)], options).ok()
    })
}

/// [`target_status`] with `required(term, target)` the record length that meets one target
/// with these levels ([`required_samples`], which a caller may keep while the levels stay).
pub fn target_status_with(
    levels: &Coefficients,
    samples: usize,
    targets: &[(Term, f64)],
    options: &PlanOptions,
    mut required: impl FnMut(Term, f64) -> Option<usize>,
) -> Vec<TargetStatus> {
    let now = predicted_uncertainty(levels, samples, options);
    targets
        .iter()
        .map(|&(term, target)| {
            let now = now[term.index()].filter(|_| levels.get(term).is_some_and(|c| c > 0.0));
            let samples_needed = match now {
                None => None,
                Some(u) if u <= target => Some(0),
                Some(_) => required(term, target).map(|n| n.saturating_sub(samples).max(1)),
            };
            TargetStatus {
                term,
                target,
                now,
                samples_needed,
            }
        })
        .collect()
}

/// A target `TERM=U`: a term letter and a relative standard uncertainty, as a fraction
/// (`B=0.1`) or in per cent (`K=20%`).
pub fn parse_target(s: &str) -> Result<(Term, f64), crate::ParseError> {
    let error = |message| crate::ParseError::new(crate::Parsed::Target, s, message);
    let (letter, value) = s
        .split_once('=')
        .ok_or_else(|| error(format!("'{s}' is not TERM=UNCERTAINTY, e.g. B=0.1")))?;
    let set: crate::model::TermSet = letter.parse()?;
    let [term] = set.iter().collect::<Vec<_>>()[..] else {
        return Err(error(format!("'{letter}' is not one term letter of QNBKR")));
    };
    let u: f64 = value
        .trim()
        .trim_end_matches('%')
        .parse()
        .map_err(|_| error(format!("'{value}' is not a number")))?;
    Ok((
        term,
        if value.trim().ends_with('%') {
            u / 100.0
        } else {
            u
        },
    ))
}

/// Targets separated by spaces or commas (`B=10% K=20%`); each in (0, 1).
pub fn parse_targets(s: &str) -> Result<Vec<(Term, f64)>, PlanError> {
    let targets = s
        .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
        .filter(|t| !t.is_empty())
        .map(parse_target)
        .collect::<Result<Vec<_>, _>>()?;
    for &(t, u) in &targets {
        check_target(t, u)?;
    }
    Ok(targets)
}

/// A target's uncertainty must lie in (0, 1).
pub fn check_target(term: Term, u: f64) -> Result<(), PlanError> {
    if u > 0.0 && u < 1.0 {
        Ok(())
    } else {
        Err(PlanError::Target(term, u))
    }
}

/// Targets as [`parse_targets`] reads them: `B=10% K=20%`.
pub fn targets_text(targets: &[(Term, f64)]) -> String {
    targets
        .iter()
        .map(|&(t, u)| {
            let p = 100.0 * u;
            if (p - p.round()).abs() < 1e-9 {
                format!("{t}={p:.0}%")
            } else {
                format!("{t}={p}%")
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The targets a followed recording is judged by when none are given: B within 10 %, K
/// within 20 % (the planner's example, docs/method.md).
pub const DEFAULT_TARGETS: [(Term, f64); 2] = [(Term::B, 0.1), (Term::K, 0.2)];
