//! A file read as it grows: each poll returns the bytes written since the last one, and
//! says when the file was cut shorter or replaced by another (a logger restarted, a log
//! rotated), after which it is read again from its start.
//!
//! The file is read through ordinary reads, never mapped: a mapped file that another
//! program truncates ends the reader with a bus error.

use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use crate::load::LoadError;

/// Bytes at the start of the file compared at each poll: a file written again from its
/// start (truncated and grown past the point read before one poll) differs there.
const HEAD_BYTES: usize = 256;

/// The most read in one poll, so that catching up with a long file holds a bounded
/// buffer; the caller polls again at once while a poll returns this much.
pub const POLL_MAX_BYTES: usize = 8 << 20;

/// Why a followed file is read again from its start.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Restart {
    /// The file is shorter than what was read.
    Truncated {
        /// Bytes read before.
        read_bytes: u64,
        /// The file's size now (bytes).
        now_bytes: u64,
    },
    /// Another file has the name now (the one read was moved or deleted).
    Replaced,
    /// The file's first bytes changed: it was written again from its start.
    Rewritten,
}

impl std::fmt::Display for Restart {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Truncated {
                read_bytes,
                now_bytes,
            } => write!(
                f,
                "the file shrank from {read_bytes} to {now_bytes} bytes (truncated): following it again from its start"
            ),
            Self::Replaced => f.write_str(
                "another file has the name now (the one followed was moved, rotated or deleted): following the new file from its start",
            ),
            Self::Rewritten => f.write_str(
                "the file's first bytes changed (it was written again from its start): following it again from its start",
            ),
        }
    }
}

/// What a poll found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Poll {
    /// This many new bytes were appended to the buffer.
    Grew(usize),
    /// Nothing new.
    Same,
    /// The file was cut or replaced: everything read before is void, and the next poll
    /// reads the file from its start.
    Restarted(Restart),
}

/// A regular file followed as it grows.
#[derive(Debug)]
pub struct Tail {
    path: PathBuf,
    file: File,
    identity: Option<(u64, u64)>,
    /// Bytes read so far.
    offset: u64,
    /// The first bytes read (up to [`HEAD_BYTES`]).
    head: Vec<u8>,
}

impl Tail {
    /// Opens `path` (a regular file; compressed files are refused: a compressed stream
    /// being written cannot be decoded up to its end).
    pub fn open(path: &Path) -> Result<Self, LoadError> {
        let meta = crate::load::check_kind(path)?;
        if meta.is_dir() {
            return Err(LoadError::Directory {
                path: path.to_path_buf(),
            });
        }
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("gz"))
        {
            return Err(LoadError::Binary {
                path: path.to_path_buf(),
                message: "a compressed file cannot be followed while it is written (its stream is decoded only once finished): follow the uncompressed file".into(),
            });
        }
        let file = File::open(path).map_err(|e| io(path, e))?;
        let identity = identity(&file.metadata().map_err(|e| io(path, e))?);
        Ok(Self {
            path: path.to_path_buf(),
            file,
            identity,
            offset: 0,
            head: Vec::new(),
        })
    }

    /// The file followed.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Bytes read so far.
    pub fn offset(&self) -> u64 {
        self.offset
    }

    /// Appends to `out` what was written since the last poll (at most
    /// [`POLL_MAX_BYTES`]), or says that the file was cut or replaced.
    pub fn poll(&mut self, out: &mut Vec<u8>) -> Result<Poll, LoadError> {
        let path = self.path.clone();
        // Another file under the name: the new one is followed from its start.
        if let Ok(meta) = std::fs::metadata(&path)
            && identity(&meta) != self.identity
            && meta.is_file()
        {
            self.file = File::open(&path).map_err(|e| io(&path, e))?;
            self.identity = identity(&meta);
            return Ok(self.restart(Restart::Replaced));
        }
        let now = self.file.metadata().map_err(|e| io(&path, e))?.len();
        if now < self.offset {
            let r = Restart::Truncated {
                read_bytes: self.offset,
                now_bytes: now,
            };
            return Ok(self.restart(r));
        }
        if !self.head.is_empty() {
            let mut head = vec![0u8; self.head.len()];
            self.file
                .seek(SeekFrom::Start(0))
                .map_err(|e| io(&path, e))?;
            match self.file.read_exact(&mut head) {
                // Cut between the length read above and now.
                Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => {
                    let r = Restart::Truncated {
                        read_bytes: self.offset,
                        now_bytes: self.file.metadata().map_or(0, |m| m.len()),
                    };
                    return Ok(self.restart(r));
                }
                Err(e) => return Err(io(&path, e)),
                Ok(()) if head != self.head => return Ok(self.restart(Restart::Rewritten)),
                Ok(()) => {}
            }
        }
        if now == self.offset {
            return Ok(Poll::Same);
        }
        self.file
            .seek(SeekFrom::Start(self.offset))
            .map_err(|e| io(&path, e))?;
        let want = ((now - self.offset) as usize).min(POLL_MAX_BYTES);
        let start = out.len();
        (&mut self.file)
            .take(want as u64)
            .read_to_end(out)
            .map_err(|e| io(&path, e))?;
        let got = out.len() - start;
        if self.head.len() < HEAD_BYTES {
            let more = (HEAD_BYTES - self.head.len()).min(got);
            self.head.extend_from_slice(&out[start..start + more]);
        }
        self.offset += got as u64;
        Ok(if got == 0 {
            Poll::Same
        } else {
            Poll::Grew(got)
        })
    }

    fn restart(&mut self, why: Restart) -> Poll {
        self.offset = 0;
        self.head.clear();
        Poll::Restarted(why)
    }
}

fn io(path: &Path, source: std::io::Error) -> LoadError {
    LoadError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The device and inode of a file (where the platform has them).
#[cfg(unix)]
#[allow(
    clippy::unnecessary_wraps,
    reason = "None on platforms without inodes (below)"
)]
fn identity(meta: &std::fs::Metadata) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    Some((meta.dev(), meta.ino()))
}

#[cfg(not(unix))]
fn identity(_meta: &std::fs::Metadata) -> Option<(u64, u64)> {
    None
}
