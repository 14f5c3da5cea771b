//! Any bytes as a unit file (TOML): a unit or a typed error naming what is wrong.
#![no_main]

use allan_core::unit::parse_unit;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(u) = parse_unit(text, std::path::Path::new("/tmp/fuzz/unit.toml"))
    {
        assert!(!u.channels.is_empty());
        assert!(
            u.channels
                .iter()
                .all(|c| c.scale.is_finite() && c.scale != 0.0)
        );
    }
});
