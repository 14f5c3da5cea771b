//! The units the provenance tests open: runs written by a seeded generator, so that every
//! number the window exports can be checked against what was put in.

use std::path::{Path, PathBuf};

use crate::common::harness_with;
use allan_studio::app::{Command, Model, Settings, Studio};
use egui_kittest::Harness;

/// A unit of `runs` runs of 20 000 samples at 100 Hz with the channels `kinds` (`g1`:
/// white noise, a random walk of the rate and a spike of 40 at samples 2500, 7500, 12500
/// and 17500; every further channel the mean of 8 white samples, as a sensor's filter
/// makes it, and a random walk), a xorshift generator, and a `[preprocess]` of `extra`.
pub fn unit_of(dir: &Path, extra: &str, runs: usize, kinds: &[(&str, &str)]) -> PathBuf {
    let names: Vec<String> = (1..=runs).map(|r| format!("r{r}.csv")).collect();
    for (r, run) in names.iter().enumerate() {
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15 ^ (r as u64 + 1);
        let mut next = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            // Uniform in (-0.5, 0.5).
            (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut walks = vec![0.0; kinds.len()];
        let mut windows = vec![[0.0f64; 8]; kinds.len()];
        let columns: Vec<&str> = kinds.iter().map(|k| k.0).collect();
        let mut text = format!("time,{}\n", columns.join(","));
        for i in 0..20_000 {
            text.push_str(&format!("{:.2}", i as f64 * 0.01));
            for c in 0..kinds.len() {
                walks[c] += 0.002 * (c + 1) as f64 * next();
                let value = if c == 0 {
                    let spike = if i % 5000 == 2500 { 40.0 } else { 0.0 };
                    next() + walks[c] + spike
                } else {
                    windows[c][i % 8] = next();
                    windows[c].iter().sum::<f64>() / 8.0 + walks[c]
                };
                text.push_str(&format!(",{value:.6}"));
            }
            text.push('\n');
        }
        std::fs::write(dir.join(run), text).unwrap();
    }
    let quoted: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    let mut toml = format!(
        "name = \"U\"\ndt = 0.01\nruns = [{}]\n{extra}\n",
        quoted.join(", ")
    );
    for (column, kind) in kinds {
        let unit = if *kind == "gyro" { "deg/s" } else { "m/s^2" };
        toml.push_str(&format!(
            "[[channel]]\nname = \"{}\"\nkind = \"{kind}\"\ncolumn = \"{column}\"\nunit = \"{unit}\"\n",
            column.to_uppercase()
        ));
    }
    let unit = dir.join("unit.toml");
    std::fs::write(&unit, toml).unwrap();
    unit
}

/// Two gyro channels, two runs.
pub fn small_unit(dir: &Path, extra: &str) -> PathBuf {
    unit_of(dir, extra, 2, &[("g1", "gyro"), ("g2", "gyro")])
}

pub fn settings() -> Settings {
    Settings {
        bootstrap: 0,
        ..Settings::default()
    }
}

pub fn opened(unit: &Path, settings: Settings) -> Harness<'static, Studio> {
    let mut model = Model::new(settings);
    model.apply(Command::Open(vec![unit.to_path_buf()]));
    harness_with(model)
}

/// SHA-256 of `path` as coreutils' `sha256sum` computes it.
pub fn sha256sum(path: &Path) -> String {
    let out = std::process::Command::new("sha256sum")
        .arg(path)
        .output()
        .expect("sha256sum (coreutils)");
    String::from_utf8(out.stdout).unwrap()[..64].to_owned()
}
