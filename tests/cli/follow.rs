//! `analyze --follow` on a file written in pieces while it runs (lines split between two
//! writes, a truncation): its updates grow, a restart is said, and its last line equals
//! `analyze --format json` of the finished file to the last bit.

use std::io::Write;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use allan_core::sim::{NoiseSpec, simulate};
use serde_json::Value;

use crate::common::cli::{run, run_ok};

/// Rows of `time,gx,gy` (rates at 100 Hz), with the header when `rows` starts at 0.
fn text(rows: std::ops::Range<usize>, seed: u64) -> String {
    let spec = NoiseSpec {
        n: 1e-3,
        b: 2e-4,
        k: 1e-5,
        ..NoiseSpec::default()
    };
    let a = simulate(&spec, 0.01, rows.end, seed);
    let b = simulate(&spec, 0.01, rows.end, seed + 1);
    let mut s = String::new();
    if rows.start == 0 {
        s.push_str("time,gx,gy\n");
    }
    for i in rows {
        s.push_str(&format!(
            "{:.2},{:.9e},{:.9e}\n",
            i as f64 * 0.01,
            a[i] * 100.0,
            b[i] * 100.0
        ));
    }
    s
}

fn follow(path: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_allan-studio"))
        .args([
            "analyze", "--input", "rate", "--follow", "--idle", "6", "--every", "0.2",
        ])
        .arg(path)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Appends `bytes[from..to]` to the file, then waits for the follower to look.
fn append(path: &Path, bytes: &[u8]) {
    let mut f = std::fs::OpenOptions::new().append(true).open(path).unwrap();
    f.write_all(bytes).unwrap();
    f.flush().unwrap();
    std::thread::sleep(Duration::from_millis(400));
}

/// The follower's lines and stderr once it has ended.
fn finish(child: Child) -> (Vec<Value>, String) {
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{stderr}");
    let lines = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    (lines, stderr)
}

/// The last line against the batch analysis of the file: every field of every channel
/// the same value (floats read back bit for bit), `targets` added.
fn assert_final_is_batch(last: &Value, path: &Path) {
    let batch: Value = serde_json::from_str(&run_ok(&[
        "analyze",
        "--input",
        "rate",
        "--format",
        "json",
        path.to_str().unwrap(),
    ]))
    .unwrap();
    assert_eq!(last["follow"]["state"], "final");
    let (got, want) = (
        last["channels"].as_array().unwrap(),
        batch["channels"].as_array().unwrap(),
    );
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        // (Every field but the file's name, which a cut copy does not share.)
        for (key, value) in w.as_object().unwrap().iter().filter(|(k, _)| *k != "file") {
            assert_eq!(&g[key], value, "channel {}: {key}", w["name"]);
        }
        assert!(g["targets"].is_array());
    }
}

/// Two updates of one recording: the same taus, variances to `tol` relative.
fn assert_close(a: &Value, b: &Value, tol: f64) {
    for (ca, cb) in a["channels"]
        .as_array()
        .unwrap()
        .iter()
        .zip(b["channels"].as_array().unwrap())
    {
        assert_eq!(ca["tau"], cb["tau"]);
        for (x, y) in ca["avar"]
            .as_array()
            .unwrap()
            .iter()
            .zip(cb["avar"].as_array().unwrap())
        {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x / y - 1.0).abs() < tol, "{x} vs {y}");
        }
    }
}

