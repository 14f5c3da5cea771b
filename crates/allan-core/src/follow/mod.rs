//! A recording followed while a logger still writes it: the file read as it grows
//! ([`tail`]), its rows decoded ([`source`]), the variance curve of each channel kept
//! up to date in proportion to the samples that arrive ([`curve`]), and its fit made again
//! when it could have changed ([`fit`]).

pub mod curve;
pub mod fit;
pub mod source;
pub mod tail;

pub use curve::GrowingCurve;
pub use fit::FollowedFit;
pub use source::{FollowError, FollowSpec, Growing, Update};
pub use tail::{Poll, Restart, Tail};
