//! The model's side of an import: the files waiting for the import dialog (previewed; a
//! bad file is listed with its reason and the good ones stay), their re-reads with a
//! layout the dialog chose, and the choices remembered per file header.

use allan_core::load::{Preview, TextOptions};

use allan_worker::{PerFile, WorkerError};

use crate::app::model::import_spec::ImportSpec;
use crate::app::model::jobs::PreviewJob;
use crate::app::model::opening::open_error;

/// Choices remembered (most recent first).
const REMEMBERED: usize = 20;

/// Data files waiting for the import dialog.
#[derive(Debug, Clone)]
pub struct ImportRequest {
    /// Tells one request from the next.
    pub id: u64,
    /// One per file, in order.
    pub previews: Vec<Preview>,
    /// The source the import re-analyses ("edit import").
    pub replace: Option<u64>,
    /// The choices to start from ("edit import", or remembered for this header).
    pub prefill: Option<ImportSpec>,
    /// The last re-read of the files with a layout the dialog chose.
    pub reread: Option<Reread>,
    /// The file is to be followed as it grows (File > Follow a recording…).
    pub follow: bool,
}

/// The files of a request read again with another separator, decimal comma or header.
#[derive(Debug, Clone)]
pub struct Reread {
    /// Tells one re-read from the next.
    pub id: u64,
    pub text: TextOptions,
    /// One preview per file, or why a file cannot be read so.
    pub previews: Result<Vec<Preview>, String>,
}

/// Fewer data rows than this are no run (three samples give one second difference).
pub const MIN_ROWS: usize = 3;

/// A request from the previews of the files (one per file, or why it cannot be read), and
/// the reason of every file that cannot be read.
pub fn request(
    id: u64,
    results: PerFile<Preview>,
    replace: Option<u64>,
    prefill: Option<ImportSpec>,
    remembered: &[(String, ImportSpec)],
    follow: bool,
) -> (Option<ImportRequest>, Vec<String>) {
    let mut previews = Vec::new();
    let mut errors = Vec::new();
    for r in results {
        match r {
            // (A recording followed may start with a row or none.)
            Ok(v) if v.rows < MIN_ROWS && !follow => errors.push(format!(
                "Could not open {}: {} data row{} — an Allan variance needs at least {MIN_ROWS} samples",
                v.path.display(),
                v.rows,
                if v.rows == 1 { "" } else { "s" }
            )),
            Ok(v) => previews.push(v),
            Err(e) => errors.push(format!("Could not open: {e}")),
        }
    }
    let prefill = prefill.or_else(|| {
        let key = ImportSpec::signature(previews.first()?);
        remembered
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, s)| s.clone())
    });
    let request = (!previews.is_empty()).then_some(ImportRequest {
        id,
        previews,
        replace,
        prefill,
        reread: None,
        follow: false,
    });
    (request, errors)
}

/// Previews back from the worker for the import dialog, under the id `id`: a re-read of
/// the open request's files, or a new request (which takes the place of the open one);
/// the errors for the error panel (each file that cannot be read, the files named).
pub fn on_previews(
    open: &mut Option<ImportRequest>,
    id: u64,
    job: PreviewJob,
    result: Result<PerFile<Preview>, WorkerError>,
    remembered: &[(String, ImportSpec)],
) -> Vec<String> {
    if let Some((request, text)) = job.reread {
        // A re-read is of files previewed once already: one failing is the error.
        let previews = result.map_err(|e| e.to_string()).and_then(|files| {
            files
                .into_iter()
                .collect::<Result<_, _>>()
                .map_err(|e| e.to_string())
        });
        if let Some(r) = open.as_mut().filter(|r| r.id == request) {
            r.reread = Some(Reread { id, text, previews });
        }
        return Vec::new();
    }
    match result {
        Ok(results) => {
            let prefill = job.prefill.map(|p| *p);
            let (mut new, errors) =
                request(id, results, job.replace, prefill, remembered, job.follow);
            if let Some(r) = new.as_mut() {
                r.follow = job.follow;
            }
            if new.is_some() {
                *open = new;
            }
            errors
        }
        Err(e) => vec![open_error(&job.paths, &e)],
    }
}

/// Why `previews` cannot be runs of one unit (their columns differ), if they cannot.
pub fn mismatch(previews: &[Preview]) -> Option<String> {
    let first = previews.first()?;
    previews.iter().skip(1).find(|p| p.names != first.names).map(|p| {
        format!(
            "{} has the columns {}, {} has {}: files are runs of one unit only when their columns match (remove one with ×)",
            p.path.display(),
            p.names.join(", "),
            first.path.display(),
            first.names.join(", ")
        )
    })
}

/// Remembers `spec` for files with the columns of `preview`.
pub fn remember(remembered: &mut Vec<(String, ImportSpec)>, preview: &Preview, spec: &ImportSpec) {
    let key = ImportSpec::signature(preview);
    remembered.retain(|(k, _)| *k != key);
    remembered.insert(0, (key, spec.clone()));
    remembered.truncate(REMEMBERED);
}
