//! Why a file could not be read: every error names the file, and the line, column or byte
//! where that applies.

use std::path::{Path, PathBuf};

/// Why a file could not be read. Line numbers are 1-based and count every line of the file
/// (header and comments included); columns are 1-based.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be opened or read.
    #[error("{path}: {source}")]
    Io {
        /// The file being read.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The path names a directory.
    #[error("{path}: is a directory, not a file")]
    Directory {
        /// The directory.
        path: PathBuf,
    },
    /// The path names something that is neither a regular file nor a directory (a device,
    /// a FIFO, a socket).
    #[error("{path}: is a {kind}, not a file: only regular files are read")]
    NotAFile {
        /// The path.
        path: PathBuf,
        /// What it is instead ("character device", "named pipe (FIFO)", "socket", ...).
        kind: &'static str,
    },
    /// A line is longer than the line limit ([`TextOptions::line_limit`](super::TextOptions::line_limit)).
    #[error(
        "{path}: line {line} is longer than {}: is this a text file? (a longer line limit can be asked for)",
        size_text(*limit as u64)
    )]
    LineTooLong {
        /// The file being read.
        path: PathBuf,
        /// 1-based number of the offending line.
        line: u64,
        /// The limit in force, in bytes.
        limit: usize,
    },
    /// A settings file (unit file, session) larger than its limit: likely a recording
    /// opened by mistake.
    #[error(
        "{path}: {bytes} bytes, too large for a {what} (at most {}): is this a {what}?",
        size_text(*limit)
    )]
    SettingsTooLarge {
        /// The file being read.
        path: PathBuf,
        /// Its size in bytes.
        bytes: u64,
        /// The limit in bytes (`SETTINGS_FILE_MAX_BYTES`).
        limit: u64,
        /// What the file was opened as ("unit file", "session file").
        what: &'static str,
    },
    /// Decompressed text outgrew the memory share allowed for it.
    #[error(
        "{path}: the decompressed text passes {} and {} of memory are available: is this a compressed recording? (analyse it in parts)",
        size_text(*bytes),
        size_text(*available_bytes)
    )]
    DecodedTooLarge {
        /// The file being read.
        path: PathBuf,
        /// Decompressed bytes held when the load stopped.
        bytes: u64,
        /// Memory available, in bytes (the system's, capped by the environment limit).
        available_bytes: u64,
    },
    /// A ROS bag or MCAP file could not be read as IMU messages.
    #[error("{path}: {}{reason}", topic.as_ref().map_or(String::new(), |t| format!("topic {t}: ")))]
    Bag {
        /// The file being read.
        path: PathBuf,
        /// The topic concerned, when the error is about one.
        topic: Option<String>,
        /// What went wrong, for people.
        reason: String,
    },
    /// A line that cannot be read as text rows (e.g. not UTF-8).
    #[error("{path}: line {line}: {message}")]
    Syntax {
        /// The file being read.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// What is wrong with it.
        message: String,
    },
    /// A field that does not parse as a number.
    #[error("{path}: line {line}, column {column} ('{name}'): '{value}' is not a number")]
    NotANumber {
        /// The file being read.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// 1-based column number.
        column: usize,
        /// The column's name.
        name: String,
        /// The field's text.
        value: String,
    },
    /// A field that parses to NaN or an infinity.
    #[error("{path}: line {line}, column {column} ('{name}'): {value} is not a finite number")]
    NonFinite {
        /// The file being read.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// 1-based column number.
        column: usize,
        /// The column's name.
        name: String,
        /// The field's text.
        value: String,
    },
    /// A row with a different number of fields than the first row.
    #[error("{path}: line {line} has {found} fields, expected {expected}")]
    Ragged {
        /// The file being read.
        path: PathBuf,
        /// 1-based line number.
        line: u64,
        /// Fields on that line.
        found: usize,
        /// Fields on the first row.
        expected: usize,
    },
    /// The file holds no data: no lines but blank or comment ones, or no binary records.
    #[error("{path}: the file is empty")]
    Empty {
        /// The file being read.
        path: PathBuf,
    },
    /// The file has a header line but no data rows after it.
    #[error("{path}: the file has a header but no data rows")]
    NoRows {
        /// The file being read.
        path: PathBuf,
    },
    /// A column asked for (by name or 1-based number) is not in the file.
    #[error("{path}: no column '{wanted}' (the file has: {available})")]
    NoColumn {
        /// The file being read.
        path: PathBuf,
        /// The name or number asked for.
        wanted: String,
        /// The file's column names, comma-separated.
        available: String,
    },
    /// The time column is unusable: not increasing, or with gaps when gaps are not read on
    /// over.
    #[error("{path}: line {line}: {message}")]
    Time {
        /// The file being read.
        path: PathBuf,
        /// 1-based line number of the offending time.
        line: u64,
        /// What is wrong with the time there.
        message: String,
    },
    /// A binary recording that does not match its layout (e.g. a truncated record).
    #[error("{path}: {message}")]
    Binary {
        /// The file being read.
        path: PathBuf,
        /// What does not match, for people.
        message: String,
    },
    /// No sample interval: none given for the run, no time column, no fallback
    /// ([`sample_interval`](super::sample_interval)).
    #[error(
        "{path}: no sample interval: the file has no time column; give dt (--dt, the unit file's dt, or the window's import settings)"
    )]
    NoInterval {
        /// The file being read.
        path: PathBuf,
    },
    /// The chosen sample interval is not a finite number > 0.
    #[error("{path}: the sample interval {dt_s} s must be a number > 0")]
    BadInterval {
        /// The file being read.
        path: PathBuf,
        /// The interval that was chosen, in seconds.
        dt_s: f64,
    },
    /// The load was stopped through [`Progress::cancel`](super::Progress::cancel).
    #[error("{path}: the load was cancelled")]
    Cancelled {
        /// The file being read.
        path: PathBuf,
    },
    /// The samples asked for would not fit in the memory available for analysis.
    #[error(
        "{path}: {values} samples need about {} of memory to analyse, and {} are available: choose fewer channels, or analyse the recording in parts",
        size_text(*needed_bytes),
        size_text(*available_bytes)
    )]
    TooLarge {
        /// The file being read.
        path: PathBuf,
        /// Number of samples (rows times channels) to load.
        values: u64,
        /// Estimated memory needed to load and analyse them, in bytes.
        needed_bytes: u64,
        /// Memory available, in bytes (the system's, capped by the environment limit).
        available_bytes: u64,
    },
}

