//! What the jobs are: an open job's request, what a running job is for, the typed
//! message each job hands back, a job in flight with its progress.

use std::path::PathBuf;
use std::sync::Arc;

use allan_core::fit::{Fit, FitOptions};
use allan_core::load::Preview;
use allan_core::load::bag::TopicInfo;
use allan_worker::{JobHandle, JobId, LoadedUnit, OpenPart, PerFile, Uncertainties, WorkerError};

use super::PreviewJob;
use crate::app::model::import_spec::ImportSpec;
use crate::app::model::keys::BootstrapKey;
use crate::app::model::keys::CurveId;
use crate::app::model::settings::AnalysisSettings;
use crate::app::model::steps::WindowSteps;

/// An open job: the files, the source they re-analyse (its id is kept) and the import
/// dialog's choices they were opened with.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenJob {
    pub paths: Vec<PathBuf>,
    pub replace: Option<u64>,
    pub import: Option<ImportSpec>,
    /// The window's preprocessing, over the unit's own.
    pub steps: WindowSteps,
    /// The estimator and grid the curves are computed with (set when it is submitted):
    /// what the unit's results are labelled with.
    pub analysis: AnalysisSettings,
}

/// What a running job is for (the status line, the data panel's cancel buttons, and which
/// jobs a closed source takes with it).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum JobKind {
    /// Open files; `replace`: the source they re-analyse.
    Open {
        paths: Vec<PathBuf>,
        replace: Option<u64>,
        /// The source that shows the channels as they arrive (a new unit's).
        shown_as: Option<u64>,
    },
    /// Previews of data files for the import dialog.
    Preview {
        paths: Vec<PathBuf>,
        replace: Option<u64>,
    },
    /// The topics of ROS bags for the bag dialog.
    Topics {
        paths: Vec<PathBuf>,
    },
    Fit(CurveId),
    /// The bootstrap uncertainties of a unit's table.
    Bootstrap {
        source: u64,
    },
    /// The spectra of a unit's channels.
    Spectra {
        source: u64,
    },
    /// A file being exported.
    Export {
        path: PathBuf,
    },
    /// The stationarity of one curve's run.
    Stationarity(CurveId),
}

/// What a job hands back, with its typed result: each job's result is made into its own
/// variant when the job is submitted, so none can be taken for another's.
#[derive(Debug)]
pub enum Message {
    /// A part of an open job's result (the unit read, or one channel analysed).
    Part(Arc<OpenJob>, OpenPart),
    Opened(Arc<OpenJob>, Result<LoadedUnit, WorkerError>),
    Previewed(PreviewJob, Result<PerFile<Preview>, WorkerError>),
    Topics(Vec<PathBuf>, Result<PerFile<Vec<TopicInfo>>, WorkerError>),
    /// A curve's fits made with these options, one per method, in [`FitMethod::ALL`]'s
    /// order.
    Fitted(CurveId, FitOptions, Result<Vec<Fit>, WorkerError>),
    Bootstrapped(u64, BootstrapKey, Result<Uncertainties, WorkerError>),
    /// A unit's spectra are in its channels (each with its own error, if any).
    Spectra(u64, Result<(), WorkerError>),
    /// A curve's stationarity is in its channel.
    Stationarity(CurveId, Result<(), WorkerError>),
    Written(PathBuf, Result<(), WorkerError>),
    /// A step of a followed recording: the unit as it stands when it grew.
    Followed(
        u64,
        Result<Option<(LoadedUnit, allan_worker::follow::FollowStatus)>, WorkerError>,
    ),
}

/// A message from a job still tracked, with the source its open job shows the unit in.
pub struct Arrival {
    pub job: JobId,
    pub shown_as: Option<u64>,
    pub message: Message,
}

/// A job in flight, with its last progress.
pub struct Job {
    pub handle: JobHandle,
    pub kind: JobKind,
    pub stage: String,
    pub fraction: f32,
    /// The channels an open job has analysed so far.
    pub curves: usize,
}
