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

pub mod analysis;
pub mod confidence;
pub mod dynamic;
pub mod edf;
pub mod estimator;
pub mod fit;
pub mod follow;
pub mod grid;
pub mod load;
mod mean;
pub mod mean_curve;
pub mod model;
pub mod noise_id;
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
pub mod series;
pub mod sim;
pub mod spectrum;
pub mod theo;
mod total;
pub mod unit;
pub mod units;
mod util;

pub use analysis::{AllanPoint, AllanVariance, AnalysisOptions, analyze, analyze_samples};
pub use estimator::Estimator;
pub use fit::{Fit, FitError, FitMethod, FitOptions, fit_curve, fit_selection};
pub use grid::{GridError, TauGrid};
pub use model::{Coefficients, Term, TermSet};
pub use parse_error::{ParseError, Parsed};
pub use series::{SampleKind, Series, SeriesError};
