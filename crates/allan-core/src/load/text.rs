//! Delimited text as bench software writes it: `,` `;` tab or runs of spaces between
//! fields (detected), decimal commas (detected), a header row or none, `#` comment lines,
//! a UTF-8 byte-order mark, CRLF line ends, and gzip compression (`.gz`). One concern, the
//! text reader (its layout detection, rows and errors), a few lines over 400.

use std::path::Path;

use super::error::{LoadError, no_column};
use super::memory::{ROOM_EVERY, check_room};
use super::parallel::{Rest, parse_parallel};
use super::rows::{RowParser, Sink, next_line, parse_number, split};
use super::stream::open;
use super::time::{TEMPERATURE_NAMES, TIME_NAMES, check};
use super::types::{
    Column, Delimiter, MAX_LINE_BYTES, Progress, Table, TextOptions, gaps_of, select,
};

/// Plain files at least this large are parsed on all threads.
const PARALLEL_BYTES: u64 = 4 << 20;

/// Lines looked at to detect the layout.
pub(super) const SNIFF_LINES: usize = 50;

/// Delimiter, decimal comma and header from the first lines (with their numbers).
pub(super) fn sniff(lines: &[(u64, String)], opts: &TextOptions) -> (Delimiter, bool, bool) {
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

/// The rows of a text file, before its time column is checked.
pub(super) struct Rows {
    pub table: Table,
    /// The time column's values and their line numbers (empty without one).
    pub times: Vec<f64>,
    pub time_lines: Vec<u64>,
    /// Every column of the file (header names, or `column N`).
    pub header: Vec<String>,
}

pub(super) fn read(
    path: &Path,
    opts: &TextOptions,
    columns: &[String],
    progress: Option<&Progress<'_>>,
) -> Result<Table, LoadError> {
    read_from(path, opts, columns, progress, None)
}

/// [`read`] of the whole lines of a file still being written (a half-written last line
/// is left out; the file is read into memory, not mapped).
pub(super) fn read_whole_lines(
    path: &Path,
    opts: &TextOptions,
    columns: &[String],
) -> Result<Table, LoadError> {
    read_from(path, opts, columns, None, Some(u64::MAX))
}

fn read_from(
    path: &Path,
    opts: &TextOptions,
    columns: &[String],
    progress: Option<&Progress<'_>>,
    head: Option<u64>,
) -> Result<Table, LoadError> {
    let Rows {
        mut table,
        times,
        time_lines,
        ..
    } = read_rows_from(path, opts, columns, progress, head)?;
    if table.time_column.is_some() {
        let timing = check(&times, &time_lines, opts.ignore_gaps).map_err(|(line, message)| {
            LoadError::Time {
                path: path.to_path_buf(),
                line,
                message,
            }
        })?;
        table.dt_s = timing.map(|t| t.0);
        table.time_jitter = timing.map(|t| t.1);
        if let Some((dt_s, _)) = timing {
            table.gaps = gaps_of(&times, dt_s);
        }
    }
    Ok(table)
}

/// The first lines of a file (comments left out), with their numbers.
pub(super) fn first_lines(path: &Path, n: usize) -> Result<Vec<(u64, String)>, LoadError> {
    let mut reader = open(path, None)?;
    let (mut buf, mut line_no, mut out) = (Vec::new(), 0u64, Vec::new());
    while out.len() < n {
        match next_line(&mut *reader, &mut buf, &mut line_no, path, MAX_LINE_BYTES)? {
            Some((k, l)) => out.push((k, l.to_owned())),
            None => break,
        }
    }
    Ok(out)
}

/// Reads the rows of a text file (the channels `columns`, and the time column if any).
pub(super) fn read_rows(
    path: &Path,
    opts: &TextOptions,
    columns: &[String],
    progress: Option<&Progress<'_>>,
) -> Result<Rows, LoadError> {
    read_rows_from(path, opts, columns, progress, None)
}

/// The rows of the whole lines among the first `max_bytes` of a file still being written
/// (a half-written last line is left out), every channel read.
pub(super) fn read_head_rows(
    path: &Path,
    opts: &TextOptions,
    max_bytes: u64,
) -> Result<Rows, LoadError> {
    read_rows_from(path, opts, &[], None, Some(max_bytes))
}

fn read_rows_from(
    path: &Path,
    opts: &TextOptions,
    columns: &[String],
    progress: Option<&Progress<'_>>,
    head: Option<u64>,
) -> Result<Rows, LoadError> {
    let pb = || path.to_path_buf();
    // Large files are read in blocks, then parsed on all threads (`parallel.rs`); the
    // progress is that of the parse, or of the decoding for a compressed file.
    let gz = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gz"));
    // Text compresses about fourfold; a compressed file is judged by its text's size.
    let size = std::fs::metadata(path).map_or(0, |m| m.len());
    let big = size * if gz { 4 } else { 1 } >= PARALLEL_BYTES;
    let parallel = big && cfg!(feature = "parallel") && head.is_none();
    let quiet = |_: u64, _: u64| {};
    let read_progress = progress.map(|p| Progress {
        report: &quiet,
        cancel: p.cancel,
    });
    // The progress of a compressed file is that of its decoding, the slow part.
    let (stream_progress, parse_progress) = if parallel && !gz {
        (read_progress.as_ref(), progress)
    } else {
        (progress, read_progress.as_ref())
    };
    let mut reader = match head {
        Some(max) => {
            use std::io::Read;
            let io = |source| LoadError::Io { path: pb(), source };
            let mut bytes = Vec::new();
            std::fs::File::open(path)
                .map_err(io)?
                .take(max)
                .read_to_end(&mut bytes)
                .map_err(io)?;
            let whole = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            bytes.truncate(whole);
            Box::new(std::io::Cursor::new(bytes))
        }
        None => open(path, stream_progress)?,
    };
    let limit = opts.line_limit();
    let mut buf = Vec::new();
    let mut line_no = 0u64;
    let mut first: Vec<(u64, String)> = Vec::new();
    while first.len() < SNIFF_LINES {
        match next_line(&mut *reader, &mut buf, &mut line_no, path, limit)? {
            Some((n, l)) => first.push((n, l.to_owned())),
            None => break,
        }
    }
    if first.is_empty() {
        return Err(LoadError::Empty { path: pb() });
    }
    let layout = Layout::new(&first, opts, columns, path)?;
    let parser = layout.parser(path, limit);
    let (has_header, chosen) = (layout.has_header, &layout.chosen);
    let (header, time_index, temperature_index) =
        (&layout.header, layout.time_index, layout.temperature_index);
    let mut out: Vec<Column> = chosen
        .iter()
        .map(|&i| Column {
            name: header[i].clone(),
            values: Vec::new(),
        })
        .collect();
    let mut sink = Sink::new(chosen.len());
    for (line, text) in first.iter().skip(has_header as usize) {
        parser.row(*line, text, &mut sink)?;
    }
    // A plain file is parsed from its mapped bytes (no copy); else from the stream.
    let mapped = (parallel && !gz).then(|| map_file(path)).flatten();
    if let Some(map) = &mapped {
        let rest = Rest::Bytes(after_lines(map, line_no));
        parse_parallel(&parser, rest, line_no + 1, &mut sink, parse_progress)?;
    } else if parallel {
        let rest = Rest::Stream(&mut *reader);
        parse_parallel(&parser, rest, line_no + 1, &mut sink, parse_progress)?;
    } else {
        while let Some((line, text)) = next_line(&mut *reader, &mut buf, &mut line_no, path, limit)?
        {
            parser.row(line, text, &mut sink)?;
            // A small compressed file can hold a great deal of text: the values so far
            // are checked against the memory available now and then.
            if line % ROOM_EVERY == 0 {
                check_room(path, (sink.rows() * chosen.len().max(1)) as u64)?;
            }
        }
    }
    let Sink {
        columns: values,
        times,
        time_lines,
    } = sink;
    for (col, v) in out.iter_mut().zip(values) {
        col.values = v;
    }
    let temperature = temperature_index.and_then(|_| out.pop());
    if out.first().is_none_or(|c| c.values.is_empty()) && times.is_empty() {
        return Err(LoadError::NoRows { path: pb() });
    }
    Ok(Rows {
        table: Table {
            path: pb(),
            columns: out,
            dt_s: None,
            time_column: time_index.map(|i| header[i].clone()),
            time_jitter: None,
            notes: Vec::new(),
            topic: None,
            gaps: Vec::new(),
            temperature,
        },
        times,
        time_lines,
        header: header.clone(),
    })
}

/// How the rows of a text file are laid out: from its first lines, and what is read.
#[derive(Debug)]
pub(super) struct Layout {
    pub delimiter: Delimiter,
    pub decimal_comma: bool,
    pub has_header: bool,
    pub width: usize,
    /// Every column of the file (header names, or `column N`).
    pub header: Vec<String>,
    pub time_index: Option<usize>,
    pub temperature_index: Option<usize>,
    /// The fields read, in order: the channels asked for, then the temperature if any.
    pub chosen: Vec<usize>,
    /// For each field: where it goes among `chosen`.
    pub slot: Vec<Option<usize>>,
}

impl Layout {
    /// The layout of the file at `path` whose first lines are `first` (not empty).
    pub fn new(
        first: &[(u64, String)],
        opts: &TextOptions,
        columns: &[String],
        path: &Path,
    ) -> Result<Self, LoadError> {
        let (delimiter, decimal_comma, has_header) = sniff(first, opts);
        let width = split(&first[0].1, delimiter).count();
        let header: Vec<String> = if has_header {
            split(&first[0].1, delimiter).map(str::to_owned).collect()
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
        // The temperature: the column asked for, else one named like it that is not asked for
        // as a channel.
        let temperature_index = match &opts.temperature_column {
            Some(t) => {
                Some(select(&header, std::slice::from_ref(t)).map_err(no_column(path, &header))?[0])
            }
            // (Not when channels are asked for by number: the numbers would move.)
            None if has_header && !columns.iter().any(|c| c.parse::<usize>().is_ok()) => {
                header.iter().position(|h| {
                    TEMPERATURE_NAMES
                        .iter()
                        .any(|n| n.eq_ignore_ascii_case(h.trim()))
                        && !columns.iter().any(|c| c == h)
                })
            }
            None => None,
        };
        let is_channel = |i: usize| Some(i) != time_index && Some(i) != temperature_index;
        let channel_header: Vec<String> = header
            .iter()
            .enumerate()
            .filter(|(i, _)| is_channel(*i))
            .map(|(_, h)| h.clone())
            .collect();
        let mut chosen: Vec<usize> = {
            let pick =
                select(&channel_header, columns).map_err(no_column(path, &channel_header))?;
            // Back to indices of the full row.
            let full: Vec<usize> = (0..header.len()).filter(|&i| is_channel(i)).collect();
            pick.into_iter().map(|i| full[i]).collect()
        };
        // The temperature is read as one more column, taken apart below.
        chosen.extend(temperature_index);
        // Where each field goes: a channel, the time, or nowhere.
        let mut slot: Vec<Option<usize>> = vec![None; width];
        for (k, &i) in chosen.iter().enumerate() {
            slot[i] = Some(k);
        }
        Ok(Self {
            delimiter,
            decimal_comma,
            has_header,
            width,
            header,
            time_index,
            temperature_index,
            chosen,
            slot,
        })
    }

    /// The parser of the rows.
    pub fn parser<'a>(&'a self, path: &'a Path, line_limit: usize) -> RowParser<'a> {
        RowParser {
            delimiter: self.delimiter,
            decimal_comma: self.decimal_comma,
            width: self.width,
            slot: self.slot.clone(),
            time_index: self.time_index,
            header: &self.header,
            path,
            line_limit,
        }
    }
}

/// The file mapped into memory, or `None` where it cannot be (the stream is read then).
#[allow(unsafe_code, reason = "memory map, see SAFETY below")]
fn map_file(path: &Path) -> Option<memmap2::Mmap> {
    let file = std::fs::File::open(path).ok()?;
    // SAFETY: the map is only read, and only while the file is loaded; a file truncated
    // by another program meanwhile is the one case the OS cannot make safe (as for any
    // reader that maps files).
    unsafe { memmap2::Mmap::map(&file) }.ok()
}

/// `bytes` after its first `lines` lines (each ended by a newline).
fn after_lines(bytes: &[u8], lines: u64) -> &[u8] {
    let mut rest = bytes;
    for _ in 0..lines {
        match rest.iter().position(|&b| b == b'\n') {
            Some(i) => rest = &rest[i + 1..],
            None => return &[],
        }
    }
    rest
}
