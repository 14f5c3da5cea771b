//! # allan-core
//!
//! The numerical engine of Allan Studio: the Allan-variance family of estimators on a
//! validated sensor channel, the reliability bound of each point (docs/method.md eq. (1)),
//! chi-squared confidence intervals from Greenhall's equivalent degrees of freedom, the
//! five-term noise polynomial (Q N B K R, eq. (2)) fitted by the method's log-domain
//! multi-parameter optimisation (MPO) or by IEEE Std 952 Annex C least squares (LS, WLS),
//! unit conversion to report units, and a seedable simulator of the noise terms.
//!
//! Pure functions and types: no GUI, no printing, and no threads of its own (the optional
//! `parallel` feature evaluates the tau grid on rayon's global pool).
//!
//! ## A worked example
//!
//! One hour at 100 Hz of a gyro with white rate noise only (angle random walk N =
//! 0.01 deg/s/sqrt(Hz), i.e. 0.6 deg/sqrt(h)), simulated as angle increments per sample,
//! its overlapping Allan variance on the octave grid, and the five-term MPO fit, which
//! must find that N again (the estimate's own scatter here is about 1 %):
//!
//! ```
//! use allan_core::sim::{NoiseSpec, simulate};
//! use allan_core::{AnalysisOptions, FitOptions, SampleKind, Term, analyze_samples, fit_curve};
//!
//! let dt_s = 0.01;
//! let spec = NoiseSpec { q: 0.0, n: 0.01, b: 0.0, k: 0.0, r: 0.0 };
//! let increments = simulate(&spec, dt_s, 360_000, 7);
//! let options = AnalysisOptions::default(); // OAVAR, octave grid, 68 % intervals
//! let curve = analyze_samples(increments, dt_s, SampleKind::Increments, 1.0, &options)?;
//! // sigma^2(tau) = N^2 / tau for white rate noise: at tau = 1.28 s (m = 128),
//! // sigma^2 = N^2 / 1.28 s.
//! let at_1s = curve.points.iter().find(|p| p.tau_s == 1.28).unwrap();
//! assert!((at_1s.avar * 1.28 / 1e-4 - 1.0).abs() < 0.1);
//! let fit = fit_curve(&curve, &FitOptions::default())?; // MPO, QNBKR, eq. (1) bound 0.1
//! let n = fit.coefficients.get(Term::N).unwrap(); // deg/s/sqrt(Hz) = deg/sqrt(s)
//! assert!((n / 0.01 - 1.0).abs() < 0.05, "N = {n}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The entry points: [`Series`] and [`analyze`] (or [`analyze_samples`] from raw
//! samples) give an [`AllanVariance`]; [`fit_curve`] its [`Fit`]; [`units`] converts the
//! coefficients to report units; [`load`] reads files, [`unit`](mod@unit) unit files, [`report`] a
//! unit's table, [`plan`] the length to record, [`sim`] simulates the terms.

#![warn(missing_docs)]

mod analysis;
pub mod confidence;
pub mod dynamic;
pub mod edf;
mod estimator;
pub mod fit;
pub mod follow;
pub mod gauss_markov;
mod grid;
pub mod load;
mod mean;
pub mod mean_curve;
mod model;
mod noise_id;
mod parse_error;
mod phase;
pub mod plan;
pub mod prepare;
pub mod preprocess;
pub mod readout;
mod reduce;
pub mod report;
pub mod response;
mod response_at;
pub mod segments;
mod series;
pub mod sim;
pub mod spectrum;
mod theo;
mod total;
pub mod unit;
pub mod units;
mod util;

pub use analysis::{
    AllanPoint, AllanVariance, AnalysisError, AnalysisOptions, analyze, analyze_samples,
};
pub use estimator::{Estimator, Family};
pub use fit::{Fit, FitError, FitMethod, FitOptions, fit_curve, fit_selection};
pub use grid::{GridError, TauGrid};
pub use model::{Coefficients, Term, TermSet};
pub use parse_error::{ParseError, Parsed};
pub use series::{SampleKind, Series, SeriesError};
