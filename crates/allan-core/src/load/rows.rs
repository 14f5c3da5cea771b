//! One row of delimited text: its fields, their numbers, where they go.

use std::io::BufRead;
use std::path::Path;

use super::error::LoadError;
use super::stream::io_error;
use super::types::Delimiter;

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

    /// Rows held.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(self.times.len(), |c| c.len())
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
    /// Longest line read (bytes).
    pub line_limit: usize,
}

/// One parsed row: a value per channel and the time (if the file has a time column).
pub(super) struct RowValues {
    pub values: Vec<f64>,
    pub time: f64,
}

impl RowValues {
    pub fn new(channels: usize) -> Self {
        Self {
            values: vec![0.0; channels],
            time: 0.0,
        }
    }
}

impl RowParser<'_> {
    /// Reads the row `text` (line `line`) into `sink`.
    pub fn row(&self, line: u64, text: &str, sink: &mut Sink) -> Result<(), LoadError> {
        let mut row = RowValues::new(sink.columns.len());
        self.values(line, text, &mut row)?;
        for (c, v) in sink.columns.iter_mut().zip(&row.values) {
            c.push(*v);
        }
        if self.time_index.is_some() {
            sink.times.push(row.time);
            sink.time_lines.push(line);
        }
        Ok(())
    }

    /// Parses the row `text` (line `line`) into `row`.
    pub fn values(&self, line: u64, text: &str, row: &mut RowValues) -> Result<(), LoadError> {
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
                    field.to_owned(),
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
                Some(k) => row.values[k] = v,
                None => row.time = v,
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
}

/// What [`read_line`] found.
pub(super) enum Line {
    /// This many bytes (with the newline, if any); 0 at the end.
    Read(usize),
    /// More than the limit without a newline (the bytes read so far are in the buffer).
    TooLong,
}

/// Appends the next line of `reader` (through its newline) to `buf`, reading at most
/// `limit` bytes of it: memory stays bounded on a stream without line ends.
pub(super) fn read_line(
    reader: &mut dyn BufRead,
    buf: &mut Vec<u8>,
    limit: usize,
) -> std::io::Result<Line> {
    let mut read = 0;
    loop {
        let avail = match reader.fill_buf() {
            Ok(a) => a,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if avail.is_empty() {
            return Ok(Line::Read(read));
        }
        let (take, done) = match avail.iter().position(|&b| b == b'\n') {
            Some(i) => (i + 1, true),
            None => (avail.len(), false),
        };
        if read + take > limit + 1 {
            return Ok(Line::TooLong);
        }
        buf.extend_from_slice(&avail[..take]);
        reader.consume(take);
        read += take;
        if done {
            return Ok(Line::Read(read));
        }
    }
}

/// The next meaningful line (not blank, not a comment) with its number, from `reader`
/// through the buffer `buf`; a line longer than `limit` bytes is an error.
pub(super) fn next_line<'b>(
    reader: &mut dyn BufRead,
    buf: &'b mut Vec<u8>,
    line_no: &mut u64,
    path: &Path,
    limit: usize,
) -> Result<Option<(u64, &'b str)>, LoadError> {
    let (start, end) = loop {
        buf.clear();
        let n = match read_line(reader, buf, limit).map_err(|e| io_error(path, e))? {
            Line::Read(n) => n,
            Line::TooLong => {
                return Err(LoadError::LineTooLong {
                    path: path.to_path_buf(),
                    line: *line_no + 1,
                    limit,
                });
            }
        };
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
