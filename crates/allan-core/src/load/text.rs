//! Delimited text as bench software writes it: `,` `;` tab or runs of spaces between
//! fields (detected), decimal commas (detected), a header row or none, `#` comment lines,
//! a UTF-8 byte-order mark, CRLF line ends, and gzip compression (`.gz`).

use std::io::BufRead;
use std::path::Path;

use super::stream::{io_error, open};
use super::time::{TIME_NAMES, check};
use super::{Column, LoadError, Progress, Table, no_column, select};

/// The field separator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Delimiter {
    Comma,
    Semicolon,
    Tab,
    /// One or more spaces or tabs.
    Whitespace,
}

/// How to read text; `None` means detect.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TextOptions {
    pub delimiter: Option<Delimiter>,
    pub decimal_comma: Option<bool>,
    pub header: Option<bool>,
    /// The time column (name or 1-based number); `None` takes a column named like a time
    /// (t, time, time_s, timestamp, sec, ...) if there is one.
    pub time_column: Option<String>,
    /// Read on over gaps in the time column instead of failing.
    pub ignore_gaps: bool,
}

/// Lines looked at to detect the layout.
const SNIFF_LINES: usize = 50;

/// The fields of a line, trimmed and unquoted.
fn split(line: &str, d: Delimiter) -> Fields<'_> {
    match d {
        Delimiter::Comma => Fields::Char(line.split(',')),
        Delimiter::Semicolon => Fields::Char(line.split(';')),
        Delimiter::Tab => Fields::Char(line.split('\t')),
        Delimiter::Whitespace => Fields::Space(line.split_whitespace()),
    }
}

enum Fields<'a> {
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

fn parse_number(field: &str, decimal_comma: bool) -> Option<f64> {
    if let Some(v) = parse_int(field) {
        return Some(v);
    }
    if decimal_comma && field.contains(',') {
        field.replace(',', ".").parse().ok()
    } else {
        field.parse().ok()
    }
}

/// Delimiter, decimal comma and header from the first lines (with their numbers).
fn sniff(lines: &[(u64, String)], opts: &TextOptions) -> (Delimiter, bool, bool) {
    let delimiter = opts.delimiter.unwrap_or_else(|| {
        let data: Vec<&str> = lines.iter().map(|(_, l)| l.as_str()).collect();
        // A separator that the first line has, as often as most lines have it (a ragged
        // line is then reported, not taken for another layout).
        let consistent = |c: char| {
            let counts: Vec<usize> = data.iter().map(|l| l.matches(c).count()).collect();
            let first = counts.first().copied().unwrap_or(0);
            first > 0 && 2 * counts.iter().filter(|&&m| m == first).count() > counts.len()
        };
        if consistent('\t') {
            Delimiter::Tab
        } else if consistent(';') {
            Delimiter::Semicolon
        } else if consistent(',')
            && !data
                .iter()
                .any(|l| l.split(',').any(|f| f.trim().contains(char::is_whitespace)))
        {
            // (fields with spaces inside mean spaces separate and commas are decimal)
            Delimiter::Comma
        } else {
            Delimiter::Whitespace
        }
    });
    let decimal_comma = opts.decimal_comma.unwrap_or_else(|| {
        delimiter != Delimiter::Comma
            && lines.iter().any(|(_, l)| {
                split(l, delimiter).any(|f| f.contains(',') && parse_number(f, true).is_some())
            })
    });
    let header = opts.header.unwrap_or_else(|| {
        lines.first().is_some_and(|(_, l)| {
            split(l, delimiter).any(|f| parse_number(f, decimal_comma).is_none())
        })
    });
    (delimiter, decimal_comma, header)
}

