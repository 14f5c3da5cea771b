//! The views of the central panel: curves, compare, raw, stationarity and spectrum. Each reads the
//! model and gives back commands.

pub(crate) mod compare;
pub(crate) mod curves;
pub(crate) mod legend;
pub(crate) mod limits;
pub(crate) mod raw;
pub(crate) mod spectrum;
pub(crate) mod stationarity;
