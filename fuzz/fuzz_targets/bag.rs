//! Any bytes as a ROS bag (ROS 1 `.bag`, ROS 2 SQLite `.db3` or `.mcap`, chosen by the first
//! byte): a complete table or a typed error, and the topic listing never panics.
#![no_main]

use allan_core::load::bag::topics;
use allan_core::load::{Format, TextOptions, load};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // The mcap and rosbag crates panic on some damaged records; the loader contains those
    // panics (catch_unwind), so they are not crashes here: only panics raised elsewhere
    // abort. Each one found is still worth a pre-check and a fixture (tests/cli_bounded.rs):
    // with ALLAN_FUZZ_STRICT=1 they abort too, to be found.
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let fuzzer = std::panic::take_hook();
        let strict = std::env::var_os("ALLAN_FUZZ_STRICT").is_some();
        std::panic::set_hook(Box::new(move |info| {
            let file = info.location().map_or("", |l| l.file());
            if strict || !(file.contains("/mcap-") || file.contains("/rosbag-")) {
                fuzzer(info);
            }
        }));
    });
    let Some((&sel, body)) = data.split_first() else {
        return;
    };
    let ext = ["bag", "db3", "mcap"][sel as usize % 3];
    let path = std::env::temp_dir().join(format!("{}-fuzz-input.{ext}", std::process::id()));
    std::fs::write(&path, body).unwrap();
    let _ = topics(&path);
    let format = Format::Bag { topic: None };
    if let Ok(t) = load(&path, &format, &TextOptions::default(), &[], None) {
        let n = t.columns[0].values.len();
        assert!(t.columns.iter().all(|c| c.values.len() == n));
        assert!(
            t.columns
                .iter()
                .flat_map(|c| &c.values)
                .all(|v| v.is_finite())
        );
    }
});
