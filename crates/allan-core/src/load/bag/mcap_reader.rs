//! MCAP files, read in one pass in record order through the mcap crate's sans-I/O reader
//! (zstd and lz4 chunks decompressed record by record), with every record's declared
//! lengths checked before the crate parses it.
//!
//! Why the checks: the crate (0.26, through binrw) reserves a string's declared length before
//! reading it, so a record of 100 bytes whose string claims 0xF0000000 bytes asks for
//! 3.75 GiB (found by the bag fuzz target at the top level; inside compressed chunks by the
//! fixture `damaged_lz4_string.mcap`). Records are limited to the file's length, a chunk may
//! claim at most 256 times its compressed length (or 64 MiB) uncompressed, and a string, map
//! or byte field of any record must lie within its record.

use super::containers::{Topic, Visit, deliver, le_u32, le_u64, mmap};
use std::collections::HashMap;
use std::path::Path;

/// An MCAP file: each message to `visit` with its channel's topic and its log time (ns).
pub fn mcap(path: &Path, visit: &mut Visit<'_>) -> Result<(), String> {
    let bytes = mmap(path)?;
    // The crate has panicked on damaged records (found by the bag fuzz target): a panic is
    // caught and reported as damage.
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| records(&bytes, visit)))
        .unwrap_or_else(|_| Err("a damaged MCAP file (its reader failed on a record)".into()))
}

fn records(bytes: &[u8], visit: &mut Visit<'_>) -> Result<(), String> {
    use mcap::records::Record;
    use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
    top_level(bytes)?;
    let options = LinearReaderOptions::default().with_record_length_limit(bytes.len());
    let mut reader = LinearReader::new_with_options(options);
    let mut fed = 0;
    let mut count = 0u64;
    let mut schemas: HashMap<u16, String> = HashMap::new();
    let mut channels: HashMap<u16, Topic> = HashMap::new();
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| format!("a damaged or truncated MCAP file ({e})"))? {
            LinearReadEvent::ReadRequest(want) => {
                let n = want.min(bytes.len() - fed);
                reader.insert(n).copy_from_slice(&bytes[fed..fed + n]);
                reader.notify_read(n);
                fed += n;
            }
            LinearReadEvent::Record { opcode, data } => {
                count += 1;
                if !fields_fit(opcode, data) {
                    return Err(format!(
                        "a damaged MCAP file (record {count}, opcode 0x{opcode:02x}, declares more than it holds)"
                    ));
                }
                let record = mcap::parse_record(opcode, data)
                    .map_err(|e| format!("a damaged MCAP record ({e})"))?;
                match record {
                    Record::Schema { header, .. } => {
                        schemas.insert(header.id, header.name);
                    }
                    Record::Channel(c) => {
                        let topic = Topic {
                            msg_type: schemas.get(&c.schema_id).cloned().unwrap_or_default(),
                            ros1: c.message_encoding == "ros1",
                            name: c.topic,
                        };
                        channels.insert(c.id, topic);
                    }
                    Record::Message { header, data } => {
                        let (id, t) = (header.channel_id, header.log_time);
                        deliver(&channels, "channel", id, t, &data, visit)?;
                    }
                    _ => {}
                }
            }
        }
    }
    Ok(())
}

/// One field of a record, in the order the MCAP specification lays them out.
#[derive(Clone, Copy)]
enum Field {
    /// Fixed-size integers, this many bytes.
    Fixed(usize),
    /// A string: u32 length, bytes.
    Str,
    /// A map of strings to strings: u32 byte length, then (string, string) pairs.
    StrMap,
    /// A block the crate reads item by item (an integer map): u32 byte length, bytes.
    Block,
}

/// The fields of each record that declares lengths (MCAP specification, "Records"); the
/// lengths after the last listed field (schema data, attachment data) the crate checks itself.
fn layout(opcode: u8) -> &'static [Field] {
    use Field::{Block, Fixed, Str, StrMap};
    match opcode {
        0x01 => &[Str, Str],                        // header: profile, library
        0x03 => &[Fixed(2), Str, Str],              // schema: id, name, encoding
        0x04 => &[Fixed(4), Str, Str, StrMap],      // channel: ids, topic, encoding, metadata
        0x06 => &[Fixed(28), Str],                  // chunk: times, sizes, crc, compression
        0x08 => &[Fixed(32), Block, Fixed(8), Str], // chunk index: ..., compression
        0x09 => &[Fixed(16), Str, Str, Fixed(12)],  // attachment: ..., data length, crc
        0x0A => &[Fixed(40), Str, Str],             // attachment index
        0x0B => &[Fixed(42), Block],                // statistics: counts, channel counts
        0x0C => &[Str, StrMap],                     // metadata: name, map
        0x0D => &[Fixed(16), Str],                  // metadata index: offset, length, name
        _ => &[],
    }
}

