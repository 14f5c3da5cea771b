//! The rows of a file that is still being written, decoded as its bytes arrive: text
//! lines once their newline is there (a half-written last line is waited for), binary
//! records once whole. The checks are those of the batch readers: every field a finite
//! number, every row as wide as the first, the time increasing without gaps.

use std::path::{Path, PathBuf};

use super::binary::decode;
use super::error::{LoadError, no_column};
use super::rows::{RowValues, next_line};
use super::text::{Layout, SNIFF_LINES};
use super::time::check;
use super::types::{TextOptions, select};
use super::{BinaryFormat, Format};

/// Rows decoded from a growing file.
#[derive(Debug)]
pub struct GrowingRows {
    path: PathBuf,
    reader: Reader,
    /// Channel names, once known (text: from its first lines).
    names: Option<Vec<String>>,
    /// The time column so far: first and last time, rows, and the step of the first rows.
    time: Option<TimeTrack>,
    ignore_gaps: bool,
}

#[derive(Debug)]
enum Reader {
    Text {
        options: TextOptions,
        columns: Vec<String>,
        layout: Option<Layout>,
        /// Lines held until the layout is known.
        first: Vec<(u64, String)>,
        line_no: u64,
    },
    Binary {
        format: BinaryFormat,
        chosen: Vec<usize>,
        header_left: u64,
        records: u64,
    },
}

#[derive(Debug, Clone, Copy)]
struct TimeTrack {
    first_s: f64,
    last_s: f64,
    rows: u64,
    /// The median step of the first rows (what a gap is judged against).
    step_s: f64,
    /// A gap was read on over (then the interval is the median step, as the batch
    /// reader takes it).
    gapped: bool,
}

impl GrowingRows {
    /// The rows of `path`, a text or raw binary file (`columns`: names or 1-based numbers of
    /// the channels; empty: all).
    pub fn new(
        path: &Path,
        format: &Format,
        text: &TextOptions,
        columns: &[String],
    ) -> Result<Self, LoadError> {
        let reader = match format {
            Format::Text => Reader::Text {
                options: text.clone(),
                columns: columns.to_vec(),
                layout: None,
                first: Vec::new(),
                line_no: 0,
            },
            Format::Binary(f) => {
                let header: Vec<String> = (1..=f.channels).map(|i| format!("ch{i}")).collect();
                let chosen = select(&header, columns).map_err(no_column(path, &header))?;
                return Ok(Self {
                    path: path.to_path_buf(),
                    names: Some(chosen.iter().map(|&i| header[i].clone()).collect()),
                    reader: Reader::Binary {
                        format: *f,
                        chosen,
                        header_left: f.header_bytes,
                        records: 0,
                    },
                    time: None,
                    ignore_gaps: text.ignore_gaps,
                });
            }
            #[cfg(feature = "bags")]
            Format::Bag { .. } => {
                return Err(LoadError::Bag {
                    path: path.to_path_buf(),
                    topic: None,
                    reason: "a bag cannot be followed while it is recorded (its index is written last): follow a text or binary log, or analyse the finished bag".into(),
                });
            }
        };
        Ok(Self {
            path: path.to_path_buf(),
            reader,
            names: None,
            time: None,
            ignore_gaps: text.ignore_gaps,
        })
    }

    /// The channels' names, once the first rows have told them.
    pub fn names(&self) -> Option<&[String]> {
        self.names.as_deref()
    }

    /// The sample interval the time column gives so far (its first to last time over the
    /// steps), if the file has one.
    pub fn time_interval_s(&self) -> Option<f64> {
        self.time.filter(|t| t.rows >= 2).map(|t| {
            if t.gapped {
                t.step_s
            } else {
                (t.last_s - t.first_s) / (t.rows - 1) as f64
            }
        })
    }

    /// Decodes the whole lines (records) at the start of `bytes` and removes them; what is
    /// left is the start of an unfinished one. Returns each channel's new samples (none
    /// while a text file's layout is not known yet). With `at_end`, a text file with fewer
    /// lines than its layout is judged from is laid out from those it has.
    pub fn decode(
        &mut self,
        bytes: &mut Vec<u8>,
        at_end: bool,
    ) -> Result<Vec<Vec<f64>>, LoadError> {
        match &mut self.reader {
            Reader::Binary {
                format,
                chosen,
                header_left,
                records,
            } => {
                let skip = (*header_left).min(bytes.len() as u64) as usize;
                bytes.drain(..skip);
                *header_left -= skip as u64;
                let size = format.sample.size();
                let record = size * format.channels;
                let whole = bytes.len() / record;
                let mut out = vec![Vec::with_capacity(whole); chosen.len()];
                for rec in bytes[..whole * record].chunks_exact(record) {
                    for (col, &ch) in out.iter_mut().zip(chosen.iter()) {
                        let v = decode(
                            &rec[ch * size..(ch + 1) * size],
                            format.sample,
                            format.little_endian,
                        );
                        if !v.is_finite() {
                            return Err(LoadError::Binary {
                                path: self.path.clone(),
                                message: format!(
                                    "record {} (byte {}), channel {}: not a finite number, or an integer beyond 2^53",
                                    *records + 1,
                                    format.header_bytes
                                        + *records * record as u64
                                        + (ch * size) as u64,
                                    ch + 1
                                ),
                            });
                        }
                        col.push(v);
                    }
                    *records += 1;
                }
                bytes.drain(..whole * record);
                Ok(out)
            }
            Reader::Text { .. } => self.decode_text(bytes, at_end),
        }
    }

