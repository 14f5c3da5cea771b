//! One row of delimited text: its fields, their numbers, where they go; and the parallel
//! parse of a large file's rows.

use std::io::BufRead;
use std::path::Path;
use std::sync::atomic::Ordering;

use super::stream::io_error;
use super::text::Delimiter;
use super::{LoadError, Progress};

/// The fields of a line, trimmed and unquoted.
pub(super) fn split(line: &str, d: Delimiter) -> Fields<'_> {
    match d {
        Delimiter::Comma => Fields::Char(line.split(',')),
        Delimiter::Semicolon => Fields::Char(line.split(';')),
        Delimiter::Tab => Fields::Char(line.split('\t')),
        Delimiter::Whitespace => Fields::Space(line.split_whitespace()),
    }
}

pub(super) enum Fields<'a> {
    Char(std::str::Split<'a, char>),
    Space(std::str::SplitWhitespace<'a>),
}

impl<'a> Iterator for Fields<'a> {
    type Item = &'a str;
    fn next(&mut self) -> Option<&'a str> {
        let f = match self {
            Fields::Char(it) => it.next()?.trim(),
            Fields::Space(it) => it.next()?,
        };
        Some(
            f.strip_prefix('"')
                .and_then(|g| g.strip_suffix('"'))
                .unwrap_or(f),
        )
    }
}

/// A plain integer of up to 15 digits (exact in f64), parsed without the general float
/// parser: bench files are mostly integer codes.
fn parse_int(field: &str) -> Option<f64> {
    let b = field.as_bytes();
    let (neg, digits) = match b.first() {
        Some(b'-') => (true, &b[1..]),
        Some(b'+') => (false, &b[1..]),
        _ => (false, b),
    };
    if digits.is_empty() || digits.len() > 15 {
        return None;
    }
    let mut v: i64 = 0;
    for &c in digits {
        if !c.is_ascii_digit() {
            return None;
        }
        v = v * 10 + (c - b'0') as i64;
    }
    Some(if neg { -v } else { v } as f64)
}

pub(super) fn parse_number(field: &str, decimal_comma: bool) -> Option<f64> {
    if let Some(v) = parse_int(field) {
        return Some(v);
    }
    if decimal_comma && field.contains(',') {
        field.replace(',', ".").parse().ok()
    } else {
        field.parse().ok()
    }
}

/// The values read so far: one vector per chosen channel, and the time column with the
/// line of each time.
pub(super) struct Sink {
    pub columns: Vec<Vec<f64>>,
    pub times: Vec<f64>,
    pub time_lines: Vec<u64>,
}

impl Sink {
    pub fn new(channels: usize) -> Self {
        Self {
            columns: vec![Vec::new(); channels],
            times: Vec::new(),
            time_lines: Vec::new(),
        }
    }

    fn append(&mut self, mut other: Sink) {
        for (a, b) in self.columns.iter_mut().zip(other.columns.iter_mut()) {
            a.append(b);
        }
        self.times.append(&mut other.times);
        self.time_lines.append(&mut other.time_lines);
    }
}

/// How the rows of one file are read.
pub(super) struct RowParser<'a> {
    pub delimiter: Delimiter,
    pub decimal_comma: bool,
    pub width: usize,
    /// For each field: the channel it goes to (`None`: the time, or unused).
    pub slot: Vec<Option<usize>>,
    pub time_index: Option<usize>,
    pub header: &'a [String],
    pub path: &'a Path,
}

/// Lines between two looks at the cancel flag in a parallel parse.
const CANCEL_EVERY: u64 = 1 << 16;

