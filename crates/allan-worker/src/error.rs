//! Why a job gave no result: the engine's errors kept as their types, the caller's own,
//! a cancel, a panic.

/// Why a job gave no result: the engine's error, kept as its type, or the caller's own.
#[derive(Debug, thiserror::Error)]
pub enum WorkerError {
    /// A file could not be read (the message names it, with its line and column).
    #[error(transparent)]
    Load(allan_core::load::LoadError),
    /// A unit file was refused (the message names it).
    #[error(transparent)]
    Unit(allan_core::unit::UnitError),
    /// A run's channel could not be analysed or fitted (the message names the run file
    /// and the channel).
    #[error(transparent)]
    Report(allan_core::report::ReportError),
    /// A recording followed could not be read or analysed (the message names it).
    #[error(transparent)]
    Follow(allan_core::follow::FollowError),
    /// A recording that cannot be followed as asked.
    #[error(transparent)]
    NotFollowed(#[from] NotFollowed),
    /// A curve could not be fitted.
    #[error(transparent)]
    Fit(#[from] allan_core::fit::FitError),
    /// A fit's bootstrap could not be made; `label` names its run file and channel.
    #[error("{label}: {source}")]
    Bootstrap {
        label: String,
        source: allan_core::fit::FitError,
    },
    /// The caller's own job failed (the window's exports), with the file it is about.
    #[error("{source}")]
    Caller {
        file: Option<std::path::PathBuf>,
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The job stopped because it was cancelled (its handle dropped, a newer job in its
    /// slot); the caller never sees it as a failure.
    #[error("cancelled")]
    Cancelled,
    /// The job panicked: a bug, reported instead of crashing the caller.
    #[error("internal error (please report): {0}")]
    Panic(String),
}

/// Why a recording is not followed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum NotFollowed {
    /// A unit of several runs (`.0` of them).
    #[error("a recording is followed one file at a time, not {0}")]
    SeveralRuns(usize),
    /// A unit with preprocessing steps.
    #[error(
        "a recording is followed as it is written: its preprocessing steps apply to the finished file (take them out of the import, or open the file once finished)"
    )]
    Preprocessed,
    /// Nothing was read, so the file gives no sample interval.
    #[error("{}: no sample interval: nothing was read", path.display())]
    NothingRead { path: std::path::PathBuf },
}

impl WorkerError {
    /// The caller's own error `source`, about `file` when it is about one.
    pub fn caller(
        file: Option<std::path::PathBuf>,
        source: impl Into<Box<dyn std::error::Error + Send + Sync>>,
    ) -> Self {
        Self::Caller {
            file,
            source: source.into(),
        }
    }

    /// The file an error is about, when its message names it.
    pub fn file(&self) -> Option<&std::path::Path> {
        use allan_core::follow::FollowError;
        use allan_core::report::ReportError;
        match self {
            Self::Load(e)
            | Self::Report(ReportError::Load(e))
            | Self::Follow(FollowError::Load(e)) => Some(e.path()),
            Self::Unit(e) => Some(e.path()),
            Self::Follow(FollowError::Analysis { path, .. })
            | Self::NotFollowed(NotFollowed::NothingRead { path }) => Some(path),
            Self::Caller { file, .. } => file.as_deref(),
            Self::Report(_)
            | Self::NotFollowed(_)
            | Self::Fit(_)
            | Self::Bootstrap { .. }
            | Self::Cancelled
            | Self::Panic(_) => None,
        }
    }
}

impl From<allan_core::load::LoadError> for WorkerError {
    /// A load error; a cancelled load is [`WorkerError::Cancelled`].
    fn from(e: allan_core::load::LoadError) -> Self {
        match e {
            allan_core::load::LoadError::Cancelled { .. } => Self::Cancelled,
            e => Self::Load(e),
        }
    }
}

impl From<allan_core::unit::UnitError> for WorkerError {
    /// A unit error; one of reading a run is the run's load error.
    fn from(e: allan_core::unit::UnitError) -> Self {
        match e {
            allan_core::unit::UnitError::Read(e) => e.into(),
            e => Self::Unit(e),
        }
    }
}

impl From<allan_core::report::ReportError> for WorkerError {
    /// A report error; one of loading is the run's load error.
    fn from(e: allan_core::report::ReportError) -> Self {
        match e {
            allan_core::report::ReportError::Load(e) => e.into(),
            e => Self::Report(e),
        }
    }
}

impl From<allan_core::follow::FollowError> for WorkerError {
    /// A follow error; one of loading is the file's load error.
    fn from(e: allan_core::follow::FollowError) -> Self {
        match e {
            allan_core::follow::FollowError::Load(e) => e.into(),
            e @ allan_core::follow::FollowError::Analysis { .. } => Self::Follow(e),
        }
    }
}
