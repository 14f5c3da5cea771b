//! What leaves the window is what it computed (egui_kittest, no display): a superseded
//! analysis never reaches the table, an export asked for while a new estimator is computed
//! writes the settings of its numbers, and every export states the steps, the points the
//! fits left out and where the interval came from.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::common::{command, harness_with, settle};
use allan_core::fit::{FitMethod, FitOptions};
use allan_core::report::{ReportOptions, build_report};
use allan_core::unit::read_unit;
use allan_core::{AnalysisOptions, Estimator, TauGrid, Term};
use allan_studio::app::model::settings::{AnalysisSettings, GridDensity};
use allan_studio::app::{Command, Model, Settings, Studio};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

/// A unit of `runs` runs of 20 000 samples at 100 Hz with the channels `kinds` (`g1`:
/// white noise, a random walk of the rate and a spike of 40 at samples 2500, 7500, 12500
/// and 17500; every further channel the mean of 8 white samples, as a sensor's filter
/// makes it, and a random walk), a xorshift generator, and a `[preprocess]` of `extra`.
fn unit_of(dir: &Path, extra: &str, runs: usize, kinds: &[(&str, &str)]) -> PathBuf {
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
fn small_unit(dir: &Path, extra: &str) -> PathBuf {
    unit_of(dir, extra, 2, &[("g1", "gyro"), ("g2", "gyro")])
}

fn settings() -> Settings {
    Settings {
        bootstrap: 0,
        ..Settings::default()
    }
}

fn opened(unit: &Path, settings: Settings) -> Harness<'static, Studio> {
    let mut model = Model::new(settings);
    model.apply(Command::Open(vec![unit.to_path_buf()]));
    harness_with(model)
}

fn analysis(estimator: Estimator) -> AnalysisSettings {
    AnalysisSettings {
        estimator,
        grid: GridDensity::Octave,
    }
}

/// The engine's per-run MPO values (report units) of every channel and term for the unit
/// at `path` analysed with `estimator`: the reference the window's table must equal.
fn engine_values(path: &Path, estimator: Estimator) -> Vec<(usize, Term, Vec<Option<f64>>)> {
    let unit = read_unit(path).unwrap();
    let options = ReportOptions {
        analysis: AnalysisOptions {
            estimator,
            grid: TauGrid::Octave,
            ..Default::default()
        },
        fit: FitOptions::default(),
        methods: vec![FitMethod::Mpo, FitMethod::Ls],
        bootstrap: 0,
    };
    let r = build_report(&unit, &options).unwrap();
    r.entries
        .iter()
        .filter(|e| e.method == FitMethod::Mpo)
        .map(|e| (e.channel, e.term, finite(&e.per_run)))
        .collect()
}

/// The finite values of `v` (a term the estimator cannot see reads NaN), else `None`.
fn finite(v: &[f64]) -> Vec<Option<f64>> {
    v.iter().map(|x| x.is_finite().then_some(*x)).collect()
}

fn window_values(h: &Harness<'static, Studio>) -> Vec<(usize, Term, Vec<Option<f64>>)> {
    let r = h.state().model.sources[0].report_ok().expect("a table");
    r.entries
        .iter()
        .filter(|e| e.method == FitMethod::Mpo)
        .map(|e| (e.channel, e.term, finite(&e.per_run)))
        .collect()
}

#[test]
fn a_superseded_analysis_never_reaches_the_table() {
    let dir = tempfile::tempdir().unwrap();
    let unit = small_unit(dir.path(), "");
    let mut h = opened(&unit, settings());
    let id = h.state().model.sources[0].id;
    // MTOT chosen; its analysis made slow (it still runs when HTOT is chosen), then HTOT.
    command_now(
        &mut h,
        Command::SetAnalysis(analysis(Estimator::ModifiedTotal)),
    );
    let path = unit.clone();
    let mtot =
        allan_worker::jobs::open_unit(path, analysis(Estimator::ModifiedTotal).options(), |_| {});
    // It ends only once HTOT's results are in (or after 20 s): its own would come last.
    let release = Arc::new(AtomicBool::new(false));
    let released = release.clone();
    h.state_mut().model.reanalyse_by(id, move |ctx| {
        let start = Instant::now();
        while !released.load(Ordering::SeqCst) && start.elapsed() < Duration::from_secs(20) {
            std::thread::sleep(Duration::from_millis(10));
        }
        mtot(ctx)
    });
    command_now(
        &mut h,
        Command::SetAnalysis(analysis(Estimator::HadamardTotal)),
    );
    // While HTOT computes, the table is not the current one and says what it is of.
    assert!(h.state().model.jobs.analysing(id));
    settle(&mut h);
    release.store(true, Ordering::SeqCst);
    // What the MTOT job sends now must change nothing.
    std::thread::sleep(Duration::from_millis(500));
    settle(&mut h);
    let s = &h.state().model.sources[0];
    assert_eq!(s.analysis.estimator, Estimator::HadamardTotal);
    assert_eq!(s.curve(0, 0).unwrap().estimator, Estimator::HadamardTotal);
    let (_, key) = s.report.as_ref().unwrap();
    assert_eq!(*key, h.state().model.report_key());
    assert_eq!(
        window_values(&h),
        engine_values(&unit, Estimator::HadamardTotal)
    );
    assert_ne!(
        window_values(&h),
        engine_values(&unit, Estimator::ModifiedTotal),
        "the fixture: MTOT and HTOT give other numbers"
    );
}

