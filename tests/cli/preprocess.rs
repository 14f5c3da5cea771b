//! `analyze` with the preprocessing flags: the JSON says what was done, the curve is the
//! engine's on the preprocessed rate, the input file is not touched, and bad parameters
//! fail with a clear error.

use allan_core::preprocess::{Detrend, Outliers, Prepared, Preprocess, Run, Span, preprocess};
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{AnalysisOptions, SampleKind, analyze_samples};
use sha2::{Digest, Sha256};

use crate::common::cli::{run, run_ok};

const DT: f64 = 0.01;
const SPIKES: [usize; 3] = [20_000, 33_333, 70_001];

/// A rate run (u/s) with a drift and three spikes, written as a one-column CSV.
fn write_run(dir: &std::path::Path) -> (std::path::PathBuf, Vec<f64>) {
    let spec = NoiseSpec {
        n: 1e-3,
        b: 1e-4,
        ..NoiseSpec::default()
    };
    let mut rate: Vec<f64> = simulate(&spec, DT, 100_000, 9)
        .iter()
        .enumerate()
        .map(|(i, inc)| inc / DT + 2e-6 * i as f64 * DT)
        .collect();
    for &i in &SPIKES {
        rate[i] += 1.0;
    }
    let mut text = String::from("gz\n");
    for r in &rate {
        text.push_str(&format!("{r:e}\n"));
    }
    let path = dir.join("run.csv");
    std::fs::write(&path, text).unwrap();
    // What the file holds, as the reader gives it back.
    let read: Vec<f64> = std::fs::read_to_string(&path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.parse().unwrap())
        .collect();
    (path, read)
}

fn hash(path: &std::path::Path) -> Vec<u8> {
    Sha256::digest(std::fs::read(path).unwrap()).to_vec()
}

#[test]
fn analyze_preprocesses_logs_and_leaves_the_file_alone() {
    let dir = tempfile::tempdir().unwrap();
    let (path, rate) = write_run(dir.path());
    let before = hash(&path);
    let file = path.to_str().unwrap();
    let flags = [
        "--trim-start",
        "100s",
        "--outliers",
        "mad:6",
        "--detrend",
        "linear",
        "--average",
        "2",
    ];
    let mut args = vec!["analyze", file, "--dt", "0.01", "--input", "rate"];
    args.extend(flags);
    args.extend(["--format", "json"]);
    let json: serde_json::Value = serde_json::from_str(&run_ok(&args)).unwrap();
    assert_eq!(hash(&path), before, "the input file is unchanged");
    let ch = &json["channels"][0];
    let p = &ch["preprocess"];
    assert_eq!(p["samples_in"], 100_000);
    assert_eq!(p["samples_read"], 100_000);
    assert_eq!(
        (p["input_in"].as_str(), p["dt_in"].as_f64()),
        (Some("rate"), Some(0.01))
    );
    assert_eq!(p["detrend"]["coefficient_units"][1], "u/s per s");
    assert_eq!(p["trim_start_s"], 100.0);
    assert!(p.get("trim_end_s").is_none(), "only the steps applied");
    assert_eq!(p["outliers"]["count"], 3);
    let positions: Vec<usize> = serde_json::from_value(p["outliers"]["positions"].clone()).unwrap();
    assert_eq!(positions, SPIKES.to_vec());
    assert_eq!(p["detrend"]["kind"], "linear");
    let drift = p["detrend"]["coefficients"][1].as_f64().unwrap();
    assert!((drift / 2e-6 - 1.0).abs() < 0.2, "drift {drift}");
    assert_eq!(p["average"]["factor"], 2);
    assert_eq!(p["samples_out"], 45_000);
    assert_eq!(ch["samples"], 45_000);
    assert_eq!(ch["input"], "rate");
    assert!((ch["dt"].as_f64().unwrap() - 0.02).abs() < 1e-15);
    // The curve is the engine's on the same steps.
    let steps = Preprocess {
        trim_start: Some(Span::Seconds(100.0)),
        outliers: Some(Outliers::new(6.0, Outliers::WINDOW).unwrap()),
        detrend: Some(Detrend::Linear),
        average: Some(2),
        ..Preprocess::default()
    };
    let Prepared {
        rate: r,
        dt_s: dt,
        log: _,
        ..
    } = preprocess(Run::plain(rate, DT), &steps).unwrap();
    let want = analyze_samples(r, dt, SampleKind::Rate, 1.0, &AnalysisOptions::default()).unwrap();
    let avar: Vec<f64> = serde_json::from_value(ch["avar"].clone()).unwrap();
    // To the last bits serde_json's float reading keeps (it may round off by one unit).
    assert_eq!(avar.len(), want.points.len());
    for (a, p) in avar.iter().zip(&want.points) {
        assert!((a / p.avar - 1.0).abs() < 1e-14, "{a} vs {}", p.avar);
    }
    // Without the flags there is no preprocess block.
    let plain = run_ok(&[
        "analyze", file, "--dt", "0.01", "--input", "rate", "--format", "json",
    ]);
    let plain: serde_json::Value = serde_json::from_str(&plain).unwrap();
    assert!(plain["channels"][0].get("preprocess").is_none());
}

#[test]
fn bad_preprocessing_parameters_fail_clearly() {
    let dir = tempfile::tempdir().unwrap();
    let (path, _) = write_run(dir.path());
    let file = path.to_str().unwrap();
    let cases: [(&[&str], &str); 5] = [
        (&["--trim-start", "600"], "is not a length"),
        (&["--trim-start", "1h"], "leaves fewer than 2"),
        (&["--outliers", "mad:0"], "must be a number > 0"),
        (&["--average", "0"], "at least 1"),
        (&["--average", "60000"], "at least 2 are needed"),
    ];
    for (flags, wanted) in cases {
        let mut args = vec!["analyze", file, "--dt", "0.01", "--input", "rate"];
        args.extend(flags);
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{flags:?} succeeded");
        assert!(err.contains(wanted), "{flags:?}: {err}");
        if wanted.contains("fewer") {
            assert!(err.contains("run.csv") && err.contains("'gz'"), "{err}");
        }
    }
}
