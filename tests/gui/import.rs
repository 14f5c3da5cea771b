//! Recordings from outside brought in through the window (egui_kittest, no display): the
//! import dialog's guesses on a 100 Hz rate recording against the CLI's `analyze` of the
//! same columns, the unit file it saves, bad files among good ones, and a session.

use std::path::{Path, PathBuf};

use crate::common::{command, harness_with, settle};
use allan_core::Term;
use allan_core::fit::FitMethod;
use allan_core::units::SensorKind;
use allan_report::figure::Plotted;
use allan_studio::app::model::import_spec::Interval;
use allan_studio::app::model::settings::{GridDensity, Rate};
use allan_studio::app::{Command, Model, Settings, Studio};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

fn recording() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("sample_data/imu_rate.csv.gz")
}

fn harness() -> Harness<'static, Studio> {
    harness_with(Model::new(Settings::default()))
}

/// The `fit.report` values of `term` for each channel of the CLI's JSON.
fn cli_report(file: &Path, columns: &str, unit: &str, term: Term) -> Vec<f64> {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_allan-studio"))
        .args([
            "analyze",
            "--input",
            "rate",
            "--dt",
            "0.01",
            "--unit",
            unit,
            "--columns",
            columns,
            "--format",
            "json",
        ])
        .arg(file)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    v["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            c["fit"]["report"][term.to_string()]["value"]
                .as_f64()
                .unwrap()
        })
        .collect()
}

/// The MPO value of `term` for each channel (the single run) in the table.
fn table(h: &Harness<'static, Studio>, source: usize, term: Term) -> Vec<f64> {
    let r = h.state().model.sources[source]
        .report_ok()
        .expect("a report");
    (0..r.unit.channels.len())
        .map(|c| {
            r.entries
                .iter()
                .find(|e| e.channel == c && e.term == term && e.method == FitMethod::Mpo)
                .unwrap()
                .per_run[0]
        })
        .collect()
}

fn open_and_accept(h: &mut Harness<'static, Studio>, files: Vec<PathBuf>) {
    command(h, Command::Open(files));
    h.get_by_label("Analyse").click();
    settle(h);
}

#[test]
fn a_rate_recording_is_guessed_and_matches_the_cli() {
    let mut h = harness();
    command(&mut h, Command::Open(vec![recording()]));
    // The dialog, before anything is computed: the time column's interval, the rows.
    assert!(h.state().model.sources.is_empty());
    h.get_by_label_contains("time column 'time': dt 0.01 s (100 Hz)");
    h.get_by_label_contains("60000 rows · time column");
    h.get_by_label("Analyse").click();
    settle(&mut h);
    let s = &h.state().model.sources[0];
    let spec = s.import.as_ref().expect("imported");
    assert_eq!(spec.interval, Interval::TimeColumn);
    assert_eq!(spec.input, allan_core::SampleKind::Rate);
    let kinds: Vec<(SensorKind, Rate)> = spec.columns.iter().map(|c| (c.sensor, c.unit)).collect();
    let (g, a) = (
        (SensorKind::Gyro, Rate::DegPerS),
        (SensorKind::Accelerometer, Rate::G),
    );
    assert_eq!(kinds, [g, g, g, a, a, a]);
    assert_eq!(s.unit.runs[0].dt_s, 0.01);
    // N and B of every channel equal the CLI's analysis of the same columns.
    for term in [Term::N, Term::B] {
        let ours = table(&h, 0, term);
        let mut cli = cli_report(&recording(), "gx,gy,gz", "deg/s", term);
        cli.extend(cli_report(&recording(), "ax,ay,az", "g", term));
        for (o, c) in ours.iter().zip(&cli) {
            assert!((o - c).abs() <= 1e-9 * c.abs(), "{term}: {o} vs {c}");
        }
    }
}

#[test]
fn the_saved_unit_file_gives_the_same_table() {
    let mut h = harness();
    open_and_accept(&mut h, vec![recording()]);
    let spec = h.state().model.sources[0].import.clone().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let toml = dir.path().join("imu.toml");
    command(
        &mut h,
        Command::SaveUnitFile {
            spec,
            path: toml.clone(),
        },
    );
    command(&mut h, Command::Open(vec![toml]));
    assert_eq!(h.state().model.sources.len(), 2);
    let (a, b) = (
        h.state().model.sources[0].report_ok().unwrap(),
        h.state().model.sources[1].report_ok().unwrap(),
    );
    assert_eq!(a.entries.len(), b.entries.len());
    for (x, y) in a.entries.iter().zip(&b.entries) {
        assert_eq!((x.channel, x.term, x.method), (y.channel, y.term, y.method));
        assert_eq!(x.per_run, y.per_run);
        assert_eq!(x.uncertainty, y.uncertainty);
    }
}