pub(super) fn read(
    path: &Path,
    opts: &TextOptions,
    columns: &[String],
    progress: Option<&Progress>,
) -> Result<Table, LoadError> {
    let pb = || path.to_path_buf();
    let mut reader = open(path, progress)?;
    let mut buf = Vec::new();
    let mut line_no = 0u64;
    let mut first: Vec<(u64, String)> = Vec::new();
    while first.len() < SNIFF_LINES {
        match next_line(&mut *reader, &mut buf, &mut line_no, path)? {
            Some((n, l)) => first.push((n, l.to_string())),
            None => break,
        }
    }
    if first.is_empty() {
        return Err(LoadError::Empty { path: pb() });
    }
    let (delimiter, decimal_comma, has_header) = sniff(&first, opts);
    let width = split(&first[0].1, delimiter).count();
    let header: Vec<String> = if has_header {
        split(&first[0].1, delimiter).map(str::to_string).collect()
    } else {
        (1..=width).map(|i| format!("column {i}")).collect()
    };
    // The time column, and the channels.
    let time_index = match &opts.time_column {
        Some(t) => {
            Some(select(&header, std::slice::from_ref(t)).map_err(no_column(path, &header))?[0])
        }
        None if has_header => header
            .iter()
            .position(|h| TIME_NAMES.iter().any(|n| n.eq_ignore_ascii_case(h))),
        None => None,
    };
    let channel_header: Vec<String> = header
        .iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != time_index)
        .map(|(_, h)| h.clone())
        .collect();
    let chosen: Vec<usize> = {
        let pick = select(&channel_header, columns).map_err(no_column(path, &channel_header))?;
        // Back to indices of the full row.
        let full: Vec<usize> = (0..header.len())
            .filter(|&i| Some(i) != time_index)
            .collect();
        pick.into_iter().map(|i| full[i]).collect()
    };
    let mut out: Vec<Column> = chosen
        .iter()
        .map(|&i| Column {
            name: header[i].clone(),
            values: Vec::new(),
        })
        .collect();
    let mut times: Vec<f64> = Vec::new();
    let mut time_lines: Vec<u64> = Vec::new();
    // Where each field goes: a channel, the time, or nowhere.
    let mut slot: Vec<Option<usize>> = vec![None; width];
    for (k, &i) in chosen.iter().enumerate() {
        slot[i] = Some(k);
    }
    let mut row = |line: u64, text: &str, out: &mut Vec<Column>| -> Result<(), LoadError> {
        let mut count = 0;
        for (i, field) in split(text, delimiter).enumerate() {
            count += 1;
            let time = Some(i) == time_index;
            let Some(target) = slot.get(i).copied().filter(|t| t.is_some() || time) else {
                continue;
            };
            let bad = |finite: bool| {
                let (path, column, name, value) =
                    (pb(), i + 1, header[i].clone(), field.to_string());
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
            let v = parse_number(field, decimal_comma).ok_or_else(|| bad(false))?;
            if !v.is_finite() {
                return Err(bad(true));
            }
            match target {
                Some(k) => out[k].values.push(v),
                None => {
                    times.push(v);
                    time_lines.push(line);
                }
            }
        }
        if count != width {
            // The table is discarded: nothing partial leaves this function.
            return Err(LoadError::Ragged {
                path: pb(),
                line,
                found: count,
                expected: width,
            });
        }
        Ok(())
    };
    for (line, text) in first.iter().skip(has_header as usize) {
        row(*line, text, &mut out)?;
    }
    while let Some((line, text)) = next_line(&mut *reader, &mut buf, &mut line_no, path)? {
        row(line, text, &mut out)?;
    }
    if out.first().is_none_or(|c| c.values.is_empty()) && times.is_empty() {
        return Err(LoadError::NoRows { path: pb() });
    }
    let timing = match time_index {
        Some(_) => check(&times, &time_lines, opts.ignore_gaps).map_err(|(line, message)| {
            LoadError::Time {
                path: pb(),
                line,
                message,
            }
        })?,
        None => None,
    };
    Ok(Table {
        path: pb(),
        columns: out,
        dt_s: timing.map(|t| t.0),
        time_column: time_index.map(|i| header[i].clone()),
        time_jitter: timing.map(|t| t.1),
    })
}

/// The next meaningful line (not blank, not a comment) with its number, from `reader`
/// through the buffer `buf`.
fn next_line<'b>(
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
