//! Any bytes as a binary dump, the layout taken from the first byte: a complete table or
//! a typed error.
#![no_main]

use allan_core::load::{BinaryFormat, Format, TextOptions, load};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&sel, body)) = data.split_first() else {
        return;
    };
    let types = ["i16le", "i32be", "i64le", "f32le", "f64be"];
    let layout = format!(
        "{}:{}:{}",
        types[sel as usize % 5],
        1 + (sel as usize / 5) % 4,
        (sel / 20) % 8
    );
    let f: BinaryFormat = layout.parse().unwrap();
    let path = std::env::temp_dir().join(format!("{}-fuzz-input.bin", std::process::id()));
    std::fs::write(&path, body).unwrap();
    if let Ok(t) = load(
        &path,
        &Format::Binary(f),
        &TextOptions::default(),
        &[],
        None,
    ) {
        let n = t.columns[0].values.len();
        assert!(t.columns.iter().all(|c| c.values.len() == n));
    }
});
