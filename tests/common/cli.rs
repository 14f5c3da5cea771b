//! The built binary and the bag fixtures, for the tests that run the CLI.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the built binary with `args`.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_allan-studio"))
        .args(args)
        .output()
        .unwrap()
}

/// Runs the built binary, which must succeed, and gives its stdout.
pub fn run_ok(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// A fixture of `tests/data/bags` (written by `scripts/make_bags.py`).
pub fn bag_data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/bags")
        .join(name)
}

/// The value of `key` (indented or not) in a YAML block as `imu-config` writes it.
pub fn yaml_value(text: &str, key: &str) -> f64 {
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with(&format!("{key}:")))
        .unwrap_or_else(|| panic!("no {key} in\n{text}"));
    let v = line.split_once(':').unwrap().1;
    v.split('#').next().unwrap().trim().parse().unwrap()
}