    fn decode_text(
        &mut self,
        bytes: &mut Vec<u8>,
        at_end: bool,
    ) -> Result<Vec<Vec<f64>>, LoadError> {
        let Reader::Text {
            options,
            columns,
            layout,
            first,
            line_no,
        } = &mut self.reader
        else {
            unreachable!("a text reader")
        };
        let limit = options.line_limit();
        let complete = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        // An error reading the lines (an unfinished last line already too long, a line not
        // text) is given after the rows before it are decoded: in line order, as the batch
        // reader finds them.
        let mut stop = (bytes.len() - complete > limit).then(|| LoadError::LineTooLong {
            path: self.path.clone(),
            line: *line_no + 1 + bytes[..complete].iter().filter(|&&b| b == b'\n').count() as u64,
            limit,
        });
        let mut lines: Vec<(u64, String)> = Vec::new();
        {
            let mut reader: &[u8] = &bytes[..complete];
            let mut buf = Vec::new();
            loop {
                match next_line(&mut reader, &mut buf, line_no, &self.path, limit) {
                    Ok(Some((n, text))) => lines.push((n, text.to_owned())),
                    Ok(None) => break,
                    Err(e) => {
                        stop = Some(e);
                        break;
                    }
                }
            }
        }
        bytes.drain(..complete);
        if layout.is_none() {
            first.append(&mut lines);
            // Laid out from its first lines, or (at the end, or at an error) from the few
            // it has.
            let short_for_now = !at_end || first.is_empty();
            if first.len() < SNIFF_LINES && (short_for_now || stop.is_some()) {
                // (the batch reader meets the error while it reads the lines it lays out from)
                return stop.map_or(Ok(Vec::new()), Err);
            }
            // From the first lines only, as the batch reader judges them: a layout from
            // more (all those of a large first piece) would depend on where the file was
            // cut, and differ from the batch read's.
            let sniffed = &first[..first.len().min(SNIFF_LINES)];
            let l = Layout::new(sniffed, options, columns, &self.path)?;
            let channels = l.chosen.len() - l.temperature_index.is_some() as usize;
            self.names = Some(
                l.chosen[..channels]
                    .iter()
                    .map(|&i| l.header[i].clone())
                    .collect(),
            );
            lines = std::mem::take(first);
            if l.has_header {
                lines.remove(0);
            }
            *layout = Some(l);
        }
        let l = layout.as_ref().expect("laid out above");
        let parser = l.parser(&self.path, limit);
        let channels = self.names.as_ref().map_or(0, Vec::len);
        let mut out = vec![Vec::with_capacity(lines.len()); channels];
        let mut row = RowValues::new(l.chosen.len());
        let (mut times, mut time_lines) = (Vec::new(), Vec::new());
        for (n, text) in &lines {
            parser.values(*n, text, &mut row)?;
            for (col, &v) in out.iter_mut().zip(&row.values) {
                col.push(v);
            }
            if l.time_index.is_some() {
                times.push(row.time);
                time_lines.push(*n);
            }
        }
        if let Some(e) = stop {
            return Err(e);
        }
        if l.time_index.is_some() && !times.is_empty() {
            self.track_times(&times, &time_lines)?;
        }
        Ok(out)
    }

    /// Checks the new `times` (from `lines`) as the batch reader checks a whole column:
    /// the first rows surveyed together, later steps against their median step.
    fn track_times(&mut self, times: &[f64], lines: &[u64]) -> Result<(), LoadError> {
        let error = |line: u64, message: String| LoadError::Time {
            path: self.path.clone(),
            line,
            message,
        };
        let n = times.len() as u64;
        let track = match self.time {
            None => {
                check(times, lines, self.ignore_gaps).map_err(|(l, m)| error(l, m))?;
                let survey = super::time::survey_times(times, lines);
                TimeTrack {
                    first_s: times[0],
                    last_s: times[times.len() - 1],
                    rows: n,
                    step_s: survey.as_ref().map_or(f64::NAN, |s| s.dt_s),
                    gapped: survey.is_some_and(|s| !s.gaps.is_empty()),
                }
            }
            Some(mut t) => {
                let mut prev = t.last_s;
                let step_s = if t.step_s.is_nan() {
                    times[0] - prev
                } else {
                    t.step_s
                };
                for (&time, &line) in times.iter().zip(lines) {
                    let step = time - prev;
                    if step.is_nan() || step <= 0.0 {
                        return Err(error(
                            line,
                            format!("the time does not increase: {time} s after {prev} s"),
                        ));
                    }
                    if step > 1.5 * step_s {
                        t.gapped = true;
                    }
                    if !self.ignore_gaps && step > 1.5 * step_s {
                        return Err(error(
                            line,
                            format!(
                                "a gap in the time: {time} s after {prev} s, where the sample interval is {step_s} s (split or fill the gaps, or ignore them, to read on)"
                            ),
                        ));
                    }
                    prev = time;
                }
                t.last_s = prev;
                t.rows += n;
                t.step_s = step_s;
                t
            }
        };
        self.time = Some(track);
        Ok(())
    }
}