impl RowParser<'_> {
    /// Reads the row `text` (line `line`) into `sink`.
    pub fn row(&self, line: u64, text: &str, sink: &mut Sink) -> Result<(), LoadError> {
        let mut count = 0;
        for (i, field) in split(text, self.delimiter).enumerate() {
            count += 1;
            let time = Some(i) == self.time_index;
            let Some(target) = self.slot.get(i).copied().filter(|t| t.is_some() || time) else {
                continue;
            };
            let bad = |finite: bool| {
                let (path, column, name, value) = (
                    self.path.to_path_buf(),
                    i + 1,
                    self.header[i].clone(),
                    field.to_string(),
                );
                if finite {
                    LoadError::NonFinite {
                        path,
                        line,
                        column,
                        name,
                        value,
                    }
                } else {
                    LoadError::NotANumber {
                        path,
                        line,
                        column,
                        name,
                        value,
                    }
                }
            };
            let v = parse_number(field, self.decimal_comma).ok_or_else(|| bad(false))?;
            if !v.is_finite() {
                return Err(bad(true));
            }
            match target {
                Some(k) => sink.columns[k].push(v),
                None => {
                    sink.times.push(v);
                    sink.time_lines.push(line);
                }
            }
        }
        if count != self.width {
            // The table is discarded: nothing partial leaves the loader.
            return Err(LoadError::Ragged {
                path: self.path.to_path_buf(),
                line,
                found: count,
                expected: self.width,
            });
        }
        Ok(())
    }

    /// The rows of `bytes` (whole lines, the first being line `first_line`) into `sink`.
    fn chunk(
        &self,
        bytes: &[u8],
        first_line: u64,
        sink: &mut Sink,
        progress: Option<&Progress>,
    ) -> Result<(), LoadError> {
        // Valid UTF-8 as a whole (the usual case): lines found by the fast `str` search.
        // Otherwise line by line, so that the error names the first bad line.
        let whole = std::str::from_utf8(bytes).ok();
        let mut lines_str = whole.map(|t| t.split('\n'));
        let mut lines_raw = bytes.split(|&b| b == b'\n');
        for k in 0u64.. {
            let line = first_line + k;
            if let Some(p) = progress
                && k.is_multiple_of(CANCEL_EVERY)
                && p.cancel.load(Ordering::Relaxed)
            {
                return Err(LoadError::Cancelled {
                    path: self.path.to_path_buf(),
                });
            }
            let text = match lines_str.as_mut() {
                Some(it) => match it.next() {
                    Some(t) => t.trim(),
                    None => break,
                },
                None => match lines_raw.next() {
                    // Comments are skipped before their bytes are checked, as in a stream.
                    Some(raw) if raw.trim_ascii().first().is_none_or(|&b| b == b'#') => continue,
                    Some(raw) => {
                        std::str::from_utf8(raw.trim_ascii()).map_err(|_| LoadError::Syntax {
                            path: self.path.to_path_buf(),
                            line,
                            message:
                                "not text (invalid UTF-8): a binary file needs the binary format"
                                    .into(),
                        })?
                    }
                    None => break,
                },
            };
            if text.is_empty() || text.starts_with('#') {
                continue;
            }
            self.row(line, text, sink)?;
        }
        Ok(())
    }

    /// The rows of `rest` (starting at line `first_line`), split at line ends into chunks
    /// parsed on rayon's pool, appended to `sink` in order. The first error by line wins.
    pub fn parse_parallel(
        &self,
        rest: Vec<u8>,
        first_line: u64,
        sink: &mut Sink,
        progress: Option<&Progress>,
    ) -> Result<(), LoadError> {
        let parts = 4 * crate::par_threads();
        let mut bounds = vec![0usize];
        for p in 1..parts {
            let target = (rest.len() * p / parts).max(*bounds.last().unwrap());
            let cut = rest[target..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(rest.len(), |i| target + i + 1);
            bounds.push(cut);
        }
        bounds.push(rest.len());
        bounds.dedup();
        let ranges: Vec<(usize, usize)> = bounds.windows(2).map(|w| (w[0], w[1])).collect();
        let newlines: Vec<u64> = crate::par_map(&ranges, |&(a, b)| {
            rest[a..b].iter().filter(|&&c| c == b'\n').count() as u64
        });
        let mut starts = Vec::with_capacity(ranges.len());
        let mut line = first_line;
        for n in &newlines {
            starts.push(line);
            line += n;
        }
        let jobs: Vec<((usize, usize), u64)> = ranges.into_iter().zip(starts).collect();
        let channels = sink.columns.len();
        let total = rest.len() as u64;
        let done = std::sync::atomic::AtomicU64::new(0);
        let results: Vec<Result<Sink, LoadError>> = crate::par_map(&jobs, |&((a, b), start)| {
            let mut part = Sink::new(channels);
            // A chunk ends with its newline; drop it so the last split is not an extra line.
            let bytes = rest[a..b].strip_suffix(b"\n").unwrap_or(&rest[a..b]);
            let r = self.chunk(bytes, start, &mut part, progress).map(|()| part);
            if let Some(p) = progress {
                (p.report)(
                    done.fetch_add((b - a) as u64, Ordering::Relaxed) + (b - a) as u64,
                    total,
                );
            }
            r
        });
        drop(rest);
        for r in results {
            sink.append(r?);
        }
        Ok(())
    }
}

/// The next meaningful line (not blank, not a comment) with its number, from `reader`
/// through the buffer `buf`.
pub(super) fn next_line<'b>(
    reader: &mut dyn BufRead,
    buf: &'b mut Vec<u8>,
    line_no: &mut u64,
    path: &Path,
) -> Result<Option<(u64, &'b str)>, LoadError> {
    let (start, end) = loop {
        buf.clear();
        let n = reader
            .read_until(b'\n', buf)
            .map_err(|e| io_error(path, e))?;
        if n == 0 {
            return Ok(None);
        }
        *line_no += 1;
        let mut start = if *line_no == 1 && buf.starts_with(b"\xEF\xBB\xBF") {
            3
        } else {
            0
        };
        let mut end = buf.len();
        while start < end && buf[start].is_ascii_whitespace() {
            start += 1;
        }
        while end > start && buf[end - 1].is_ascii_whitespace() {
            end -= 1;
        }
        if start < end && buf[start] != b'#' {
            break (start, end);
        }
    };
    let text = std::str::from_utf8(&buf[start..end]).map_err(|_| LoadError::Syntax {
        path: path.to_path_buf(),
        line: *line_no,
        message: "not text (invalid UTF-8): a binary file needs the binary format".into(),
    })?;
    Ok(Some((*line_no, text)))
}
