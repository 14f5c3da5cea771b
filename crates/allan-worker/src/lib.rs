//! Background jobs for Allan Studio: loading runs, computing variance curves and fitting
//! them run on a rayon pool, away from the UI thread.
//!
//! A job reports progress (a stage and a fraction) and can be cancelled: dropping its
//! [`JobHandle`] cancels it. Each job has a typed result (`Result<T, WorkerError>`), which
//! the caller turns into its own message type at submission; messages and progress come
//! back as [`Event`]s over a bounded channel; a wake-up callback (the GUI sets it to
//! `request_repaint`) is called after each part, result and cancellation (not after
//! progress, which a window draws on its own clock). A job that fails or panics ends with
//! its error (a panic is [`WorkerError::Panic`]), never a hung or crashed caller. A newer
//! job submitted in the same [`Slot`] supersedes the older one: the older is cancelled and
//! its result, if it still comes, is dropped.
//!
//! Nothing here knows about egui.

pub mod envelope;
mod error;
pub mod follow;
pub mod jobs;
mod output;
mod worker;

pub use envelope::Envelope;
pub use error::{NotFollowed, WorkerError};
pub use output::{
    ChannelRun, FitOf, LoadedRun, LoadedUnit, OpenPart, PerFile, SpectrumFailure, Stationarity,
    StationarityError, Uncertainties,
};
pub use worker::{Context, Event, JobHandle, JobId, NoParts, Slot, Worker};
