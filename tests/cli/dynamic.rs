//! `dynamic` on a simulated rate file with a warm-up: the map's first windows show it, the
//! halves check says so, and the numbers are the engine's sliding windows.

use allan_core::AnalysisOptions;
use allan_core::dynamic::dynamic;
use allan_core::sim::{NoiseSpec, simulate};

use crate::common::cli::{run, run_ok};

const DT: f64 = 0.01;
const LEN: usize = 1 << 17;

/// A simulated rate (N 1e-3, B 1e-4) of `LEN` samples, with a warm-up of 0.05 u/s that
/// decays in 60 s where asked, written as a one-column CSV `gx`.
fn write_rate(path: &std::path::Path, seed: u64, warm_up: bool) -> Vec<f64> {
    let spec = NoiseSpec {
        n: 1e-3,
        b: 1e-4,
        ..NoiseSpec::default()
    };
    let warm = if warm_up { 0.05 } else { 0.0 };
    let rate: Vec<f64> = simulate(&spec, DT, LEN, seed)
        .iter()
        .enumerate()
        .map(|(i, inc)| inc / DT + warm * (-(i as f64) * DT / 60.0).exp())
        .collect();
    let text: String = std::iter::once("gx".to_owned())
        .chain(rate.iter().map(|r| format!("{r:e}")))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(path, text).unwrap();
    rate
}

#[test]
fn dynamic_shows_a_warm_up_and_says_trim_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("warm.csv");
    let rate = write_rate(&path, 4, true);
    let file = path.to_str().unwrap();
    let out = run(&[
        "dynamic", file, "--dt", "0.01", "--input", "rate", "--window", "200s", "--step", "50s",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("first half noisier") && err.contains("trim"),
        "{err}"
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let ch = &json["channels"][0];
    assert_eq!(ch["window_s"], 200.0);
    assert_eq!(ch["step_s"], 50.0);
    let windows = ch["windows"].as_array().unwrap();
    assert_eq!(windows.len(), (LEN - 20_000) / 5_000 + 1);
    // The engine's windows on the same samples (the file's text read back exactly).
    let map = dynamic(&rate, DT, 20_000, 5_000, &AnalysisOptions::default()).unwrap();
    let adev =
        |w: &serde_json::Value| -> Vec<f64> { serde_json::from_value(w["adev"].clone()).unwrap() };
    for (w, m) in windows.iter().zip(&map) {
        assert_eq!(w["start_s"].as_f64().unwrap(), m.start_s);
        let want: Vec<f64> = m.curve.points.iter().map(|p| p.adev()).collect();
        for (a, b) in adev(w).iter().zip(&want) {
            assert!((a / b - 1.0).abs() < 1e-14);
        }
    }
    // The warm-up (0.05 u/s decaying in 60 s) in the first window, gone in the last.
    let longest = |w: &serde_json::Value| *adev(w).last().unwrap();
    let last = longest(windows.last().unwrap());
    assert!(
        longest(&windows[0]) > 10.0 * last,
        "{} vs {last}",
        longest(&windows[0])
    );
    // CSV: one row per window and tau, the verdict as a comment.
    let csv = run_ok(&[
        "dynamic", file, "--dt", "0.01", "--input", "rate", "--window", "200s", "--format", "csv",
    ]);
    assert!(csv.starts_with("# ") && csv.contains("\nfile,name,start_s,tau_s,adev\n"));
    let bad = run(&["dynamic", file, "--dt", "0.01", "--window", "1h"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("does not fit in a run of 131072"));
}

/// The report names the run whose halves differ (a warm-up put in one of two runs) and
/// says the other agrees; trimmed past the warm-up, both agree.
#[test]
fn the_report_says_which_runs_halves_differ() {
    let dir = tempfile::tempdir().unwrap();
    write_rate(&dir.path().join("warm.csv"), 5, true);
    write_rate(&dir.path().join("calm.csv"), 6, false);
    let unit = dir.path().join("unit.toml");
    std::fs::write(
        &unit,
        "name = \"W\"\ninput = \"rate\"\ndt = 0.01\nruns = [\"warm.csv\", \"calm.csv\"]\n\n[[channel]]\nname = \"gx\"\nkind = \"gyro\"\ncolumn = \"gx\"\nunit = \"deg/s\"\n",
    )
    .unwrap();
    let u = unit.to_str().unwrap();
    let md = run_ok(&["report", u, "--bootstrap", "0"]);
    let line = md
        .lines()
        .find(|l| l.starts_with("- stationarity warm.csv, gx: the two halves differ"))
        .unwrap_or_else(|| panic!("{md}"));
    assert!(
        line.contains("(the first half noisier): a warm-up? trim the start"),
        "{line}"
    );
    assert!(
        md.contains("- stationarity, the other curve: the two halves agree at every tau"),
        "{md}"
    );
    assert!(!md.contains("stationarity calm.csv"), "{md}");
    // 10 min trimmed: 0.05 e^-10 u/s left, both agree.
    let trimmed = run_ok(&["report", u, "--bootstrap", "0", "--trim-start", "10min"]);
    assert!(
        trimmed.contains("- stationarity, every run's channels (2 curves): the two halves agree"),
        "{trimmed}"
    );
}
