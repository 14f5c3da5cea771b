//! A look at a text file before it is analysed (the window's import dialog): the layout as
//! detected, its first rows as parsed, the row count, the time column's interval, jitter,
//! gaps and backward steps with their lines, and each column's mean and spread (for
//! guessing what a column is).

use std::path::{Path, PathBuf};

use super::error::LoadError;
use super::rows::split;
use super::text::{Rows, first_lines, read_head_rows, read_rows, sniff};
pub use super::time::TimeSurvey;
use super::time::survey_times;
use super::types::{Delimiter, TextOptions};

/// Rows of the preview.
pub const PREVIEW_ROWS: usize = 8;

/// One channel column.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnSurvey {
    /// The column's name (header name, or `column N`).
    pub name: String,
    /// Mean of the column's values, in the file's unit.
    pub mean: f64,
    /// Population standard deviation (divided by n) of the values, in the file's unit.
    pub std: f64,
    /// Every value is a whole number (code increments, most likely).
    pub integers: bool,
}

/// The preview of a text file.
#[derive(Debug, Clone, PartialEq)]
pub struct Preview {
    /// The file looked at.
    pub path: PathBuf,
    /// The field separator, as given or detected.
    pub delimiter: Delimiter,
    /// Whether `,` is read as the decimal mark, as given or detected.
    pub decimal_comma: bool,
    /// Whether the first line is a header, as given or detected.
    pub header: bool,
    /// Every column of the file, the time column included.
    pub names: Vec<String>,
    /// The time column's name, when the file has one (asked for, or named like a time).
    pub time_column: Option<String>,
    /// The temperature column (named like one, or asked for), left out of `columns`.
    pub temperature_column: Option<String>,
    /// The first data rows, field by field as split.
    pub first_rows: Vec<Vec<String>>,
    /// Data rows in the file.
    pub rows: usize,
    /// The time column's interval, jitter, gaps and backward steps; `None` without a time
    /// column (or with too few times to survey).
    pub time: Option<TimeSurvey>,
    /// The channel columns (all but the time column).
    pub columns: Vec<ColumnSurvey>,
}

/// Looks at the text file `path` as `opts` would read it (gaps and backward steps are
/// listed, not refused).
pub fn preview(path: &Path, opts: &TextOptions) -> Result<Preview, LoadError> {
    preview_of(path, opts, None)
}

/// Bytes of a file still being written that [`preview_growing`] looks at.
pub const GROWING_HEAD_BYTES: u64 = 4 << 20;

/// [`preview`] of a file a logger is still writing: its whole lines among the first
/// [`GROWING_HEAD_BYTES`] (a half-written last line is left out, not an error).
pub fn preview_growing(path: &Path, opts: &TextOptions) -> Result<Preview, LoadError> {
    preview_of(path, opts, Some(GROWING_HEAD_BYTES))
}

fn preview_of(path: &Path, opts: &TextOptions, head: Option<u64>) -> Result<Preview, LoadError> {
    if super::check_kind(path)?.is_dir() {
        return Err(LoadError::Directory {
            path: path.to_path_buf(),
        });
    }
    let first = first_lines(path, 50)?;
    if first.is_empty() {
        return Err(LoadError::Empty {
            path: path.to_path_buf(),
        });
    }
    let (delimiter, decimal_comma, header) = sniff(&first, opts);
    let first_rows = first
        .iter()
        .skip(usize::from(header))
        .take(PREVIEW_ROWS)
        .map(|(_, l)| split(l, delimiter).map(str::to_owned).collect())
        .collect();
    let Rows {
        table,
        times,
        time_lines,
        header: names,
    } = match head {
        Some(bytes) => read_head_rows(path, opts, bytes)?,
        None => read_rows(path, opts, &[], None)?,
    };
    let rows = table
        .columns
        .first()
        .map_or(times.len(), |c| c.values.len());
    let columns = table
        .columns
        .iter()
        .map(|c| {
            let n = c.values.len().max(1) as f64;
            let mean = c.values.iter().sum::<f64>() / n;
            let var = c.values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
            ColumnSurvey {
                name: c.name.clone(),
                mean,
                std: var.sqrt(),
                integers: c.values.iter().all(|v| v.fract() == 0.0),
            }
        })
        .collect();
    Ok(Preview {
        path: path.to_path_buf(),
        delimiter,
        decimal_comma,
        header,
        names,
        time: table
            .time_column
            .as_ref()
            .and_then(|_| survey_times(&times, &time_lines)),
        time_column: table.time_column,
        temperature_column: table.temperature.map(|c| c.name),
        first_rows,
        rows,
        columns,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_previewed_as_read() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("imu.csv");
        let mut text = String::from("time;gx;az\n");
        for i in 0..20 {
            text.push_str(&format!("{},{:02};0,5;-1,0{}\n", i / 100, i % 100, i % 2));
        }
        std::fs::write(&p, text).unwrap();
        let v = preview(&p, &TextOptions::default()).unwrap();
        assert_eq!(
            (v.delimiter, v.decimal_comma, v.header),
            (Delimiter::Semicolon, true, true)
        );
        assert_eq!(v.names, ["time", "gx", "az"]);
        assert_eq!(v.time_column.as_deref(), Some("time"));
        assert_eq!(v.rows, 20);
        assert_eq!(v.first_rows[1], ["0,01", "0,5", "-1,01"]);
        let t = v.time.unwrap();
        assert!((t.dt_s - 0.01).abs() < 1e-12 && t.gaps.is_empty() && t.backwards.is_empty());
        assert_eq!(v.columns[0].name, "gx");
        assert!((v.columns[0].mean - 0.5).abs() < 1e-12 && v.columns[0].std == 0.0);
        assert!((v.columns[1].mean + 1.005).abs() < 1e-12 && !v.columns[1].integers);
    }
}
