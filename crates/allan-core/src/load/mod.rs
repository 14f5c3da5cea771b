//! Reading channels from bench files: delimited text (plain or gzip-compressed) and raw
//! interleaved binary. Every reader streams, reports progress (bytes read of the total)
//! and can be cancelled; bad input gives a [`LoadError`] naming the file, the line and the
//! column, never a panic and never a partial table.

#[cfg(feature = "bags")]
pub mod bag;
mod binary;
mod error;
mod fast;
mod growing;
pub mod memory;
mod parallel;
mod preview;
mod rows;
mod stream;
mod text;
mod time;
mod types;

use std::path::Path;

pub use binary::{BinaryFormat, SampleType};
pub use error::LoadError;
pub use growing::GrowingRows;
pub use preview::{
    ColumnSurvey, GROWING_HEAD_BYTES, PREVIEW_ROWS, Preview, preview, preview_growing,
};
pub use time::{TimeSurvey, survey_times};
pub use types::{
    Column, Delimiter, DtSource, Gap, Progress, Table, TextOptions, gaps_of, sample_interval,
};

/// How to read a file.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Format {
    /// Delimited text, gzip-compressed when the name ends in `.gz`.
    #[default]
    Text,
    /// Raw interleaved binary samples of the layout given.
    Binary(BinaryFormat),
    /// A ROS bag: the `sensor_msgs/Imu` topic named, or the bag's only one.
    #[cfg(feature = "bags")]
    Bag {
        /// The `sensor_msgs/Imu` topic to read; `None`: the bag's only IMU topic.
        topic: Option<String>,
    },
}

/// The metadata of `path` when it is a regular file or a directory (a ROS 2 bag may be
/// one). Devices, FIFOs and sockets are refused before they are opened: `/dev/zero` never
/// ends, a FIFO's open waits for a writer.
pub(crate) fn check_kind(path: &Path) -> Result<std::fs::Metadata, LoadError> {
    let meta = std::fs::metadata(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let t = meta.file_type();
    if t.is_file() || t.is_dir() {
        return Ok(meta);
    }
    #[cfg(unix)]
    let kind = {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            "character device"
        } else if t.is_block_device() {
            "block device"
        } else if t.is_fifo() {
            "named pipe (FIFO)"
        } else if t.is_socket() {
            "socket"
        } else {
            "special file"
        }
    };
    #[cfg(not(unix))]
    let kind = "special file";
    Err(LoadError::NotAFile {
        path: path.to_path_buf(),
        kind,
    })
}

/// The most a settings file (a unit file, a session) may hold; such files are a few kB.
pub const SETTINGS_FILE_MAX_BYTES: u64 = 16_000_000;

/// The text of the settings file (`what`: "unit file", "session file") at `path`, read
/// whole: a regular file of at most [`SETTINGS_FILE_MAX_BYTES`]. A device, a FIFO or a
/// large file (a recording opened as settings) is refused before it is read.
pub fn read_settings_text(path: &Path, what: &'static str) -> Result<String, LoadError> {
    use std::io::Read;
    let too_large = |bytes| LoadError::SettingsTooLarge {
        path: path.to_path_buf(),
        bytes,
        limit: SETTINGS_FILE_MAX_BYTES,
        what,
    };
    let meta = check_kind(path)?;
    if meta.is_dir() {
        return Err(LoadError::Directory {
            path: path.to_path_buf(),
        });
    }
    if meta.len() > SETTINGS_FILE_MAX_BYTES {
        return Err(too_large(meta.len()));
    }
    let io = |source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut text = String::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(SETTINGS_FILE_MAX_BYTES + 1)
        .read_to_string(&mut text)
        .map_err(io)?;
    // A file that grew while it was read.
    if text.len() as u64 > SETTINGS_FILE_MAX_BYTES {
        return Err(too_large(text.len() as u64));
    }
    Ok(text)
}

/// [`load`] of the whole lines of a text file a logger is still writing: a half-written
/// last line is left out, not an error (the file is read into memory, not mapped).
pub fn load_whole_lines(
    path: &Path,
    text: &TextOptions,
    columns: &[String],
) -> Result<Table, LoadError> {
    check_kind(path)?;
    text::read_whole_lines(path, text, columns)
}

/// Reads the channels `columns` (names or 1-based numbers; empty: all) of `path`.
pub fn load(
    path: &Path,
    format: &Format,
    text: &TextOptions,
    columns: &[String],
    progress: Option<&Progress<'_>>,
) -> Result<Table, LoadError> {
    let meta = check_kind(path)?;
    let directory = || LoadError::Directory {
        path: path.to_path_buf(),
    };
    match format {
        // A ROS 2 bag may be a folder.
        #[cfg(feature = "bags")]
        Format::Bag { topic } => bag::read(path, topic.as_deref(), columns, text.ignore_gaps),
        _ if meta.is_dir() => Err(directory()),
        Format::Text => text::read(path, text, columns, progress),
        Format::Binary(f) => binary::read(path, f, columns, progress),
    }
}
