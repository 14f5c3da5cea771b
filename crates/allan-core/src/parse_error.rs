//! Why a text did not read as one of the engine's values: what it was to be read as (a
//! type front ends can match on), the text, and a message naming what is accepted.

/// What a text was to be read as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parsed {
    /// An input kind ([`SampleKind`](crate::SampleKind)).
    SampleKind,
    /// A fit method ([`FitMethod`](crate::FitMethod)).
    FitMethod,
    /// A binary layout, `TYPE:CHANNELS[:HEADER_BYTES]`.
    BinaryFormat,
    /// A set of term letters (`QNB`).
    TermSet,
    /// A term letter with a relative uncertainty (`B=10%`).
    Target,
    /// A rate unit (`deg/s`, `rad/s`, `m/s^2`, ...).
    RateUnit,
    /// A variance estimator's name (`oavar`, `mvar`, ...).
    Estimator,
    /// A drift to remove (`linear`, `quadratic`).
    Drift,
    /// A gap treatment (`split`, `fill`).
    GapMode,
    /// A temperature compensation (`linear`).
    TemperatureModel,
    /// A noise model (`N+GM+K`).
    Model,
}

/// A text that does not read as what it was to be.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ParseError {
    /// What it was to be read as.
    pub what: Parsed,
    /// The text as given.
    pub text: String,
    message: String,
}

impl ParseError {
    /// `text` is not a `what`: `message` says why and what is accepted.
    pub fn new(what: Parsed, text: &str, message: String) -> Self {
        Self {
            what,
            text: text.to_owned(),
            message,
        }
    }
}
