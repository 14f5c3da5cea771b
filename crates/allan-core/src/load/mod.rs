//! Reading channels from bench files: delimited text (plain or gzip-compressed) and raw
//! interleaved binary. Every reader streams, reports progress (bytes read of the total)
//! and can be cancelled; bad input gives a [`LoadError`] naming the file, the line and the
//! column, never a panic and never a partial table.

mod binary;
mod fast;
mod parallel;
mod rows;
mod stream;
mod text;
mod time;

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

pub use binary::{BinaryFormat, SampleType};
pub use text::{Delimiter, TextOptions};

/// One channel of a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub values: Vec<f64>,
}

/// What a file held.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub path: PathBuf,
    pub columns: Vec<Column>,
    /// Sample interval from a time column, when the file has one.
    pub dt_s: Option<f64>,
    /// Name of that time column.
    pub time_column: Option<String>,
    /// Largest deviation of a time step from `dt_s`, relative to `dt_s`.
    pub time_jitter: Option<f64>,
}

/// Progress of a load: called with (bytes read, total bytes of the file), and a flag that
/// stops the load when set.
pub struct Progress<'a> {
    pub report: &'a (dyn Fn(u64, u64) + Sync),
    pub cancel: &'a AtomicBool,
}

/// Why a file could not be read. Line numbers are 1-based and count every line of the file
/// (header and comments included); columns are 1-based.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: is a directory, not a file")]
    Directory { path: PathBuf },
    #[error("{path}: line {line}: {message}")]
    Syntax {
        path: PathBuf,
        line: u64,
        message: String,
    },
    #[error("{path}: line {line}, column {column} ('{name}'): '{value}' is not a number")]
    NotANumber {
        path: PathBuf,
        line: u64,
        column: usize,
        name: String,
        value: String,
    },
    #[error("{path}: line {line}, column {column} ('{name}'): {value} is not a finite number")]
    NonFinite {
        path: PathBuf,
        line: u64,
        column: usize,
        name: String,
        value: String,
    },
    #[error("{path}: line {line} has {found} fields, expected {expected}")]
    Ragged {
        path: PathBuf,
        line: u64,
        found: usize,
        expected: usize,
    },
    #[error("{path}: the file is empty")]
    Empty { path: PathBuf },
    #[error("{path}: the file has a header but no data rows")]
    NoRows { path: PathBuf },
    #[error("{path}: no column '{wanted}' (the file has: {available})")]
    NoColumn {
        path: PathBuf,
        wanted: String,
        available: String,
    },
    #[error("{path}: line {line}: {message}")]
    Time {
        path: PathBuf,
        line: u64,
        message: String,
    },
    #[error("{path}: {message}")]
    Binary { path: PathBuf, message: String },
    #[error("{path}: the load was cancelled")]
    Cancelled { path: PathBuf },
}

/// How to read a file.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Format {
    /// Delimited text, gzip-compressed when the name ends in `.gz`.
    #[default]
    Text,
    Binary(BinaryFormat),
}

/// Reads the channels `columns` (names or 1-based numbers; empty: all) of `path`.
pub fn load(
    path: &Path,
    format: &Format,
    text: &TextOptions,
    columns: &[String],
    progress: Option<&Progress>,
) -> Result<Table, LoadError> {
    let meta = std::fs::metadata(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    if meta.is_dir() {
        return Err(LoadError::Directory {
            path: path.to_path_buf(),
        });
    }
    match format {
        Format::Text => text::read(path, text, columns, progress),
        Format::Binary(f) => binary::read(path, f, columns, progress),
    }
}

/// Indices of the wanted columns (names first, then 1-based numbers), or the first one
/// that is not there.
fn select(header: &[String], wanted: &[String]) -> Result<Vec<usize>, String> {
    if wanted.is_empty() {
        return Ok((0..header.len()).collect());
    }
    wanted
        .iter()
        .map(|w| {
            header
                .iter()
                .position(|h| h == w)
                .or_else(|| {
                    w.parse::<usize>()
                        .ok()
                        .filter(|&i| (1..=header.len()).contains(&i))
                        .map(|i| i - 1)
                })
                .ok_or_else(|| w.clone())
        })
        .collect()
}

fn no_column<'a>(path: &'a Path, header: &'a [String]) -> impl Fn(String) -> LoadError + 'a {
    move |wanted| LoadError::NoColumn {
        path: path.to_path_buf(),
        wanted,
        available: header.join(", "),
    }
}
