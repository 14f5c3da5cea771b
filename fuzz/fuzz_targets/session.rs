//! Any bytes as a session file: a session whose settings the window can put in force, or
//! an error; never a panic.
#![no_main]

use allan_studio::app::model::session::read_session;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let path = std::env::temp_dir().join(format!("{}-fuzz-session.json", std::process::id()));
    std::fs::write(&path, data).unwrap();
    if let Ok(s) = read_session(&path) {
        let f = &s.settings.fit;
        assert!(f.max_error > 0.0);
        if let Some((lo, hi)) = f.tau_range {
            assert!(lo.is_finite() && hi.is_finite() && lo <= hi);
        }
        assert!(
            s.settings
                .file_dt_s
                .is_none_or(|dt| dt.is_finite() && dt > 0.0)
        );
        assert!(
            s.sources
                .iter()
                .flat_map(|src| &src.files)
                .all(|p| p.is_absolute())
        );
    }
});
