//! The loaders on every layout they accept and every kind of bad input, with the messages
//! asserted; round trips through text, gzip and binary.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use allan_core::load::{BinaryFormat, Delimiter, Format, LoadError, Progress, TextOptions, load};
use allan_core::sim::{NoiseSpec, quantize, simulate};

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn text(path: &Path) -> Result<allan_core::load::Table, LoadError> {
    load(path, &Format::Text, &TextOptions::default(), &[], None)
}

fn err(path: &Path) -> String {
    text(path).unwrap_err().to_string()
}

#[test]
fn russian_locale_export() {
    let d = tempfile::tempdir().unwrap();
    let p = write(
        d.path(),
        "run.csv",
        "\u{feff}# bench export\r\nTime;Gx;Ax\r\n0,000;12;-3,5\r\n0,004;13;-3,25\r\n# pause marker\r\n0,008;11;-3,75\r\n".as_bytes(),
    );
    let t = text(&p).unwrap();
    assert_eq!(t.time_column.as_deref(), Some("Time"));
    assert!((t.dt_s.unwrap() - 0.004).abs() < 1e-15);
    assert_eq!(t.columns.len(), 2);
    assert_eq!(t.columns[0].name, "Gx");
    assert_eq!(t.columns[0].values, vec![12.0, 13.0, 11.0]);
    assert_eq!(t.columns[1].values, vec![-3.5, -3.25, -3.75]);
}

#[test]
fn whitespace_tab_and_headerless_files() {
    let d = tempfile::tempdir().unwrap();
    let p = write(d.path(), "a.txt", b"  1   2.5\n 3\t  4.5\n");
    let t = text(&p).unwrap();
    assert_eq!(t.columns[0].name, "column 1");
    assert_eq!(t.columns[1].values, vec![2.5, 4.5]);
    let p = write(d.path(), "b.tsv", b"gx\tgy\n1\t2\n3\t4\n");
    let t = text(&p).unwrap();
    assert_eq!(t.columns[1].name, "gy");
    assert_eq!(t.columns[1].values, vec![2.0, 4.0]);
    // Spaces between fields, decimal commas in them.
    let p = write(d.path(), "d.txt", b"0,004  12  -3,5\n0,008  13  -3,25\n");
    let t = text(&p).unwrap();
    assert_eq!(t.columns[2].values, vec![-3.5, -3.25]);
    // Explicit options override detection.
    let opts = TextOptions {
        delimiter: Some(Delimiter::Comma),
        header: Some(false),
        ..Default::default()
    };
    let p = write(d.path(), "c.csv", b"1,2\n3,4\n");
    let t = load(&p, &Format::Text, &opts, &["2".into()], None).unwrap();
    assert_eq!(t.columns[0].values, vec![2.0, 4.0]);
}

#[test]
fn time_column_checks() {
    let d = tempfile::tempdir().unwrap();
    let p = write(
        d.path(),
        "gap.csv",
        b"t,x\n0.0,1\n0.1,2\n0.2,3\n0.5,4\n0.6,5\n",
    );
    assert_eq!(
        err(&p),
        format!(
            "{}: line 5: a gap in the time: 0.5 s after 0.2 s, where the sample interval is 0.1 s (split or fill the gaps, or ignore them, to read on)",
            p.display()
        )
    );
    let opts = TextOptions {
        ignore_gaps: true,
        ..Default::default()
    };
    let t = load(&p, &Format::Text, &opts, &[], None).unwrap();
    assert!((t.dt_s.unwrap() - 0.1).abs() < 1e-12);
    let p = write(d.path(), "back.csv", b"time,x\n0.0,1\n0.1,2\n0.05,3\n");
    assert!(
        err(&p).contains("line 4: the time does not increase: 0.05 s after 0.1 s"),
        "{}",
        err(&p)
    );
    let p = write(
        d.path(),
        "jitter.csv",
        b"time,x\n0.0,1\n0.101,2\n0.2,3\n0.3,4\n",
    );
    let t = text(&p).unwrap();
    assert!(
        (t.time_jitter.unwrap() - 0.01).abs() < 1e-9,
        "{:?}",
        t.time_jitter
    );
}

