//! The plain-integer row, read straight from bytes: bench exports are mostly integer code
//! increments, and this path reads them without building strings or calling the general
//! number parser. A line it does not take goes to [`RowParser::values`], which gives the
//! same numbers (tested) or the error.

use super::rows::{RowParser, RowValues};
use super::types::Delimiter;

/// Where a field goes.
#[derive(Debug, Clone, Copy)]
enum Dest {
    Channel(usize),
    Time,
    Skip,
}

/// How the fields of a plain-integer row are read.
pub(super) struct FastRow {
    /// The delimiter byte; 0 for runs of blanks.
    delim: u8,
    dest: Vec<Dest>,
}

impl FastRow {
    pub fn new(p: &RowParser<'_>) -> Self {
        let delim = match p.delimiter {
            Delimiter::Comma => b',',
            Delimiter::Semicolon => b';',
            Delimiter::Tab => b'\t',
            Delimiter::Whitespace => 0,
        };
        let dest = (0..p.width)
            .map(|i| match p.slot[i] {
                Some(k) => Dest::Channel(k),
                None if Some(i) == p.time_index => Dest::Time,
                None => Dest::Skip,
            })
            .collect();
        Self { delim, dest }
    }

    /// Reads the line that starts at `bytes[pos]` into `row` when every field is a plain
    /// integer (ASCII blanks around it, an optional sign, at most 15 digits) and there are
    /// as many fields as the header has; returns where the next line starts (past the
    /// `\n`, or the end). `None` leaves the line to the general parser.
    #[inline]
    pub fn line(&self, bytes: &[u8], pos: usize, row: &mut RowValues) -> Option<usize> {
        match self.delim {
            b',' => self.line_with::<b','>(bytes, pos, row),
            b';' => self.line_with::<b';'>(bytes, pos, row),
            b'\t' => self.line_with::<b'\t'>(bytes, pos, row),
            _ => self.line_with::<0>(bytes, pos, row),
        }
    }

    #[inline(always)]
    fn line_with<const D: u8>(
        &self,
        bytes: &[u8],
        mut i: usize,
        row: &mut RowValues,
    ) -> Option<usize> {
        let blank = |c: u8| (c == b' ' || c == b'\t' || c == b'\r') && c != D;
        let at = |i: usize| bytes.get(i).copied().unwrap_or(b'\n');
        let last = self.dest.len().checked_sub(1)?;
        for (field, &dest) in self.dest.iter().enumerate() {
            while blank(at(i)) {
                i += 1;
            }
            let neg = at(i) == b'-';
            if neg || at(i) == b'+' {
                i += 1;
            }
            let start = i;
            let mut v: i64 = 0;
            loop {
                let d = at(i).wrapping_sub(b'0');
                if d > 9 {
                    break;
                }
                v = v * 10 + d as i64;
                i += 1;
            }
            if i == start || i - start > 15 {
                return None;
            }
            let v = if neg { -v } else { v } as f64;
            match dest {
                Dest::Channel(k) => row.values[k] = v,
                Dest::Time => row.time = v,
                Dest::Skip => {}
            }
            let digits_end = i;
            while blank(at(i)) {
                i += 1;
            }
            let c = at(i);
            if field == last {
                return (c == b'\n').then_some(i + 1);
            }
            if D == 0 {
                // Blanks separate; a line end or another byte here is not ours.
                if i == digits_end || c == b'\n' {
                    return None;
                }
            } else if c == D {
                i += 1;
            } else {
                return None;
            }
        }
        None
    }
}

#[cfg(test)]
#[path = "fast_tests.rs"]
mod tests;