#[test]
fn bad_files_are_listed_and_the_good_one_opens() {
    let mut h = harness();
    let dir = tempfile::tempdir().unwrap();
    let garbage = dir.path().join("garbage.csv");
    std::fs::write(&garbage, "gx,gy\n1,2\n3,#\n").unwrap();
    let empty = dir.path().join("empty.csv");
    std::fs::write(&empty, "").unwrap();
    let folder = dir.path().join("folder.csv");
    std::fs::create_dir(&folder).unwrap();
    open_and_accept(&mut h, vec![recording(), garbage, empty, folder]);
    let m = &h.state().model;
    assert_eq!(m.sources.len(), 1, "the good file opened");
    assert_eq!(m.sources[0].runs(), 1);
    assert_eq!(m.errors.len(), 3, "{:?}", m.errors);
    h.get_by_label_contains("garbage.csv: line 3, column 2 ('gy'): '#' is not a number");
    h.get_by_label_contains("empty.csv: the file is empty");
    h.get_by_label_contains("folder.csv: is a directory");
}

#[test]
fn a_session_brings_everything_back() {
    let mut h = harness();
    open_and_accept(&mut h, vec![recording()]);
    let saved = h.state().model.settings.clone();
    let dir = tempfile::tempdir().unwrap();
    let session = dir.path().join("session.json");
    command(&mut h, Command::SaveSession(session.clone()));
    // Every setting changed, the source closed.
    let mut fit = saved.fit;
    fit.method = FitMethod::Ls;
    fit.terms = "NB".parse().unwrap();
    fit.max_error = 0.25;
    fit.tau_range = Some((0.1, 100.0));
    command(&mut h, Command::SetFit(fit));
    let mut a = saved.analysis;
    a.grid = GridDensity::PerDecade(10);
    a.estimator = allan_core::Estimator::Modified;
    command(&mut h, Command::SetAnalysis(a));
    let mut p = saved.plot.clone();
    p.quantity = Plotted::Deviation;
    p.gyro_unit = Rate::RadPerS;
    command(&mut h, Command::SetPlot(p));
    command(&mut h, Command::SetBootstrap(3));
    command(
        &mut h,
        Command::SetFileDefaults {
            dt_s: Some(1.0),
            unit: Some(Rate::RadPerS),
        },
    );
    let id = h.state().model.sources[0].id;
    command(&mut h, Command::Close(id));
    assert!(h.state().model.sources.is_empty());
    command(&mut h, Command::Open(vec![session]));
    let m = &h.state().model;
    assert_eq!(m.settings.fit, saved.fit);
    assert_eq!(m.settings.analysis, saved.analysis);
    assert_eq!(m.settings.plot, saved.plot);
    assert_eq!(
        (
            m.settings.bootstrap,
            m.settings.file_dt_s,
            m.settings.file_unit
        ),
        (saved.bootstrap, saved.file_dt_s, saved.file_unit)
    );
    assert_eq!(m.sources.len(), 1);
    assert_eq!(
        m.sources[0].import.as_ref().unwrap().files,
        vec![recording()]
    );
    assert_eq!(
        m.sources[0].analysed(0, 0).unwrap().estimator,
        allan_core::Estimator::Overlapping
    );
}

#[test]
fn edit_import_reanalyses_in_place_and_choices_are_remembered() {
    let mut h = harness();
    open_and_accept(&mut h, vec![recording()]);
    let id = h.state().model.sources[0].id;
    // "edit import": the dialog on the source's own choices; a typed interval and a new
    // name for gx, analysed again in the same place.
    command(&mut h, Command::EditImport(id));
    let request = h.state().model.import.clone().expect("the dialog is open");
    let mut spec = request.prefill.expect("the source's choices");
    spec.interval = Interval::Dt(0.02);
    spec.columns[0].name = "GX".into();
    command(
        &mut h,
        Command::Import {
            spec,
            replace: request.replace,
        },
    );
    let m = &h.state().model;
    assert_eq!(m.sources.len(), 1);
    assert_eq!(m.sources[0].id, id);
    assert_eq!(m.sources[0].unit.runs[0].dt_s, 0.02);
    assert_eq!(m.sources[0].unit.spec.channels[0].name, "GX");
    // The next file with these columns starts from these choices.
    command(&mut h, Command::Open(vec![recording()]));
    let offered = h.state().model.import.clone().unwrap().prefill.unwrap();
    assert_eq!(offered.columns[0].name, "GX");
    assert_eq!(offered.interval, Interval::Dt(0.02));
}
