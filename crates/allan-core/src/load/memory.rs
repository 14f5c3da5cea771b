//! Room for a recording: the memory its samples will take, checked against what the
//! system can still give before they are allocated, so that a recording too large for the
//! machine is a clear error instead of the out-of-memory killer.

use std::path::Path;

use super::error::LoadError;

/// Bytes of memory one loaded value takes through the analysis: its `f64` (which the
/// analysis turns into the cumulative sum in place) and room for the `i32` sums of integer
/// codes of the channels analysed at the same time.
const BYTES_PER_VALUE: u64 = 10;

/// The environment variable that caps the memory a load may plan for (bytes), below what
/// the system has: for shared machines, and for testing the check.
pub const LIMIT_VAR: &str = "ALLAN_STUDIO_MEMORY_LIMIT";

/// Lines (text) or records (binary) between two checks of the memory the values of a
/// stream of unknown length (a compressed file read serially) take so far.
pub(super) const ROOM_EVERY: u64 = 1 << 16;

/// Memory the system can still give: `MemAvailable` of `/proc/meminfo` (Linux), capped by
/// [`LIMIT_VAR`]; `None` where neither is known.
pub fn available_bytes() -> Option<u64> {
    let system = std::fs::read_to_string("/proc/meminfo").ok().and_then(|s| {
        s.lines()
            .find_map(|l| l.strip_prefix("MemAvailable:"))
            .and_then(|v| v.trim().strip_suffix("kB"))
            .and_then(|kb| kb.trim().parse::<u64>().ok())
            .map(|kb| kb * 1024)
    });
    let cap = std::env::var(LIMIT_VAR)
        .ok()
        .and_then(|v| v.trim().parse::<u64>().ok());
    match (system, cap) {
        (Some(s), Some(c)) => Some(s.min(c)),
        (s, c) => s.or(c),
    }
}

/// Whether `values` samples of `path` can be loaded and analysed in the memory available.
pub(super) fn check_room(path: &Path, values: u64) -> Result<(), LoadError> {
    let needed_bytes = values.saturating_mul(BYTES_PER_VALUE);
    match available_bytes() {
        Some(available_bytes) if needed_bytes > available_bytes => Err(LoadError::TooLarge {
            path: path.to_path_buf(),
            values,
            needed_bytes,
            available_bytes,
        }),
        _ => Ok(()),
    }
}
