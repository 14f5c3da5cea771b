//! The parallel parse of a large text file: the rest of the file (memory-mapped, or read
//! from a decompressing stream) is cut into blocks at line ends, the lines of each block
//! are counted, every channel is allocated once at its final length, and the blocks are
//! parsed on rayon's pool straight into their parts of the channels. A block read from a
//! stream is freed as soon as it is parsed, so the load holds little more than the f64
//! data (a mapped file's pages belong to the page cache).

use std::borrow::Cow;
use std::io::{BufRead, Read};
use std::sync::atomic::{AtomicU64, Ordering};

use super::error::LoadError;
use super::fast::FastRow;
use super::memory::{available_bytes, check_room};
use super::rows::{Line, RowParser, RowValues, Sink, read_line};
use super::stream::io_error;
use super::types::Progress;

/// Bytes per block (a block ends at a line end, so it may be a line longer).
const BLOCK_BYTES: usize = 4 << 20;

/// Lines between two looks at the cancel flag.
const CANCEL_EVERY: usize = 1 << 16;

/// The rest of a file after its first lines.
pub(super) enum Rest<'r> {
    /// A stream (a compressed file), read into blocks first.
    Stream(&'r mut dyn BufRead),
    /// The bytes themselves (a plain file, memory-mapped): cut into blocks in place.
    Bytes(&'r [u8]),
}

/// One block's share of the work: its bytes, its first line, and where its rows go.
struct Block<'b, 's> {
    bytes: Cow<'b, [u8]>,
    first_line: u64,
    columns: Vec<&'s mut [f64]>,
    times: Option<(&'s mut [f64], &'s mut [u64])>,
}

/// Decoded text may take this share of the memory available (the rest holds the values
/// parsed from it, about 1.7 times its size for short integer fields).
const TEXT_SHARE: u64 = 3;

/// Reads the rest of `reader` (its first line is `first_line`) in blocks that end at a line
/// end (the last one may not), in bounded memory: a line longer than the parser's limit,
/// or decoded text beyond a third of the memory available, is an error.
fn read_blocks(
    reader: &mut dyn BufRead,
    parser: &RowParser<'_>,
    first_line: u64,
) -> Result<Vec<Vec<u8>>, LoadError> {
    let mut blocks: Vec<Vec<u8>> = Vec::new();
    let available = available_bytes();
    let mut held = 0u64;
    loop {
        let mut block = Vec::with_capacity(BLOCK_BYTES + (1 << 16));
        let want = BLOCK_BYTES as u64;
        let n = (&mut *reader)
            .take(want)
            .read_to_end(&mut block)
            .map_err(|e| io_error(parser.path, e))?;
        if n == 0 || (n as u64) < want {
            if !block.is_empty() {
                blocks.push(block);
            }
            return Ok(blocks);
        }
        // Complete the last line from the stream, so the block ends at a line end.
        let tail = block.len();
        if matches!(
            read_line(reader, &mut block, parser.line_limit)
                .map_err(|e| io_error(parser.path, e))?,
            Line::TooLong
        ) {
            let before: u64 = blocks.iter().map(|b| count_newlines(b) as u64).sum();
            return Err(LoadError::LineTooLong {
                path: parser.path.to_path_buf(),
                line: first_line + before + count_newlines(&block[..tail]) as u64,
                limit: parser.line_limit,
            });
        }
        held += block.len() as u64;
        if let Some(a) = available
            && held.saturating_mul(TEXT_SHARE) > a
        {
            return Err(LoadError::DecodedTooLarge {
                path: parser.path.to_path_buf(),
                bytes: held,
                available_bytes: a,
            });
        }
        blocks.push(block);
    }
}

/// `bytes` cut into blocks of about [`BLOCK_BYTES`] that end at a line end (the last one
/// may not).
fn cut_blocks(bytes: &[u8]) -> Vec<Cow<'_, [u8]>> {
    let mut blocks = Vec::new();
    let mut start = 0;
    while start < bytes.len() {
        let end = (start + BLOCK_BYTES).min(bytes.len());
        let end = bytes[end..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |i| end + i + 1);
        blocks.push(Cow::Borrowed(&bytes[start..end]));
        start = end;
    }
    blocks
}