#[test]
fn a_followed_file_ends_as_its_batch_analysis() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("growing.csv");
    let whole = text(0..40_000, 3);
    let bytes = whole.as_bytes();
    std::fs::write(&path, &bytes[..9]).unwrap(); // "time,gx,g": the header half written
    let child = follow(&path);
    // Cut anywhere: inside the header, inside a number, right after a newline.
    let cuts = [
        9,
        2_000,
        2_001,
        150_000,
        150_005,
        600_000,
        1_000_003,
        bytes.len(),
    ];
    for w in cuts.windows(2) {
        append(&path, &bytes[w[0]..w[1]]);
    }
    let (lines, stderr) = finish(child);
    assert!(lines.len() >= 4, "{} updates: {stderr}", lines.len());
    let samples: Vec<u64> = lines
        .iter()
        .map(|l| l["follow"]["samples"].as_u64().unwrap())
        .collect();
    assert!(samples.windows(2).all(|w| w[0] <= w[1]), "{samples:?}");
    let last = lines.last().unwrap();
    assert_eq!(samples.last(), Some(&40_000));
    assert_final_is_batch(last, &path);
    // The last incremental update (the whole file too) against the final one.
    let before = &lines[lines.len() - 2];
    assert_eq!(before["follow"]["state"], "following");
    assert_eq!(before["follow"]["samples"], 40_000);
    assert_close(before, last, 1e-9);
    // Targets: B and K by default, each with its uncertainty and time still needed.
    let t = &last["channels"][0]["targets"];
    assert_eq!(t[0]["term"], "B");
    assert_eq!(t[1]["term"], "K");
    assert!(t[0]["target"] == 0.1 && t[1]["target"] == 0.2);
}

#[test]
fn a_truncated_file_is_said_and_followed_from_its_new_start() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("growing.csv");
    std::fs::write(&path, text(0..30_000, 5)).unwrap();
    let child = follow(&path);
    std::thread::sleep(Duration::from_millis(800));
    // The logger starts again: the file cut to nothing, then a new run written in pieces.
    std::fs::File::create(&path).unwrap();
    let new = text(0..20_000, 9);
    let bytes = new.as_bytes();
    let cuts = [0, 5_000, 300_000, 300_010, bytes.len()];
    for w in cuts.windows(2) {
        append(&path, &bytes[w[0]..w[1]]);
    }
    let (lines, stderr) = finish(child);
    assert!(stderr.contains("truncated"), "{stderr}");
    let first = &lines[0];
    assert_eq!(first["follow"]["samples"], 30_000);
    let restarted = lines
        .iter()
        .position(|l| !l["follow"]["restarts"].as_array().unwrap().is_empty())
        .expect("an update says the restart");
    let said = lines[restarted]["follow"]["restarts"][0].as_str().unwrap();
    assert!(
        said.contains("shrank") && said.contains("truncated"),
        "{said}"
    );
    assert!(lines[restarted]["follow"]["samples"].as_u64().unwrap() < 30_000);
    assert_eq!(lines.last().unwrap()["follow"]["samples"], 20_000);
    assert_final_is_batch(lines.last().unwrap(), &path);
}

#[test]
fn ctrl_c_ends_the_follow_with_a_final_update() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("growing.csv");
    // Stopped while the logger writes: the last line half-written.
    let whole = text(0..20_000, 7);
    std::fs::write(&path, format!("{whole}200.00,1.2")).unwrap();
    let child = follow(&path);
    std::thread::sleep(Duration::from_millis(1_000));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let (lines, stderr) = finish(child);
    assert!(stderr.contains("stopped"), "{stderr}");
    // The final update: the batch analysis of the file cut at its last whole line.
    let cut = dir.path().join("cut.csv");
    std::fs::write(&cut, &whole).unwrap();
    assert_final_is_batch(lines.last().unwrap(), &cut);
}

#[test]
fn follow_refuses_what_it_cannot_keep_up_to_date() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    std::fs::write(&path, text(0..2_000, 1)).unwrap();
    let p = path.to_str().unwrap();
    for (args, says) in [
        (
            vec!["--estimator", "mvar"],
            "overlapping Allan variance (oavar), not mvar",
        ),
        (vec!["--format", "json"], "give --format jsonl"),
        (vec!["--trim-start", "10s"], "preprocessing"),
        (
            vec!["--idle", "0"],
            "--idle 0 must be a number of seconds > 0",
        ),
        (vec!["--target", "B=2"], "between 0 and 1"),
    ] {
        let mut all = vec!["analyze", "--input", "rate", "--follow", p];
        all.extend(args);
        let out = run(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains(says),
            "{all:?}: {err}"
        );
    }
    let out = run(&["analyze", "--follow", p, p]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("follows one file"));
}
