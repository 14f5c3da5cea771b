//! The loaders' shared types: what a file held, how text is read, progress, and the one
//! rule that decides a run's sample interval (the errors are `error.rs`'s).

use std::path::PathBuf;

use super::error::LoadError;
use std::sync::atomic::AtomicBool;

/// The field separator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Delimiter {
    /// `,` between fields (never detected together with a decimal comma).
    Comma,
    /// `;` between fields.
    Semicolon,
    /// A tab character between fields.
    Tab,
    /// One or more spaces or tabs.
    Whitespace,
}

/// How to read text; `None` means detect.
#[derive(Debug, Clone, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct TextOptions {
    /// The field separator; `None` detects it from the first lines (tab, then `;`, then `,`,
    /// else whitespace).
    pub delimiter: Option<Delimiter>,
    /// Whether `,` is the decimal mark (`1,5` = 1.5); `None` detects it (never with a `,`
    /// delimiter).
    pub decimal_comma: Option<bool>,
    /// Whether the first line is a header of column names; `None`: it is when one of its
    /// fields is not a number.
    pub header: Option<bool>,
    /// The time column (name or 1-based number); `None` takes a column named like a time
    /// (t, time, `time_s`, timestamp, sec, ...) if there is one.
    pub time_column: Option<String>,
    /// Read on over gaps in the time column instead of failing (each is listed in
    /// [`Table::gaps`]).
    pub ignore_gaps: bool,
    /// The temperature column (name or 1-based number); `None` takes a column named like
    /// one (temp, temperature, `T_degC`, ...) if there is one and it is not asked for as a
    /// channel.
    pub temperature_column: Option<String>,
    /// Longest line read (bytes); `None`: `MAX_LINE_BYTES`. A longer one is an error: a
    /// line without an end is never buffered whole.
    pub max_line_bytes: Option<usize>,
}

/// The longest text line read unless asked otherwise: 1 MiB (a row of a thousand channels
/// is about 25 kB).
pub const MAX_LINE_BYTES: usize = 1 << 20;

impl TextOptions {
    /// The line limit in force.
    pub fn line_limit(&self) -> usize {
        self.max_line_bytes.unwrap_or(MAX_LINE_BYTES)
    }
}

/// One channel of a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The column's header name; in a text file without a header `column N` (1-based), in a
    /// binary file `chN`, in a bag `gyro_x` .. `accel_z`.
    pub name: String,
    /// One value per data row, in file order, as read (no unit conversion).
    pub values: Vec<f64>,
}

/// What a file held.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file that was read.
    pub path: PathBuf,
    /// The channels read, in the order asked for (all non-time, non-temperature columns
    /// when none were named); the time and temperature columns are not among them.
    pub columns: Vec<Column>,
    /// Sample interval from a time column, when the file has one.
    pub dt_s: Option<f64>,
    /// Name of that time column.
    pub time_column: Option<String>,
    /// Largest deviation of a time step from `dt_s`, relative to `dt_s`.
    pub time_jitter: Option<f64>,
    /// What was noticed and worked around while reading (a bag's repeated stamps, the
    /// messages dropped in its gaps), for the user to see.
    pub notes: Vec<String>,
    /// The bag topic read.
    pub topic: Option<String>,
    /// Gaps in the time column, read on over (`ignore_gaps`), in row order.
    pub gaps: Vec<Gap>,
    /// The temperature column, when the file has one.
    pub temperature: Option<Column>,
}

/// A gap in a time column: before data row `row` (0-based), `missing` samples are absent
/// (the step over the interval, less one, rounded).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Gap {
    /// 0-based index of the first data row after the gap.
    pub row: usize,
    /// Samples absent before that row: round(step / dt) - 1.
    pub missing: usize,
}

/// The gaps of `times` (one per row) at interval `dt_s`: steps over 1.5 intervals.
pub fn gaps_of(times: &[f64], dt_s: f64) -> Vec<Gap> {
    times
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[1] - w[0] > 1.5 * dt_s)
        .map(|(i, w)| Gap {
            row: i + 1,
            missing: (((w[1] - w[0]) / dt_s).round() as usize).saturating_sub(1),
        })
        .collect()
}

/// Progress of a load: called with (bytes read, total bytes of the file), and a flag that
/// stops the load when set.
pub struct Progress<'a> {
    /// Called with (bytes read so far, total bytes of the file).
    pub report: &'a (dyn Fn(u64, u64) + Sync),
    /// Set from another thread to stop the load; the loader then returns
    /// [`LoadError::Cancelled`].
    pub cancel: &'a AtomicBool,
}

/// Indices of the wanted columns (names first, then 1-based numbers), or the first one
/// that is not there.
pub(super) fn select(header: &[String], wanted: &[String]) -> Result<Vec<usize>, String> {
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

/// Where a run's sample interval came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DtSource {
    /// Given for the run: the CLI's `--dt`, the unit file's `dt`, a value typed in the window.
    Given,
    /// The file's time column.
    TimeColumn,
    /// The fallback for files without a time column (the window's setting).
    Fallback,
}

/// The one rule for a run's sample interval (docs/formats.md, "The sample interval"): a value given
/// for the run wins; else the file's own time column; else `fallback`; else an error naming
/// the file. Every path (CLI, unit file, window) decides `dt` here, file by file.
pub fn sample_interval(
    given: Option<f64>,
    table: &Table,
    fallback: Option<f64>,
) -> Result<(f64, DtSource), LoadError> {
    let (dt_s, source) = match (given, table.dt_s, fallback) {
        (Some(dt), _, _) => (dt, DtSource::Given),
        (None, Some(dt), _) => (dt, DtSource::TimeColumn),
        (None, None, Some(dt)) => (dt, DtSource::Fallback),
        (None, None, None) => {
            return Err(LoadError::NoInterval {
                path: table.path.clone(),
            });
        }
    };
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(LoadError::BadInterval {
            path: table.path.clone(),
            dt_s,
        });
    }
    Ok((dt_s, source))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(dt_s: Option<f64>) -> Table {
        Table {
            path: "run.csv".into(),
            columns: Vec::new(),
            dt_s,
            time_column: None,
            time_jitter: None,
            notes: Vec::new(),
            topic: None,
            gaps: Vec::new(),
            temperature: None,
        }
    }

    #[test]
    fn given_beats_time_column_beats_fallback() {
        let t = table(Some(0.01));
        assert_eq!(
            sample_interval(Some(0.004), &t, Some(1.0)).unwrap(),
            (0.004, DtSource::Given)
        );
        assert_eq!(
            sample_interval(None, &t, Some(1.0)).unwrap(),
            (0.01, DtSource::TimeColumn)
        );
        assert_eq!(
            sample_interval(None, &table(None), Some(0.5)).unwrap(),
            (0.5, DtSource::Fallback)
        );
        let e = sample_interval(None, &table(None), None).unwrap_err();
        assert!(
            e.to_string().starts_with("run.csv: no sample interval"),
            "{e}"
        );
        let e = sample_interval(Some(-1.0), &t, None).unwrap_err();
        assert!(e.to_string().contains("-1 s must be a number > 0"), "{e}");
    }
}