impl LoadError {
    /// The file the error is about (every load error names one).
    pub fn path(&self) -> &std::path::Path {
        match self {
            Self::Io { path, .. }
            | Self::Directory { path, .. }
            | Self::NotAFile { path, .. }
            | Self::LineTooLong { path, .. }
            | Self::SettingsTooLarge { path, .. }
            | Self::DecodedTooLarge { path, .. }
            | Self::Bag { path, .. }
            | Self::Syntax { path, .. }
            | Self::NotANumber { path, .. }
            | Self::NonFinite { path, .. }
            | Self::Ragged { path, .. }
            | Self::Empty { path, .. }
            | Self::NoRows { path, .. }
            | Self::NoColumn { path, .. }
            | Self::Time { path, .. }
            | Self::Binary { path, .. }
            | Self::NoInterval { path, .. }
            | Self::BadInterval { path, .. }
            | Self::Cancelled { path, .. }
            | Self::TooLarge { path, .. } => path,
        }
    }
}

/// A size in bytes as people read it: 20 kB, 310 MB, 5.2 GiB.
fn size_text(bytes: u64) -> String {
    let b = bytes as f64;
    if b >= (1u64 << 30) as f64 {
        format!("{:.1} GiB", b / (1u64 << 30) as f64)
    } else if b >= 1e6 {
        format!("{:.0} MB", b / 1e6)
    } else {
        format!("{:.0} kB", b / 1e3)
    }
}

/// The error for a column `wanted` that `header` (of the file at `path`) lacks.
pub(super) fn no_column<'a>(
    path: &'a Path,
    header: &'a [String],
) -> impl Fn(String) -> LoadError + 'a {
    move |wanted| LoadError::NoColumn {
        path: path.to_path_buf(),
        wanted,
        available: header.join(", "),
    }
}
