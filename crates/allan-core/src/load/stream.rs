//! The byte stream under every reader: a file (gunzipped when its name ends in `.gz`)
//! that counts the compressed bytes it has read, reports them, and stops on cancel.

use std::io::{BufRead, BufReader, Read};
use std::path::Path;
use std::sync::atomic::Ordering;

use super::error::LoadError;
use super::types::Progress;

/// Reports at most this often (bytes).
const REPORT_EVERY: u64 = 1 << 20;

pub(super) struct Counting<'a, R> {
    inner: R,
    read: u64,
    total: u64,
    next_report: u64,
    progress: Option<&'a Progress<'a>>,
}

impl<R: Read> Read for Counting<'_, R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if let Some(p) = self.progress {
            if p.cancel.load(Ordering::Relaxed) {
                // Not `Interrupted`: readers retry those.
                return Err(std::io::Error::other(Cancelled));
            }
            if self.read >= self.next_report {
                (p.report)(self.read, self.total);
                self.next_report = self.read + REPORT_EVERY;
            }
        }
        let n = self.inner.read(buf)?;
        self.read += n as u64;
        if n == 0
            && let Some(p) = self.progress
        {
            (p.report)(self.total, self.total);
        }
        Ok(n)
    }
}

/// Marker inside the `io::Error` of a cancelled read.
#[derive(Debug)]
struct Cancelled;
impl std::fmt::Display for Cancelled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("cancelled")
    }
}
impl std::error::Error for Cancelled {}

/// Turns an I/O error of the stream into a [`LoadError`] (a cancel into `Cancelled`).
pub(super) fn io_error(path: &Path, e: std::io::Error) -> LoadError {
    if e.get_ref().is_some_and(|inner| inner.is::<Cancelled>()) {
        LoadError::Cancelled {
            path: path.to_path_buf(),
        }
    } else {
        LoadError::Io {
            path: path.to_path_buf(),
            source: e,
        }
    }
}

/// Opens `path` as a buffered byte stream, gunzipping `.gz`.
pub(super) fn open<'a>(
    path: &Path,
    progress: Option<&'a Progress<'a>>,
) -> Result<Box<dyn BufRead + 'a>, LoadError> {
    let file = std::fs::File::open(path).map_err(|e| io_error(path, e))?;
    let total = file.metadata().map_or(0, |m| m.len());
    let counting = Counting {
        inner: file,
        read: 0,
        total,
        next_report: 0,
        progress,
    };
    let gz = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gz"));
    Ok(if gz {
        Box::new(BufReader::with_capacity(
            1 << 16,
            flate2::read::MultiGzDecoder::new(BufReader::new(counting)),
        ))
    } else {
        Box::new(BufReader::with_capacity(1 << 16, counting))
    })
}
