//! Property tests: whatever bytes a file holds, the loaders return a table or a typed error,
//! never panic; and a table they return is complete (every channel as long as the others).

use allan_core::load::{BinaryFormat, Format, TextOptions, load};
use proptest::prelude::*;

fn check_text(bytes: &[u8], name: &str) {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join(name);
    std::fs::write(&p, bytes).unwrap();
    if let Ok(t) = load(&p, &Format::Text, &TextOptions::default(), &[], None) {
        let n = t.columns.first().map_or(0, |c| c.values.len());
        assert!(
            t.columns
                .iter()
                .all(|c| c.values.len() == n && c.values.iter().all(|v| v.is_finite()))
        );
    }
}

/// Text made of the characters bench files are made of, so that most cases get past the
/// first line.
fn texty() -> impl Strategy<Value = Vec<u8>> {
    proptest::collection::vec(
        prop_oneof![
            Just(b'0'),
            Just(b'1'),
            Just(b'7'),
            Just(b'9'),
            Just(b'-'),
            Just(b'.'),
            Just(b','),
            Just(b';'),
            Just(b'\t'),
            Just(b' '),
            Just(b'\n'),
            Just(b'\r'),
            Just(b'#'),
            Just(b'e'),
            Just(b'"'),
            Just(b't'),
            Just(b'x'),
            any::<u8>(),
        ],
        0..400,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn any_bytes_as_text(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        check_text(&bytes, "any.csv");
    }

    #[test]
    fn text_like_bytes(bytes in texty()) {
        check_text(&bytes, "texty.csv");
    }

    #[test]
    fn any_bytes_as_gzip(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        let mut gz = vec![0x1f, 0x8b, 8, 0];
        gz.extend(bytes);
        check_text(&gz, "junk.csv.gz");
    }

    #[test]
    fn any_bytes_as_binary(
        bytes in proptest::collection::vec(any::<u8>(), 0..300),
        ty in prop_oneof![Just("i16le"), Just("i32be"), Just("i64le"), Just("f32le"), Just("f64be")],
        channels in 1usize..5,
        header in 0u64..40,
    ) {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("any.bin");
        std::fs::write(&p, &bytes).unwrap();
        let f: BinaryFormat = format!("{ty}:{channels}:{header}").parse().unwrap();
        if let Ok(t) = load(&p, &Format::Binary(f), &TextOptions::default(), &[], None) {
            let n = t.columns[0].values.len();
            prop_assert!(t.columns.iter().all(|c| c.values.len() == n));
            prop_assert_eq!(n as u64 * (channels * f.sample.size()) as u64 + header, bytes.len() as u64);
        }
    }
}
