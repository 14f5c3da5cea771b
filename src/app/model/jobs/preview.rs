//! The import dialog's jobs: the files previewed (and read again with a layout chosen),
//! and the topics of ROS bags listed for the bag dialog.

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};

use allan_core::load::TextOptions;
use allan_worker::{Slot, jobs};

use super::{JobKind, Jobs, Message};
use crate::app::model::import_spec::ImportSpec;

/// A preview job for the import dialog.
#[derive(Debug, Clone, PartialEq)]
pub struct PreviewJob {
    pub paths: Vec<PathBuf>,
    pub replace: Option<u64>,
    pub prefill: Option<Box<ImportSpec>>,
    /// The dialog's request these previews re-read with a layout it chose.
    pub reread: Option<(u64, TextOptions)>,
    /// The file is to be followed as it grows.
    pub follow: bool,
}

impl Jobs {
    /// Lists the topics of ROS bags for the bag dialog.
    pub fn topics(&mut self, paths: Vec<PathBuf>) {
        static LISTS: AtomicU64 = AtomicU64::new(1);
        let slot = Slot::Topics(LISTS.fetch_add(1, Ordering::Relaxed));
        let done = {
            let paths = paths.clone();
            move |r| Message::Topics(paths, r)
        };
        let handle = self
            .worker
            .submit(slot, jobs::bag_topics(paths.clone()), done);
        self.track(handle, JobKind::Topics { paths }, "queued");
    }

    /// Previews data files for the import dialog, read as `prefill` says (else detected).
    pub fn preview(
        &mut self,
        paths: Vec<PathBuf>,
        replace: Option<u64>,
        prefill: Option<ImportSpec>,
    ) {
        static PREVIEWS: AtomicU64 = AtomicU64::new(1);
        let slot = Slot::Preview(PREVIEWS.fetch_add(1, Ordering::Relaxed));
        let text = prefill.as_ref().map(|p| p.text.clone()).unwrap_or_default();
        let job = PreviewJob {
            paths,
            replace,
            prefill: prefill.map(Box::new),
            reread: None,
            follow: false,
        };
        self.run_preview(slot, job, text, "previewing");
    }

    /// Previews a recording to follow for the import dialog.
    pub fn preview_follow(&mut self, path: PathBuf) {
        static FOLLOWS: AtomicU64 = AtomicU64::new(1);
        let slot = Slot::Preview(u64::MAX - FOLLOWS.fetch_add(1, Ordering::Relaxed));
        let job = PreviewJob {
            paths: vec![path],
            replace: None,
            prefill: None,
            reread: None,
            follow: true,
        };
        self.run_preview(slot, job, TextOptions::default(), "previewing");
    }

    /// Previews the files of the import dialog's request `request` again, read with
    /// `text` (a layout the user chose); a newer re-read supersedes this one.
    /// (`growing`: the files are still being written, their whole lines are read.)
    pub fn reread(&mut self, request: u64, paths: Vec<PathBuf>, text: TextOptions, growing: bool) {
        let job = PreviewJob {
            paths,
            replace: None,
            prefill: None,
            reread: Some((request, text.clone())),
            follow: growing,
        };
        self.run_preview(Slot::Reread, job, text, "re-reading");
    }

    fn run_preview(&mut self, slot: Slot, job: PreviewJob, text: TextOptions, stage: &str) {
        let kind = JobKind::Preview {
            paths: job.paths.clone(),
            replace: job.replace,
        };
        let (paths, job_follow) = (job.paths.clone(), job.follow);
        let done = move |r| Message::Previewed(job, r);
        let handle = if job_follow {
            let read = jobs::preview_growing_files(paths, text);
            self.worker.submit(slot, read, done)
        } else {
            let read = jobs::preview_files(paths, text);
            self.worker.submit(slot, read, done)
        };
        self.track(handle, kind, stage);
    }
}
