//! A text recording fed to the growing-file reader (`GrowingRows`) in pieces cut at random
//! points, against the batch read of its whole lines (`load_whole_lines`) of the same bytes:
//! the same channels, the same values bit for bit, the same interval, or the same error.
//!
//! Input: byte 0 the reading options (bit 0 ignore gaps; bits 1-2 header auto / yes / no;
//! bit 3 a line limit of byte 1 + 1 bytes; bits 4-5 delimiter auto / comma / semicolon;
//! bit 6 decimal comma), byte 2 the number of cuts (mod 32), then that many u16 (LE) cut
//! points (mod the text's length + 1), then the text.
//!
//! What the growing reader may do otherwise, by design:
//! - it judges the later rows' time steps against the median step of the rows it had when
//!   it laid the file out (the batch reader, against the whole column's): where those
//!   first rows were not all the file's whole lines, a time error (or its absence, or the
//!   interval over gaps read on over) may differ;
//! - a half-written last line already past the line limit is an error for it (it is
//!   too long whatever follows), while the batch read of whole lines leaves that line out.
#![no_main]

use allan_core::load::{Delimiter, Format, GrowingRows, LoadError, TextOptions, load_whole_lines};
use libfuzzer_sys::fuzz_target;

fn is_time(e: &LoadError) -> bool {
    matches!(e, LoadError::Time { .. })
}

fn backwards(e: &LoadError) -> bool {
    is_time(e) && e.to_string().contains("does not increase")
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 3 {
        return;
    }
    let flags = data[0];
    let opts = TextOptions {
        ignore_gaps: flags & 1 != 0,
        header: match (flags >> 1) & 3 {
            1 => Some(true),
            2 => Some(false),
            _ => None,
        },
        max_line_bytes: (flags & 8 != 0).then_some(data[1] as usize + 1),
        delimiter: match (flags >> 4) & 3 {
            2 => Some(Delimiter::Comma),
            3 => Some(Delimiter::Semicolon),
            _ => None,
        },
        decimal_comma: (flags & 0x40 != 0).then_some(true),
        ..TextOptions::default()
    };
    let ncuts = (data[2] % 32) as usize;
    if data.len() < 3 + 2 * ncuts {
        return;
    }
    let text = &data[3 + 2 * ncuts..];
    let mut cuts: Vec<usize> = data[3..3 + 2 * ncuts]
        .chunks_exact(2)
        .map(|c| u16::from_le_bytes([c[0], c[1]]) as usize % (text.len() + 1))
        .collect();
    cuts.push(text.len());
    cuts.sort_unstable();
    cuts.dedup();

    let path = std::env::temp_dir().join(format!("{}-fuzz-growing.csv", std::process::id()));
    std::fs::write(&path, text).unwrap();

    // The growing reader, fed the pieces; then told the file has stopped growing.
    let mut g = GrowingRows::new(&path, &Format::Text, &opts, &[]).unwrap();
    let mut pending: Vec<u8> = Vec::new();
    let mut values: Vec<Vec<f64>> = Vec::new();
    let (mut fed, mut laid_out_at) = (0usize, None::<usize>);
    let mut grown: Result<(), LoadError> = Ok(());
    let mut at = 0;
    let steps = cuts.iter().map(|&c| (c, false)).chain([(text.len(), true)]);
    for (cut, at_end) in steps {
        pending.extend_from_slice(&text[at..cut]);
        fed += cut - at;
        at = cut;
        let before = g.names().is_some();
        match g.decode(&mut pending, at_end) {
            Ok(new) => {
                if values.is_empty() {
                    values = new;
                } else {
                    assert_eq!(values.len(), new.len(), "channels changed");
                    for (all, more) in values.iter_mut().zip(new) {
                        all.extend(more);
                    }
                }
            }
            Err(e) => {
                grown = Err(e);
                if !before {
                    laid_out_at = Some(fed);
                }
                break;
            }
        }
        assert!(
            values.iter().all(|c| c.len() == values[0].len()),
            "ragged channels"
        );
        if !before && g.names().is_some() {
            laid_out_at = Some(fed);
        }
    }
    // Bytes through the last newline: the whole lines.
    let whole = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    // Every whole line was there when the layout (and the first survey of the times) was
    // made: the growing reader then judged the times as the batch reader does.
    let single = laid_out_at.is_some_and(|at| at >= whole);
    let newlines = text.iter().filter(|&&b| b == b'\n').count() as u64;

    let batch = load_whole_lines(&path, &opts, &[]);
    let show = || {
        format!(
            "cuts {cuts:?}, options {opts:?}\n growing: {grown:?} names {:?}\n batch: {batch:?}",
            g.names()
        )
    };
    match (&grown, &batch) {
        (Ok(()), Ok(t)) => {
            let names: Vec<&str> = t.columns.iter().map(|c| c.name.as_str()).collect();
            let gnames: Vec<&str> = g
                .names()
                .unwrap_or_else(|| panic!("no layout, batch read rows: {}", show()))
                .iter()
                .map(String::as_str)
                .collect();
            assert_eq!(names, gnames, "{}", show());
            if !values.is_empty() {
                assert_eq!(values.len(), t.columns.len(), "{}", show());
                for (a, c) in values.iter().zip(&t.columns) {
                    let a: Vec<u64> = a.iter().map(|v| v.to_bits()).collect();
                    let b: Vec<u64> = c.values.iter().map(|v| v.to_bits()).collect();
                    assert_eq!(a, b, "values of '{}': {}", c.name, show());
                }
            } else {
                assert!(t.columns.is_empty(), "{}", show());
            }
            if single || !opts.ignore_gaps {
                assert_eq!(
                    g.time_interval_s().map(f64::to_bits),
                    t.dt_s.map(f64::to_bits),
                    "interval: {:?} vs {:?}: {}",
                    g.time_interval_s(),
                    t.dt_s,
                    show()
                );
            }
        }
        (Ok(()), Err(LoadError::Empty { .. })) => {
            assert!(g.names().is_none(), "{}", show());
        }
        (Ok(()), Err(LoadError::NoRows { .. })) => {
            assert!(g.names().is_some(), "{}", show());
            assert!(values.iter().all(Vec::is_empty), "{}", show());
            assert!(g.time_interval_s().is_none(), "{}", show());
        }
        (Ok(()), Err(b)) => {
            assert!(
                is_time(b) && !single && !backwards(b),
                "the batch read fails, the growing one does not: {}",
                show()
            );
        }
        (Err(e), Ok(_)) => {
            let tail_too_long =
                matches!(e, LoadError::LineTooLong { line, .. } if *line > newlines);
            assert!(
                (is_time(e) && !single && !backwards(e)) || tail_too_long,
                "the growing read fails, the batch one does not: {}",
                show()
            );
        }
        (Err(e), Err(b)) => {
            let tail_too_long =
                matches!(e, LoadError::LineTooLong { line, .. } if *line > newlines);
            assert!(
                e.to_string() == b.to_string()
                    || ((is_time(e) || is_time(b)) && !single)
                    || tail_too_long,
                "different errors: {}",
                show()
            );
        }
    }
    let _ = std::fs::remove_file(&path);
});
