//! Gaps and a temperature column through the command line: a CSV with a time column that
//! skips 30 s and a `temp` column, analysed with `--gaps split|fill` and `--temp-comp`,
//! against the engine on the values the file holds (and the naive regression of the rate
//! on the temperature); a unit file's `[preprocess]` with a run's own steps in the report.

use allan_core::load::Gap;
use allan_core::preprocess::{GapMode, Preprocess, Run, TempComp, preprocess, rate_gaps};
use allan_core::segments::analyze_segments;
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{AnalysisOptions, SampleKind};
use sha2::{Digest, Sha256};

use crate::common::cli::{run, run_ok};

const DT: f64 = 0.01;
const N: usize = 60_000;
const GAP: (usize, usize) = (40_000, 3_000);

/// Rows `time,gx,temp` of a white rate with a temperature term, rows `GAP.0 ..
/// GAP.0 + GAP.1` left out; the rate and temperature as the file holds them.
fn write_run(
    dir: &std::path::Path,
    name: &str,
    seed: u64,
) -> (std::path::PathBuf, Vec<f64>, Vec<f64>) {
    let white = NoiseSpec {
        n: 1e-3,
        ..NoiseSpec::default()
    };
    let increments = simulate(&white, DT, N, seed);
    let mut text = String::from("time,gx,temp\n");
    for (i, inc) in increments.iter().enumerate() {
        let t = i as f64 * DT;
        let temp = 25.0 + 2.0 * (t * std::f64::consts::TAU / 200.0).sin();
        let gx = inc / DT + 3e-3 * (temp - 25.0);
        if !(GAP.0..GAP.0 + GAP.1).contains(&i) {
            text.push_str(&format!("{t:.2},{gx:.9e},{temp:.4}\n"));
        }
    }
    let path = dir.join(name);
    std::fs::write(&path, &text).unwrap();
    let (mut rate, mut temp) = (Vec::new(), Vec::new());
    for l in text.lines().skip(1) {
        let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        rate.push(f[1]);
        temp.push(f[2]);
    }
    (path, rate, temp)
}

fn hash(path: &std::path::Path) -> Vec<u8> {
    Sha256::digest(std::fs::read(path).unwrap()).to_vec()
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_str(&run_ok(args)).unwrap()
}