#[test]
fn bad_text_input_is_an_error_naming_file_line_and_column() {
    let d = tempfile::tempdir().unwrap();
    let cases: [(&str, &[u8], &str); 7] = [
        ("empty.csv", b"", "the file is empty"),
        (
            "comments.csv",
            b"# only\n\n# comments\n",
            "the file is empty",
        ),
        (
            "header.csv",
            b"gx,gy\n",
            "the file has a header but no data rows",
        ),
        (
            "nan.csv",
            b"gx,gy\n1,2\n3,2x\n",
            "line 3, column 2 ('gy'): '2x' is not a number",
        ),
        (
            "ragged.csv",
            b"gx,gy\n1,2\n3\n",
            "line 3 has 1 fields, expected 2",
        ),
        (
            "inf.csv",
            b"gx\n1\ninf\n",
            "line 3, column 1 ('gx'): inf is not a finite number",
        ),
        (
            "junk.csv",
            b"gx\n1\n\xff\xfe\x00\x01\n",
            "line 3: not text (invalid UTF-8)",
        ),
    ];
    for (name, bytes, want) in cases {
        let p = write(d.path(), name, bytes);
        let e = err(&p);
        assert!(e.starts_with(&p.display().to_string()), "{e}");
        assert!(e.contains(want), "{name}: {e}");
    }
    assert!(err(d.path()).ends_with("is a directory, not a file"));
    let gone = d.path().join("vanished.csv");
    assert!(err(&gone).contains("vanished.csv"));
    let p = write(d.path(), "cols.csv", b"gx,gy\n1,2\n");
    let e = load(
        &p,
        &Format::Text,
        &TextOptions::default(),
        &["az".into()],
        None,
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .ends_with("no column 'az' (the file has: gx, gy)"),
        "{e}"
    );
}

fn sample_codes() -> Vec<Vec<i64>> {
    let spec = NoiseSpec {
        q: 0.1,
        n: 1.0,
        b: 0.3,
        k: 0.01,
        r: 0.0,
    };
    (0..3u64)
        .map(|s| quantize(&simulate(&spec, 0.004, 5000, s), 0.05, s))
        .collect()
}

#[test]
fn round_trip_text_gzip_and_binary() {
    let d = tempfile::tempdir().unwrap();
    let codes = sample_codes();
    let mut csv = String::from("time,gx,gy,gz\n");
    for (i, ((a, b), c)) in codes[0].iter().zip(&codes[1]).zip(&codes[2]).enumerate() {
        csv.push_str(&format!("{},{a},{b},{c}\n", i as f64 * 0.004));
    }
    let plain = write(d.path(), "run.csv", csv.as_bytes());
    let gz_path = d.path().join("run.csv.gz");
    let mut gz = flate2::write::GzEncoder::new(
        std::fs::File::create(&gz_path).unwrap(),
        flate2::Compression::fast(),
    );
    gz.write_all(csv.as_bytes()).unwrap();
    gz.finish().unwrap();
    let mut bin = vec![0u8; 16]; // a 16-byte header
    for i in 0..codes[0].len() {
        for c in &codes {
            bin.extend_from_slice(&(c[i] as i32).to_le_bytes());
        }
    }
    let bin_path = write(d.path(), "run.bin", &bin);
    let want: Vec<Vec<f64>> = codes
        .iter()
        .map(|c| c.iter().map(|&v| v as f64).collect())
        .collect();
    for p in [&plain, &gz_path] {
        let t = text(p).unwrap();
        assert!((t.dt_s.unwrap() - 0.004).abs() < 1e-12);
        let got: Vec<Vec<f64>> = t.columns.into_iter().map(|c| c.values).collect();
        assert_eq!(got, want, "{}", p.display());
    }
    let f: BinaryFormat = "i32le:3:16".parse().unwrap();
    let t = load(
        &bin_path,
        &Format::Binary(f),
        &TextOptions::default(),
        &[],
        None,
    )
    .unwrap();
    let got: Vec<Vec<f64>> = t.columns.into_iter().map(|c| c.values).collect();
    assert_eq!(got, want);
}

#[test]
fn binary_layouts_and_errors() {
    let d = tempfile::tempdir().unwrap();
    let vals = [1.5f64, -2.25, 1e300, 7.0];
    let be: Vec<u8> = vals.iter().flat_map(|v| v.to_be_bytes()).collect();
    let p = write(d.path(), "be.bin", &be);
    let f: BinaryFormat = "f64be:2".parse().unwrap();
    let t = load(
        &p,
        &Format::Binary(f),
        &TextOptions::default(),
        &["ch2".into()],
        None,
    )
    .unwrap();
    assert_eq!(t.columns[0].values, vec![-2.25, 7.0]);
    let p = write(d.path(), "short.bin", &be[..30]);
    let e = load(&p, &Format::Binary(f), &TextOptions::default(), &[], None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("not a whole number of 16-byte records (1 records and 14 bytes left over)"),
        "{e}"
    );
    let nan: Vec<u8> = [1.0f32, f32::NAN]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let p = write(d.path(), "nan.bin", &nan);
    let e = load(
        &p,
        &Format::Binary("f32le:1".parse().unwrap()),
        &TextOptions::default(),
        &[],
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("record 2 (byte 4), channel 1: not a finite number"),
        "{e}"
    );
    let e = load(
        &p,
        &Format::Binary("i16le:1:100".parse().unwrap()),
        &TextOptions::default(),
        &[],
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("shorter than its 100-byte header"), "{e}");
    for bad in ["i24le:2", "i32:2", "i32le:0", "i32le", "i32le:2:x"] {
        assert!(bad.parse::<BinaryFormat>().is_err(), "{bad}");
    }
}