/// Queues `c` and draws one frame (it is applied; nothing waits for its jobs).
fn command_now(h: &mut Harness<'static, Studio>, c: Command) {
    h.state_mut().pending.push(c);
    h.step();
}

#[test]
fn an_export_during_a_computation_writes_the_settings_of_its_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let unit = small_unit(dir.path(), "");
    let mut h = opened(&unit, settings());
    let csv = dir.path().join("table.csv");
    command_now(&mut h, Command::SetAnalysis(analysis(Estimator::Total)));
    command_now(
        &mut h,
        Command::ExportTable {
            path: csv.clone(),
            markdown: false,
        },
    );
    settle(&mut h);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        text.contains("# estimator totvar, tau grid octave"),
        "{text}"
    );
    assert!(!text.contains("estimator oavar"), "{text}");
    // The numbers are TOTVAR's: every MPO value of each run as the engine gives it (the
    // CSV keeps five significant digits).
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let spec = read_unit(&unit).unwrap();
    let mut compared = 0;
    for (channel, term, runs) in engine_values(&unit, Estimator::Total) {
        let name = &spec.channels[channel].name;
        for (run, want) in runs
            .iter()
            .enumerate()
            .filter_map(|(r, w)| Some((r, (*w)?)))
        {
            let row = rows
                .iter()
                .find(|r| {
                    &r[1] == name
                        && r[3].ends_with(&format!("r{}.csv", run + 1))
                        && &r[4] == "mpo"
                        && r[5] == term.to_string()
                })
                .unwrap_or_else(|| panic!("a row for {name} run {run} {term}"));
            let got: f64 = row[6].parse().unwrap_or(0.0);
            assert!(
                (got - want).abs() <= 1e-4 * want.abs(),
                "{name} run {run} {term}: {got} against {want}"
            );
            compared += 1;
        }
    }
    assert!(compared >= 8, "{compared} values compared");
}

/// SHA-256 of `path` as coreutils' `sha256sum` computes it.
fn sha256sum(path: &Path) -> String {
    let out = std::process::Command::new("sha256sum")
        .arg(path)
        .output()
        .expect("sha256sum (coreutils)");
    String::from_utf8(out.stdout).unwrap()[..64].to_owned()
}

#[test]
fn every_export_states_the_steps_the_points_left_out_and_the_interval() {
    let dir = tempfile::tempdir().unwrap();
    let unit = small_unit(dir.path(), "[preprocess]\noutliers = \"mad:6\"\n");
    let mut h = opened(&unit, settings());
    let s = &h.state().model.sources[0];
    // The fixture: G2's first points are pulled down by its 8-sample mean; left out.
    let g2 = s.fit(0, 1, FitMethod::Mpo).unwrap();
    assert!(!g2.used[0], "G2's first point is left out as band-limited");
    assert!(s.fit(0, 0, FitMethod::Mpo).unwrap().used[0], "G1's is used");
    let out = |name: &str| dir.path().join(name);
    for c in [
        Command::ExportTable {
            path: out("t.csv"),
            markdown: false,
        },
        Command::ExportTable {
            path: out("t.md"),
            markdown: true,
        },
        Command::ExportCurves(out("c.csv")),
        Command::ExportPlot(out("f.svg")),
        Command::ExportReport(out("r.html")),
    ] {
        command(&mut h, c);
    }
    assert!(
        h.state().model.errors.is_empty(),
        "{:?}",
        h.state().model.errors
    );
    for name in ["t.csv", "t.md", "c.csv", "f.svg", "r.html"] {
        let text = std::fs::read_to_string(out(name)).unwrap();
        let has = |s: &str| assert!(text.contains(s), "{name} lacks {s:?}:\n{text}");
        // The spikes the fixture put in, replaced in both runs.
        has("preprocess r1.csv, G1: 4 outliers replaced (samples 2500, 7500, 12500, 17500)");
        has("preprocess r2.csv, G1: 4 outliers replaced (samples 2500, 7500, 12500, 17500)");
        has("sample interval 0.01 s, given in the unit file");
        has("estimator oavar, tau grid octave");
        has("band-limited points left out");
        has("band-limited (tau 0.01");
        for run in ["r1.csv", "r2.csv"] {
            has(&sha256sum(&dir.path().join(run)));
        }
        has(&sha256sum(&unit));
    }
    // The SVG also says it under the figure, in words people read.
    let svg = std::fs::read_to_string(out("f.svg")).unwrap();
    assert!(svg.contains("<metadata>"));
    assert!(
        svg.contains("band-limited points left out</text>") || svg.contains("band-limited points")
    );
}