/// The end of a length-prefixed field at `at` when it lies within `body`.
fn prefixed(body: &[u8], at: usize) -> Option<usize> {
    let end = at.checked_add(4)?.checked_add(le_u32(body, at)?)?;
    (end <= body.len()).then_some(end)
}

/// Whether every length the record `opcode` declares lies within its `body`.
fn fields_fit(opcode: u8, body: &[u8]) -> bool {
    let mut at = 0;
    for field in layout(opcode) {
        let next = match *field {
            Field::Fixed(n) => Some(at + n).filter(|&e| e <= body.len()),
            Field::Str | Field::Block => prefixed(body, at),
            Field::StrMap => prefixed(body, at).filter(|&end| {
                let mut p = at + 4;
                while p < end {
                    match prefixed(body, p).and_then(|k| prefixed(body, k)) {
                        Some(e) if e <= end => p = e,
                        _ => return false,
                    }
                }
                true
            }),
        };
        match next {
            Some(e) => at = e,
            None => return false,
        }
    }
    true
}

/// The file's own records walked before reading: each lies within the file, declares no more
/// than it holds, and a chunk claims at most 256 times its compressed length (or 64 MiB)
/// uncompressed (the reader stops a chunk at its claim, so this bounds what it inflates).
/// Errors name the record's byte offset.
fn top_level(bytes: &[u8]) -> Result<(), String> {
    let mut i = 8; // after the magic
    while let (Some(&op), Some(len)) = (bytes.get(i), le_u64(bytes, i + 1)) {
        let Some(body) = usize::try_from(len)
            .ok()
            .and_then(|l| bytes.get(i + 9..(i + 9).checked_add(l)?))
        else {
            return Err(format!(
                "a truncated or damaged MCAP file (record 0x{op:02x} at byte {i} declares {len} bytes)"
            ));
        };
        let claim_ok = op != 0x06
            || le_u64(body, 16).is_some_and(|c| c <= (256 * body.len() as u64).max(64 << 20));
        if !(fields_fit(op, body) && claim_ok) {
            return Err(format!(
                "a damaged MCAP file (record 0x{op:02x} at byte {i} declares more than it holds)"
            ));
        }
        if op == 0x02 {
            break; // the footer
        }
        i += 9 + body.len();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::fields_fit;

    fn string(s: &str, declared: Option<u32>) -> Vec<u8> {
        let mut b = declared.unwrap_or(s.len() as u32).to_le_bytes().to_vec();
        b.extend_from_slice(s.as_bytes());
        b
    }

    /// A channel record body (MCAP specification): ids, topic, encoding, metadata map.
    fn channel(key_declared: Option<u32>, map_declared: Option<u32>) -> Vec<u8> {
        let mut map = string("frame", key_declared);
        map.extend(string("imu_link", None));
        let mut b = vec![1, 0, 1, 0];
        b.extend(string("/imu0", None));
        b.extend(string("cdr", None));
        b.extend(map_declared.unwrap_or(map.len() as u32).to_le_bytes());
        b.extend(map);
        b
    }

    #[test]
    fn declared_lengths_must_lie_within_the_record() {
        assert!(fields_fit(0x04, &channel(None, None)));
        // A key declaring 4 GB inside a sound map, a map longer than the record, a record cut
        // inside its fixed fields.
        assert!(!fields_fit(0x04, &channel(Some(u32::MAX), None)));
        assert!(!fields_fit(0x04, &channel(None, Some(1 << 30))));
        assert!(!fields_fit(0x04, &channel(None, None)[..3]));
        // A key running past the end of its map, though not of the record: refused too.
        let mut b = channel(Some(9), None);
        b.extend([0; 16]);
        assert!(!fields_fit(0x04, &b));
        // Records without declared lengths.
        assert!(fields_fit(0x05, &[0; 3]));
    }
}