#[test]
fn gaps_are_split_or_filled_and_the_temperature_compensated() {
    let dir = tempfile::tempdir().unwrap();
    let (path, rate, temp) = write_run(dir.path(), "run.csv", 4);
    let before = hash(&path);
    let file = path.to_str().unwrap();
    // Without a choice the gap is an error naming the file and line.
    let out = run(&["analyze", file, "--input", "rate"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("run.csv: line 40002: a gap in the time") && err.contains("split or fill"),
        "{err}"
    );
    // Split: the engine's gap-resistant curve of the values the file holds.
    let v = json(&[
        "analyze", file, "--input", "rate", "--gaps", "split", "--format", "json",
    ]);
    let ch = &v["channels"][0];
    let g = &ch["preprocess"]["gaps"];
    assert_eq!(g["mode"], "split");
    assert_eq!(
        (g["count"].as_u64(), g["missing"].as_u64()),
        (Some(1), Some(3_000))
    );
    assert_eq!(g["segments"], 2);
    let gaps = rate_gaps(
        &[Gap {
            row: GAP.0,
            missing: GAP.1,
        }],
        SampleKind::Rate,
    );
    let steps = |mode| Preprocess {
        gaps: Some(mode),
        ..Preprocess::default()
    };
    let engine = |mode, temp_comp| {
        let run = Run {
            rate: rate.clone(),
            dt_s: DT,
            gaps: gaps.clone(),
            temperature: Some(("temp".into(), temp.clone())),
        };
        let p = preprocess(
            run,
            &Preprocess {
                temp_comp,
                ..steps(mode)
            },
        )
        .unwrap();
        analyze_segments(p.rate, &p.segments, p.dt_s, &AnalysisOptions::default()).unwrap()
    };
    let close = |ch: &serde_json::Value, want: &allan_core::AllanVariance| {
        let avar: Vec<f64> = serde_json::from_value(ch["avar"].clone()).unwrap();
        assert_eq!(avar.len(), want.points.len());
        for (a, p) in avar.iter().zip(&want.points) {
            // The file's dt is the time column's median step, not exactly 0.01 s.
            assert!((a / p.avar - 1.0).abs() < 1e-9, "{a} vs {}", p.avar);
        }
    };
    close(ch, &engine(GapMode::Split, None));
    // The temperature column is found by its name and surveyed: the naive regression.
    let t = &ch["preprocess"]["temperature"];
    assert_eq!(t["column"], "temp");
    assert_eq!(t["compensated"], false);
    let n = rate.len() as f64;
    let (mr, mt) = (rate.iter().sum::<f64>() / n, temp.iter().sum::<f64>() / n);
    let sxy: f64 = rate
        .iter()
        .zip(&temp)
        .map(|(r, t)| (r - mr) * (t - mt))
        .sum();
    let sxx: f64 = temp.iter().map(|t| (t - mt) * (t - mt)).sum();
    let slope = t["slope"].as_f64().unwrap();
    assert!((slope / (sxy / sxx) - 1.0).abs() < 1e-9, "{slope}");
    assert!((slope / 3e-3 - 1.0).abs() < 0.02);
    // Fill, compensated.
    let v = json(&[
        "analyze",
        file,
        "--input",
        "rate",
        "--gaps",
        "fill",
        "--temp-comp",
        "linear",
        "--format",
        "json",
    ]);
    let ch = &v["channels"][0];
    assert_eq!(ch["preprocess"]["gaps"]["filled"], 3_000);
    assert_eq!(ch["preprocess"]["temperature"]["compensated"], true);
    assert_eq!(ch["samples"], N);
    close(ch, &engine(GapMode::Fill, Some(TempComp::Linear)));
    // The spectrum needs one series.
    let out = run(&["spectrum", file, "--input", "rate", "--gaps", "split"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--gaps fill"));
    assert_eq!(hash(&path), before, "the input file was changed");
}

#[test]
fn a_temperature_compensation_needs_a_temperature_column() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("plain.csv");
    let text: String = (0..1000).map(|i| format!("{}\n", (i % 7) as f64)).collect();
    std::fs::write(&path, format!("gx\n{text}")).unwrap();
    let out = run(&[
        "analyze",
        path.to_str().unwrap(),
        "--dt",
        "0.01",
        "--temp-comp",
        "linear",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("plain.csv: column 'gx'") && err.contains("needs a temperature column"),
        "{err}"
    );
    let out = run(&[
        "analyze",
        path.to_str().unwrap(),
        "--dt",
        "0.01",
        "--gaps",
        "bridge",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("split or fill"));
}

/// A unit file's `[preprocess]` and a run's own steps over it, in the report's head; the
/// flags over both.
#[test]
fn a_unit_files_steps_reach_the_report() {
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path(), "a.csv", 1);
    write_run(dir.path(), "b.csv", 2);
    let unit = dir.path().join("unit.toml");
    std::fs::write(
        &unit,
        r#"name = "G1"
input = "rate"
runs = ["a.csv", { file = "b.csv", preprocess = { trim_start = "200s" } }]

[preprocess]
trim_start = "100s"
gaps = "split"

[[channel]]
name = "gx"
kind = "gyro"
column = "gx"
unit = "deg/s"
"#,
    )
    .unwrap();
    let u = unit.to_str().unwrap();
    let md = run_ok(&["report", u, "--bootstrap", "0"]);
    assert!(
        md.contains("preprocess a.csv, gx: first 100 s trimmed; 1 gaps (3000 samples missing): 2 segments pooled"),
        "{md}"
    );
    assert!(
        md.contains("preprocess b.csv, gx: first 200 s trimmed"),
        "{md}"
    );
    assert!(md.contains("temperature 'temp'"), "{md}");
    // A flag replaces both.
    let md = run_ok(&["report", u, "--bootstrap", "0", "--trim-start", "5min"]);
    assert_eq!(md.matches("first 300 s trimmed").count(), 2, "{md}");
    // A step that does not read names its key.
    std::fs::write(
        &unit,
        std::fs::read_to_string(&unit)
            .unwrap()
            .replace("gaps = \"split\"", "gaps = \"bridge\""),
    )
    .unwrap();
    let out = run(&["report", u]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unit.toml: [preprocess]: gaps = \"bridge\""),
        "{err}"
    );
}

/// Spikes in a run with a gap, split at with `--outliers mad:6:split`: the JSON names the
/// action, the positions and the segments, the curve is the engine's on the same steps, and
/// the total estimator is refused with the reason.
#[test]
fn a_run_split_at_its_spikes_through_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let (path, rate, temp) = write_run(dir.path(), "clean.csv", 5);
    let spikes = [7_000, 45_000];
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut spiked = rate.clone();
    for &i in &spikes {
        // Row i of the samples is line i + 2 (after the header).
        let f: Vec<&str> = lines[i + 1].split(',').collect();
        spiked[i] = rate[i] + 0.5;
        lines[i + 1] = format!("{},{:.9e},{}", f[0], spiked[i], f[2]);
    }
    let path = dir.path().join("spiked.csv");
    let mut text = lines.join("\n");
    text.push('\n');
    std::fs::write(&path, text).unwrap();
    let before = hash(&path);
    let file = path.to_str().unwrap();
    let args = [
        "analyze",
        file,
        "--input",
        "rate",
        "--gaps",
        "split",
        "--outliers",
        "mad:6:split",
    ];
    let v = json(&[&args[..], &["--format", "json"]].concat());
    let o = &v["channels"][0]["preprocess"]["outliers"];
    assert_eq!(o["action"], "split");
    assert_eq!(o["positions"], serde_json::json!(spikes));
    // The gap and the two spikes: four segments.
    assert_eq!(o["segments"], 4);
    let read = Run {
        rate: spiked,
        dt_s: DT,
        gaps: rate_gaps(
            &[Gap {
                row: GAP.0,
                missing: GAP.1,
            }],
            SampleKind::Rate,
        ),
        temperature: Some(("temp".into(), temp)),
    };
    let steps = Preprocess {
        gaps: Some(GapMode::Split),
        outliers: Some("mad:6:split".parse().unwrap()),
        ..Preprocess::default()
    };
    let p = preprocess(read, &steps).unwrap();
    let want = analyze_segments(p.rate, &p.segments, p.dt_s, &AnalysisOptions::default()).unwrap();
    let avar: Vec<f64> = serde_json::from_value(v["channels"][0]["avar"].clone()).unwrap();
    assert_eq!(avar.len(), want.points.len());
    for (a, w) in avar.iter().zip(&want.points) {
        assert!((a / w.avar - 1.0).abs() < 1e-9, "{a} vs {}", w.avar);
    }
    let out = run(&[&args[..], &["--estimator", "totvar"]].concat());
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("spiked.csv") && err.contains("outliers"),
        "{err}"
    );
    assert_eq!(hash(&path), before);
}