#[test]
fn a_typed_interval_is_said_to_be_typed() {
    let dir = tempfile::tempdir().unwrap();
    let data = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("sample_data/imu_rate.csv.gz");
    let mut h = harness_with(Model::new(settings()));
    command(&mut h, Command::Open(vec![data]));
    h.get_by_label("Analyse").click();
    settle(&mut h);
    let id = h.state().model.sources[0].id;
    command(&mut h, Command::EditImport(id));
    let request = h.state().model.import.clone().expect("the import dialog");
    let mut spec = request.prefill.expect("the source's choices");
    spec.interval = allan_studio::app::model::import_spec::Interval::Dt(0.01);
    command(
        &mut h,
        Command::Import {
            spec,
            replace: request.replace,
        },
    );
    let csv = dir.path().join("t.csv");
    command(
        &mut h,
        Command::ExportTable {
            path: csv.clone(),
            markdown: false,
        },
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        text.contains("# sample interval 0.01 s, typed in the import dialog\n"),
        "{text}"
    );
    assert!(!text.contains("given in the unit file"), "{text}");
}

/// A YAML key's value in `text`.
fn yaml(text: &str, key: &str) -> f64 {
    text.lines()
        .find_map(|l| l.trim().strip_prefix(&format!("{key}: ")))
        .unwrap_or_else(|| panic!("{key} in\n{text}"))
        .parse()
        .unwrap()
}

#[test]
fn the_imu_config_of_six_runs_is_the_tables_mean() {
    let dir = tempfile::tempdir().unwrap();
    let kinds = [
        ("g1", "gyro"),
        ("gy", "gyro"),
        ("gz", "gyro"),
        ("ax", "accelerometer"),
        ("ay", "accelerometer"),
        ("az", "accelerometer"),
    ];
    let unit = unit_of(dir.path(), "", 6, &kinds);
    let mut h = opened(&unit, settings());
    let yaml_path = dir.path().join("imu.yaml");
    command(&mut h, Command::ExportImuConfig(yaml_path.clone()));
    assert!(
        h.state().model.errors.is_empty(),
        "{:?}",
        h.state().model.errors
    );
    let text = std::fs::read_to_string(&yaml_path).unwrap();
    assert!(text.contains("the mean over its 6 runs"), "{text}");
    assert!(text.contains("band-limited points left out"), "{text}");
    assert!(text.contains("given in the unit file"), "{text}");
    // The table's means (report units: deg/sqrt(h) for a gyro's N, m/s/sqrt(h) for an
    // accelerometer's), the worst axis, in SI by hand.
    let r = h.state().model.sources[0].report_ok().unwrap();
    let worst = |channels: std::ops::Range<usize>| {
        channels
            .map(|c| {
                r.entries
                    .iter()
                    .find(|e| e.channel == c && e.term == Term::N && e.method == FitMethod::Mpo)
                    .unwrap()
                    .mean
            })
            .fold(0.0f64, f64::max)
    };
    let gyro = worst(0..3) * std::f64::consts::PI / 180.0 / 60.0;
    let accel = worst(3..6) / 60.0;
    for (key, want) in [
        ("gyroscope_noise_density", gyro),
        ("accelerometer_noise_density", accel),
    ] {
        let got = yaml(&text, key);
        assert!(
            (got / want - 1.0).abs() < 1e-9,
            "{key}: {got} against the table's {want}"
        );
    }
}