#[test]
fn progress_is_reported_and_cancel_stops_the_load() {
    let d = tempfile::tempdir().unwrap();
    let mut csv = String::from("x\n");
    for i in 0..400_000 {
        csv.push_str(&format!("{}\n", i % 97));
    }
    let p = write(d.path(), "big.csv", csv.as_bytes());
    let seen = AtomicU64::new(0);
    let cancel = AtomicBool::new(false);
    let report = |read: u64, total: u64| {
        assert!(read <= total);
        seen.store(read, Ordering::Relaxed);
    };
    let progress = Progress {
        report: &report,
        cancel: &cancel,
    };
    let t = load(
        &p,
        &Format::Text,
        &TextOptions::default(),
        &[],
        Some(&progress),
    )
    .unwrap();
    assert_eq!(t.columns[0].values.len(), 400_000);
    assert_eq!(seen.load(Ordering::Relaxed), csv.len() as u64);
    cancel.store(true, Ordering::Relaxed);
    let e = load(
        &p,
        &Format::Text,
        &TextOptions::default(),
        &[],
        Some(&progress),
    )
    .unwrap_err();
    assert!(matches!(e, LoadError::Cancelled { .. }), "{e}");
}

#[test]
fn parallel_parse_of_a_large_file_gives_its_numbers_and_counts_lines() {
    let d = tempfile::tempdir().unwrap();
    let mut csv = String::from("# header comment\ntime;a;b\n");
    let rows = 400_000;
    for i in 0..rows {
        if i % 1000 == 7 {
            csv.push_str("# marker\n\n");
        }
        csv.push_str(&format!(
            "{};{};{}\r\n",
            format!("{:.3}", i as f64 * 0.01).replace('.', ","),
            i % 101,
            -(i as i64 % 37)
        ));
    }
    assert!(csv.len() > 5 << 20, "large enough for the parallel path");
    let plain = write(d.path(), "big.csv", csv.as_bytes());
    let gz_path = d.path().join("big.csv.gz");
    let mut gz = flate2::write::GzEncoder::new(
        std::fs::File::create(&gz_path).unwrap(),
        flate2::Compression::fast(),
    );
    gz.write_all(csv.as_bytes()).unwrap();
    gz.finish().unwrap();
    let last = AtomicU64::new(0);
    let (report, cancel) = (
        |read: u64, total: u64| last.store(read * 1000 / total, Ordering::Relaxed),
        AtomicBool::new(false),
    );
    let progress = Progress {
        report: &report,
        cancel: &cancel,
    };
    let a = load(
        &plain,
        &Format::Text,
        &TextOptions::default(),
        &[],
        Some(&progress),
    )
    .unwrap();
    assert_eq!(
        last.load(Ordering::Relaxed),
        1000,
        "the parse reports its progress up to the end"
    );
    // The plain file (mapped) and the gzip one (decoded as a stream) both parse in
    // blocks; each gives the numbers written.
    let b = text(&gz_path).unwrap();
    let truth: Vec<(f64, f64)> = (0..rows)
        .map(|i| ((i % 101) as f64, -((i as i64 % 37) as f64)))
        .collect();
    for t in [&a, &b] {
        let got: Vec<(f64, f64)> = t.columns[0]
            .values
            .iter()
            .copied()
            .zip(t.columns[1].values.iter().copied())
            .collect();
        assert!(got == truth, "{}", t.path.display());
    }
    assert!((a.dt_s.unwrap() - 0.01).abs() < 1e-9);
    // A bad value near the end: the line number counts every line before it.
    let bad_row = rows - 10;
    let line = 2 + bad_row + 2 * (bad_row / 1000 + usize::from(bad_row % 1000 > 7)) + 1;
    let mut lines: Vec<&str> = csv.split('\n').collect();
    let broken = lines[line - 1].replace(';', ";x");
    lines[line - 1] = &broken;
    let p = write(d.path(), "broken.csv", lines.join("\n").as_bytes());
    let e = err(&p);
    assert!(
        e.contains(&format!("line {line}, column 2 ('a'): 'x")),
        "{e}"
    );
}