/// Parses the lines of `rest` (the first being line `first_line`) into `sink` after the
/// rows it holds. The first error by line wins; nothing is kept on an error.
pub(super) fn parse_parallel(
    parser: &RowParser<'_>,
    rest: Rest<'_>,
    first_line: u64,
    sink: &mut Sink,
    progress: Option<&Progress<'_>>,
) -> Result<(), LoadError> {
    let blocks: Vec<Cow<'_, [u8]>> = match rest {
        Rest::Stream(reader) => read_blocks(reader, parser, first_line)?
            .into_iter()
            .map(Cow::Owned)
            .collect(),
        Rest::Bytes(bytes) => cut_blocks(bytes),
    };
    // Lines per block (a last line without its newline counts too).
    let lines: Vec<usize> = crate::util::par_map(&blocks, |b| {
        count_newlines(b) + usize::from(b.last() != Some(&b'\n'))
    });
    let total_lines: usize = lines.iter().sum();
    check_room(parser.path, (total_lines * sink.columns.len()) as u64)?;
    let held = sink.rows();
    let rows_max = held + total_lines;
    // Zeroed allocations: their pages are touched only by the threads that fill them.
    let grow = |old: &mut Vec<f64>| {
        let mut v = vec![0.0; rows_max];
        v[..old.len()].copy_from_slice(old);
        *old = v;
    };
    sink.columns.iter_mut().for_each(grow);
    let timed = parser.time_index.is_some();
    if timed {
        grow(&mut sink.times);
        let mut l = vec![0u64; rows_max];
        l[..held].copy_from_slice(&sink.time_lines);
        sink.time_lines = l;
    }
    let written = {
        let mut column_rest: Vec<&mut [f64]> =
            sink.columns.iter_mut().map(|c| &mut c[held..]).collect();
        let mut time_rest = timed.then(|| (&mut sink.times[held..], &mut sink.time_lines[held..]));
        let mut jobs = Vec::with_capacity(blocks.len());
        let mut line = first_line;
        for (bytes, &n) in blocks.into_iter().zip(&lines) {
            let mut columns = Vec::with_capacity(column_rest.len());
            for c in &mut column_rest {
                let (head, tail) = std::mem::take(c).split_at_mut(n);
                columns.push(head);
                *c = tail;
            }
            let times = time_rest.take().map(|(t, l)| {
                let (th, tt) = t.split_at_mut(n);
                let (lh, lt) = l.split_at_mut(n);
                time_rest = Some((tt, lt));
                (th, lh)
            });
            jobs.push(Block {
                bytes,
                first_line: line,
                columns,
                times,
            });
            line += n as u64;
        }
        let total = jobs.iter().map(|j| j.bytes.len() as u64).sum::<u64>();
        let done = AtomicU64::new(0);
        crate::util::par_map_into(jobs, |job| {
            let size = job.bytes.len() as u64;
            let r = parse_block(parser, job, progress);
            if let Some(p) = progress {
                (p.report)(done.fetch_add(size, Ordering::Relaxed) + size, total);
            }
            r
        })
    };
    // Close the gaps that blank and comment lines left, in order; the first error wins.
    let mut to = held;
    let mut from = held;
    for (r, &n) in written.into_iter().zip(&lines) {
        let count = r?;
        if to != from {
            for c in &mut sink.columns {
                c.copy_within(from..from + count, to);
            }
            if timed {
                sink.times.copy_within(from..from + count, to);
                sink.time_lines.copy_within(from..from + count, to);
            }
        }
        to += count;
        from += n;
    }
    sink.columns.iter_mut().for_each(|c| c.truncate(to));
    if timed {
        sink.times.truncate(to);
        sink.time_lines.truncate(to);
    }
    Ok(())
}

