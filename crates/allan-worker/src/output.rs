//! What the jobs give back: an analysed unit (and its parts as they come), the fits of a
//! curve, the bootstrap uncertainties of a table.

use std::sync::{Arc, OnceLock};

use allan_core::AllanVariance;
use allan_core::fit::FitMethod;
use allan_core::spectrum::{Psd, SpectrumError};
use allan_core::unit::UnitSpec;

use crate::envelope::Envelope;

/// One fit of a unit's curves: (run, channel, method).
pub type FitOf = (usize, usize, FitMethod);

/// A part of an open job's result handed back ahead of the rest.
#[derive(Debug)]
pub enum OpenPart {
    /// The unit read, its runs not yet analysed.
    Started(Box<UnitSpec>),
    /// One channel of one run analysed.
    Channel {
        run: usize,
        channel: usize,
        data: ChannelRun,
    },
}

/// What a bootstrap job gives back: the standard uncertainties (fit units) of the five
/// terms per (run, channel, method).
pub type Uncertainties = Vec<(FitOf, [Option<f64>; 5])>;

/// One file's result of a job over several files, or why that file cannot be read.
pub type PerFile<T> = Vec<Result<T, allan_core::load::LoadError>>;

/// One channel of one run: its variance curve, its samples for drawing, and the Welch PSD
/// of its rate (physical unit^2 / Hz, one-sided), filled in once computed: a job of its
/// own after the fits ([`crate::jobs::spectra`]), so the curves and table come first.
#[derive(Debug, Clone)]
pub struct ChannelRun {
    pub curve: Arc<AllanVariance>,
    pub envelope: Arc<Envelope>,
    pub spectrum: Arc<OnceLock<Result<Psd, SpectrumFailure>>>,
    /// The dynamic Allan deviation and the halves check, made when first looked at.
    pub stationarity: Arc<OnceLock<Result<Stationarity, StationarityError>>>,
    /// The run's temperature column for drawing beside the rate (one for every channel of
    /// the run), with its name.
    pub temperature: Option<Arc<(String, Envelope)>>,
}

impl ChannelRun {
    /// The spectrum, `None` while it is being computed.
    pub fn spectrum(&self) -> Option<&Result<Psd, SpectrumFailure>> {
        self.spectrum.get()
    }
}

/// Whether a run is stationary: the overlapping Allan deviation over a sliding window, and
/// the run's halves compared ([`allan_core::dynamic`]), of the rate as read.
#[derive(Debug, Clone)]
pub struct Stationarity {
    pub window_s: f64,
    pub step_s: f64,
    pub windows: Vec<allan_core::dynamic::Window>,
    pub halves: allan_core::dynamic::Halves,
}

/// Why a channel has no spectrum.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SpectrumFailure {
    /// The channel's rate gives none.
    #[error(transparent)]
    Spectrum(#[from] SpectrumError),
    /// The job that makes the spectra of its source failed (its error, shared by every
    /// channel it left without).
    #[error("the spectra job failed: {0}")]
    Job(Arc<crate::WorkerError>),
}

/// Why a channel's stationarity is not drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StationarityError {
    /// Cumulative samples: their drawn f32 copy has lost the digits their differences need.
    #[error(
        "not drawn for cumulative (angle) samples: allan-studio dynamic computes it from the file"
    )]
    AngleSamples,
    /// The map or the halves check could not be made.
    #[error(transparent)]
    Dynamic(#[from] allan_core::dynamic::DynamicError),
}

/// One run: its sample interval and its channels, in the unit's channel order.
#[derive(Debug, Clone)]
pub struct LoadedRun {
    pub dt_s: f64,
    pub channels: Vec<ChannelRun>,
}

/// A unit (from a unit file, or set up by the import dialog) with every run analysed.
#[derive(Debug, Clone)]
pub struct LoadedUnit {
    pub spec: UnitSpec,
    pub runs: Vec<LoadedRun>,
}

impl LoadedUnit {
    /// Every channel of every run with its run's sample interval (s).
    pub fn channels(&self) -> impl Iterator<Item = (&ChannelRun, f64)> {
        self.runs
            .iter()
            .flat_map(|r| r.channels.iter().map(move |c| (c, r.dt_s)))
    }

    /// `curves[run][channel]`, for the report (shared, not copied).
    pub fn curves(&self) -> Vec<Vec<Arc<AllanVariance>>> {
        self.runs
            .iter()
            .map(|r| r.channels.iter().map(|c| c.curve.clone()).collect())
            .collect()
    }
}
