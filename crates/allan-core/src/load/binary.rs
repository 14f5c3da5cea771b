//! Raw binary dumps: interleaved samples of `channels` channels, one type and byte order,
//! after a header of `header_bytes` to skip. Written `TYPE:CHANNELS[:HEADER]`, e.g.
//! `i32le:8` or `f64be:3:128`.

use std::io::Read;
use std::path::Path;
use std::str::FromStr;

use super::error::{LoadError, no_column};
use super::memory::{ROOM_EVERY, check_room};
use super::stream::{io_error, open};
use super::types::{Column, Progress, Table, select};
use crate::series::F64_EXACT_INT;

/// Type of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampleType {
    /// Signed 16-bit integer (`i16`), read as its count value.
    I16,
    /// Signed 32-bit integer (`i32`), read as its count value.
    I32,
    /// Signed 64-bit integer (`i64`); counts beyond 2^53 do not convert to `f64` exactly.
    I64,
    /// IEEE 754 single precision (`f32`).
    F32,
    /// IEEE 754 double precision (`f64`).
    F64,
}

impl SampleType {
    /// Bytes per sample: 2, 4 or 8.
    pub fn size(self) -> usize {
        match self {
            Self::I16 => 2,
            Self::I32 | Self::F32 => 4,
            Self::I64 | Self::F64 => 8,
        }
    }
}

/// Layout of a binary file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BinaryFormat {
    /// The type every sample has.
    pub sample: SampleType,
    /// Byte order of the samples: `true` little-endian (`le`), `false` big-endian (`be`).
    pub little_endian: bool,
    /// Interleaved channels per record (one sample of each per record).
    pub channels: usize,
    /// Bytes skipped at the start of the file before the first record (0 when not written).
    pub header_bytes: u64,
}

impl std::fmt::Display for BinaryFormat {
    /// As [`FromStr`] reads it: `i32le:8:0`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let t = match self.sample {
            SampleType::I16 => "i16",
            SampleType::I32 => "i32",
            SampleType::I64 => "i64",
            SampleType::F32 => "f32",
            SampleType::F64 => "f64",
        };
        let e = if self.little_endian { "le" } else { "be" };
        write!(f, "{t}{e}:{}:{}", self.channels, self.header_bytes)
    }
}

impl FromStr for BinaryFormat {
    type Err = crate::ParseError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let error = |message| crate::ParseError::new(crate::Parsed::BinaryFormat, s, message);
        let bad = || {
            error(format!(
                "'{s}' is not a binary layout: write TYPE:CHANNELS[:HEADER_BYTES] with TYPE one of i16le i32le i64le f32le f64le (or ..be), e.g. i32le:8:0"
            ))
        };
        let parts: Vec<&str> = s.trim().split(':').collect();
        if !(2..=3).contains(&parts.len()) {
            return Err(bad());
        }
        let t = parts[0].to_ascii_lowercase();
        let (name, little_endian) = if let Some(n) = t.strip_suffix("le") {
            (n, true)
        } else if let Some(n) = t.strip_suffix("be") {
            (n, false)
        } else {
            return Err(bad());
        };
        let sample = match name {
            "i16" => SampleType::I16,
            "i32" => SampleType::I32,
            "i64" => SampleType::I64,
            "f32" => SampleType::F32,
            "f64" => SampleType::F64,
            _ => return Err(bad()),
        };
        let channels: usize = parts[1].parse().map_err(|_| bad())?;
        if channels == 0 || channels > 4096 {
            return Err(error(format!(
                "'{s}': the number of channels must be between 1 and 4096"
            )));
        }
        let header_bytes: u64 = parts
            .get(2)
            .map_or(Ok(0), |h| h.parse().map_err(|_| bad()))?;
        Ok(Self {
            sample,
            little_endian,
            channels,
            header_bytes,
        })
    }
}