/// Parses one block into its slots; returns the rows written (blank and comment lines
/// write none).
fn parse_block(
    parser: &RowParser<'_>,
    job: Block<'_, '_>,
    progress: Option<&Progress<'_>>,
) -> Result<usize, LoadError> {
    let Block {
        bytes,
        first_line,
        mut columns,
        mut times,
    } = job;
    let fast = FastRow::new(parser);
    let mut row = RowValues::new(columns.len());
    let mut count = 0;
    let mut pos = 0;
    let mut k = 0usize;
    while pos < bytes.len() {
        let line = first_line + k as u64;
        if k.is_multiple_of(CANCEL_EVERY)
            && let Some(p) = progress
            && p.cancel.load(Ordering::Relaxed)
        {
            return Err(LoadError::Cancelled {
                path: parser.path.to_path_buf(),
            });
        }
        k += 1;
        if let Some(next) = fast.line(&bytes, pos, &mut row) {
            pos = next;
        } else {
            let end = bytes[pos..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(bytes.len(), |i| pos + i);
            let trimmed = bytes[pos..end].trim_ascii();
            pos = end + 1;
            // Comments are skipped before their bytes are checked, as in a stream.
            if trimmed.first().is_none_or(|&b| b == b'#') {
                continue;
            }
            let text = std::str::from_utf8(trimmed).map_err(|_| LoadError::Syntax {
                path: parser.path.to_path_buf(),
                line,
                message: "not text (invalid UTF-8): a binary file needs the binary format".into(),
            })?;
            parser.values(line, text, &mut row)?;
        }
        for (c, v) in columns.iter_mut().zip(&row.values) {
            c[count] = *v;
        }
        if let Some((t, l)) = times.as_mut() {
            t[count] = row.time;
            l[count] = line;
        }
        count += 1;
    }
    Ok(count)
}

/// The number of `\n` in `bytes`, eight bytes at a time.
fn count_newlines(bytes: &[u8]) -> usize {
    const LOW7: u64 = 0x7f7f_7f7f_7f7f_7f7f;
    const NL: u64 = 0x0a0a_0a0a_0a0a_0a0a;
    let mut chunks = bytes.chunks_exact(8);
    let mut n = 0usize;
    for c in &mut chunks {
        let w = u64::from_ne_bytes(c.try_into().expect("8 bytes")) ^ NL;
        // High bit of each byte set where the byte is non-zero (exact: no carry crosses
        // bytes), so the zero bytes, the newlines, are the others.
        let nonzero = ((w & LOW7) + LOW7) | w;
        n += (!nonzero & !LOW7).count_ones() as usize;
    }
    n + chunks.remainder().iter().filter(|&&b| b == b'\n').count()
}

#[cfg(test)]
mod tests {
    #[test]
    fn newline_count_matches_a_naive_count() {
        let text: Vec<u8> = (0..10_000u32)
            .map(|i| [b'\n', b'a', 0x8a, 0x0b, 0x09, 0xff][(i * 7 % 13 % 6) as usize])
            .collect();
        for start in 0..9 {
            let s = &text[start..];
            let naive = s.iter().filter(|&&b| b == b'\n').count();
            assert_eq!(super::count_newlines(s), naive);
        }
    }

    /// A stream of good lines and then one without an end: the block reader stops at the
    /// line limit and names the line, in bounded memory.
    #[test]
    fn a_long_line_in_a_stream_is_named() {
        use super::super::error::LoadError;
        use super::super::rows::RowParser;
        use super::super::types::Delimiter;
        let header = vec!["x".to_owned()];
        let parser = RowParser {
            delimiter: Delimiter::Comma,
            decimal_comma: false,
            width: 1,
            slot: vec![Some(0)],
            time_index: None,
            header: &header,
            path: std::path::Path::new("s.csv.gz"),
            line_limit: 1 << 20,
        };
        // 3 M good lines (6 MB: past one block), then 8 MiB without a newline: the second
        // block ends inside that line, and completing it passes the limit.
        let mut text = b"1\n".repeat(3_000_000);
        text.extend(std::iter::repeat_n(b'7', 8 << 20));
        let mut reader = std::io::BufReader::new(&text[..]);
        let Err(e) = super::read_blocks(&mut reader, &parser, 2) else {
            panic!("no error");
        };
        match e {
            LoadError::LineTooLong { line, limit, .. } => {
                assert_eq!(line, 2 + 3_000_000);
                assert_eq!(limit, 1 << 20);
            }
            other => panic!("{other}"),
        }
    }
}
