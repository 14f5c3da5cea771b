//! The worker jobs the model submits (open, fit one curve, build a report table) and how
//! the model keeps track of them.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use allan_core::AllanVariance;
use allan_core::fit::{FitMethod, FitOptions};
use allan_core::report::ReportOptions;
use allan_core::unit::UnitSpec;
use allan_worker::{JobHandle, LoadedUnit, Slot, Worker, jobs};

use super::command::CurveId;
use super::import_spec::ImportSpec;
use super::settings::{Settings, other_method};
use super::source::ReportKey;

/// What an open job opens.
pub enum Opening {
    UnitFile(PathBuf),
    /// Data files as the import dialog set them up.
    Import(UnitSpec),
}

/// Opens a unit file, or imported data files, and analyses every run with the settings'
/// estimator and grid.
pub fn open(worker: &mut Worker, what: Opening, settings: &Settings) -> JobHandle {
    static LOADS: AtomicU64 = AtomicU64::new(1);
    let slot = Slot::Load(LOADS.fetch_add(1, Ordering::Relaxed));
    let analysis = settings.analysis.options();
    match what {
        Opening::UnitFile(path) => worker.submit(slot, jobs::open_unit(path, analysis)),
        Opening::Import(spec) => worker.submit(slot, jobs::open_spec(spec, analysis)),
    }
}

/// Fits one curve by every method (the drawn one can then change without a re-fit).
pub fn fit(
    worker: &mut Worker,
    id: CurveId,
    curve: Arc<AllanVariance>,
    options: FitOptions,
) -> JobHandle {
    let job = jobs::fit(curve, options, FitMethod::ALL.to_vec());
    worker.submit(Slot::Fit(id.source, id.run, id.channel), job)
}

/// The report table of a source for the settings: the chosen method and the one beside it.
pub fn report(
    worker: &mut Worker,
    source: u64,
    unit: Arc<LoadedUnit>,
    settings: &Settings,
) -> JobHandle {
    let f = &settings.fit;
    let options = ReportOptions {
        fit: *f,
        methods: vec![f.method, other_method(f.method)],
        bootstrap: settings.bootstrap,
        ..Default::default()
    };
    worker.submit(Slot::Report(source), jobs::report(unit, options))
}

/// What a running job is for.
#[derive(Debug, Clone, PartialEq)]
pub enum JobKind {
    /// Open files; `replace`: the source they re-analyse (its id is kept).
    Open {
        paths: Vec<PathBuf>,
        replace: Option<u64>,
        /// The import dialog's choices the files were opened with.
        import: Option<ImportSpec>,
    },
    Fit(CurveId),
    Report {
        source: u64,
        key: ReportKey,
    },
}

/// A job in flight, with its last progress.
pub struct Job {
    pub handle: JobHandle,
    pub kind: JobKind,
    pub stage: String,
    pub fraction: f32,
}

/// The file names of `paths`, for messages.
pub fn names(paths: &[PathBuf]) -> String {
    paths
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The error panel's line for files that could not be opened: load errors name their file
/// already; others get the files named here.
pub fn open_error(paths: &[PathBuf], e: &allan_worker::WorkerError) -> String {
    let text = e.to_string();
    if paths
        .iter()
        .any(|p| text.contains(&p.display().to_string()))
    {
        format!("Could not open: {text}")
    } else {
        format!("Could not open {}: {text}", names(paths))
    }
}
