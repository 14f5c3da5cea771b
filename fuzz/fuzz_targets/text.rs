//! Any bytes, as a text file (plain or gzip by the first byte): a table or a typed error.
#![no_main]

use allan_core::load::{Format, TextOptions, load};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir();
    let name = if data.first() == Some(&0x1f) {
        "fuzz-input.csv.gz"
    } else {
        "fuzz-input.csv"
    };
    let path = dir.join(format!("{}-{name}", std::process::id()));
    std::fs::write(&path, data).unwrap();
    if let Ok(t) = load(&path, &Format::Text, &TextOptions::default(), &[], None) {
        let n = t.columns.first().map_or(0, |c| c.values.len());
        assert!(t.columns.iter().all(|c| c.values.len() == n));
    }
});