pub(super) fn decode(b: &[u8], t: SampleType, le: bool) -> f64 {
    macro_rules! get {
        ($ty:ty, $n:expr) => {{
            let a: [u8; $n] = b.try_into().unwrap();
            (if le {
                <$ty>::from_le_bytes(a)
            } else {
                <$ty>::from_be_bytes(a)
            }) as f64
        }};
    }
    match t {
        SampleType::I16 => get!(i16, 2),
        SampleType::I32 => get!(i32, 4),
        SampleType::I64 => {
            let a: [u8; 8] = b.try_into().unwrap();
            let v = if le {
                i64::from_le_bytes(a)
            } else {
                i64::from_be_bytes(a)
            };
            if v.unsigned_abs() as f64 > F64_EXACT_INT {
                f64::NAN
            } else {
                v as f64
            }
        }
        SampleType::F32 => get!(f32, 4),
        SampleType::F64 => get!(f64, 8),
    }
}

pub(super) fn read(
    path: &Path,
    f: &BinaryFormat,
    columns: &[String],
    progress: Option<&Progress<'_>>,
) -> Result<Table, LoadError> {
    let pb = || path.to_path_buf();
    let header: Vec<String> = (1..=f.channels).map(|i| format!("ch{i}")).collect();
    let chosen = select(&header, columns).map_err(no_column(path, &header))?;
    let mut reader = open(path, progress)?;
    let mut skip = vec![0u8; f.header_bytes.min(1 << 20) as usize];
    let mut left = f.header_bytes;
    while left > 0 {
        let n = (left as usize).min(skip.len());
        reader
            .read_exact(&mut skip[..n])
            .map_err(|e| match e.kind() {
                std::io::ErrorKind::UnexpectedEof => LoadError::Binary {
                    path: pb(),
                    message: format!(
                        "the file is shorter than its {}-byte header",
                        f.header_bytes
                    ),
                },
                _ => io_error(path, e),
            })?;
        left -= n as u64;
    }
    let size = f.sample.size();
    let record = size * f.channels;
    // A plain file's records are known from its size: room is checked and each channel
    // allocated once. A compressed file's grow as they come, and the values so far are
    // checked against the memory available every ROOM_EVERY records (a gzip bomb of zeros
    // is a valid recording of any length).
    let gz = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gz"));
    let expected = if gz {
        0
    } else {
        std::fs::metadata(path).map_or(0, |m| m.len().saturating_sub(f.header_bytes))
            / record as u64
    };
    check_room(path, expected * chosen.len() as u64)?;
    let mut out: Vec<Column> = chosen
        .iter()
        .map(|&i| Column {
            name: header[i].clone(),
            values: Vec::with_capacity(expected as usize),
        })
        .collect();
    let mut block = vec![0u8; record * 4096];
    let mut filled = 0usize;
    let mut records = 0u64;
    loop {
        let n = reader
            .read(&mut block[filled..])
            .map_err(|e| io_error(path, e))?;
        if n == 0 {
            break;
        }
        filled += n;
        let whole = filled / record * record;
        for rec in block[..whole].chunks_exact(record) {
            for (col, &ch) in out.iter_mut().zip(&chosen) {
                let v = decode(&rec[ch * size..(ch + 1) * size], f.sample, f.little_endian);
                if !v.is_finite() {
                    return Err(LoadError::Binary {
                        path: pb(),
                        message: format!(
                            "record {} (byte {}), channel {}: not a finite number, or an integer beyond 2^53",
                            records + 1,
                            f.header_bytes + records * record as u64 + (ch * size) as u64,
                            ch + 1
                        ),
                    });
                }
                col.values.push(v);
            }
            records += 1;
            if gz && records.is_multiple_of(ROOM_EVERY) {
                check_room(path, records * chosen.len() as u64)?;
            }
        }
        block.copy_within(whole..filled, 0);
        filled -= whole;
    }
    if filled != 0 {
        return Err(LoadError::Binary {
            path: pb(),
            message: format!(
                "the data are not a whole number of {record}-byte records ({records} records and {filled} bytes left over)"
            ),
        });
    }
    if records == 0 {
        return Err(LoadError::Empty { path: pb() });
    }
    Ok(Table {
        path: pb(),
        columns: out,
        dt_s: None,
        time_column: None,
        time_jitter: None,
        notes: Vec::new(),
        topic: None,
        gaps: Vec::new(),
        temperature: None,
    })
}
