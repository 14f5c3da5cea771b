//! # allan-core
//!
//! The numerical engine of Allan Studio: the Allan-variance family of estimators on a
//! validated sensor channel, the reliability bound of each point (METHOD.md eq. (1)),
//! chi-squared confidence intervals from Greenhall's equivalent degrees of freedom, the
//! five-term noise polynomial (Q N B K R, eq. (2)) fitted by the method's log-domain
//! multi-parameter optimisation (MPO) or by IEEE Std 952 Annex C least squares (LS, WLS),
//! unit conversion to report units, and a seedable simulator of the noise terms.
//!
//! Pure functions and types: no GUI, no printing, and no threads of its own (the optional
//! `parallel` feature evaluates the tau grid on rayon's global pool).

pub mod analysis;
pub mod confidence;
pub mod edf;
pub mod estimator;
pub mod fit;
pub mod grid;
pub mod load;
pub mod model;
pub mod noise_id;
mod phase;
pub mod report;
pub mod series;
pub mod sim;
pub mod unit;
pub mod units;

/// The member of `all` whose `name` equals `s`, ignoring case and surrounding space.
pub(crate) fn by_name<T: Copy>(all: &[T], name: impl Fn(T) -> &'static str, s: &str) -> Option<T> {
    all.iter()
        .copied()
        .find(|&v| name(v).eq_ignore_ascii_case(s.trim()))
}

/// `(a(), b())`, the two at once on rayon's pool with the `parallel` feature.
#[cfg(feature = "parallel")]
pub(crate) fn par_join<A: Send, B: Send>(
    a: impl FnOnce() -> A + Send,
    b: impl FnOnce() -> B + Send,
) -> (A, B) {
    rayon::join(a, b)
}

/// `(a(), b())`.
#[cfg(not(feature = "parallel"))]
pub(crate) fn par_join<A, B>(a: impl FnOnce() -> A, b: impl FnOnce() -> B) -> (A, B) {
    (a(), b())
}

/// `items.map(f)`, on rayon's pool with the `parallel` feature.
#[cfg(feature = "parallel")]
pub(crate) fn par_map<T: Sync, U: Send>(items: &[T], f: impl Fn(&T) -> U + Sync + Send) -> Vec<U> {
    use rayon::prelude::*;
    items.par_iter().map(f).collect()
}

/// `items.map(f)`.
#[cfg(not(feature = "parallel"))]
pub(crate) fn par_map<T, U>(items: &[T], f: impl Fn(&T) -> U) -> Vec<U> {
    items.iter().map(f).collect()
}

/// `items.into_iter().map(f)`, consuming the items, on rayon's pool with `parallel`.
#[cfg(feature = "parallel")]
pub(crate) fn par_map_into<T: Send, U: Send>(
    items: Vec<T>,
    f: impl Fn(T) -> U + Sync + Send,
) -> Vec<U> {
    use rayon::prelude::*;
    items.into_par_iter().map(f).collect()
}

/// `items.into_iter().map(f)`.
#[cfg(not(feature = "parallel"))]
pub(crate) fn par_map_into<T, U>(items: Vec<T>, f: impl Fn(T) -> U) -> Vec<U> {
    items.into_iter().map(f).collect()
}

pub use analysis::{AllanPoint, AllanVariance, AnalysisOptions, analyze, analyze_samples};
pub use estimator::Estimator;
pub use fit::{Fit, FitError, FitMethod, FitOptions, fit_curve};
pub use grid::{GridError, TauGrid};
pub use model::{Coefficients, Term, TermSet};
pub use series::{SampleKind, Series, SeriesError};
