//! Every export states what produced its numbers (egui_kittest, no display): the steps
//! with their logs, the points the fits left out, where the interval came from, the files'
//! hashes; the IMU config of six runs is the table's mean.

use std::path::PathBuf;

use crate::common::{command, harness_with, settle};
use crate::fixtures::{opened, settings, sha256sum, small_unit, unit_of};
use allan_core::Term;
use allan_core::fit::FitMethod;
use allan_studio::app::{Command, Model};
use egui_kittest::kittest::Queryable;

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
        has("preprocess steps of every run: outliers = mad:6");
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
    // The SVG says it in its metadata, and under the figure in words people read: a
    // caption of drawn text elements.
    let svg = std::fs::read_to_string(out("f.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("the SVG is XML");
    let meta = doc
        .descendants()
        .find(|n| n.has_tag_name("metadata"))
        .and_then(|n| n.text())
        .expect("a <metadata> element");
    assert!(meta.contains("4 outliers replaced"), "{meta}");
    let drawn: String = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .collect::<Vec<_>>()
        .join(" ");
    for s in [
        "oavar, octave grid",
        "band-limited points left out",
        "4 outliers replaced",
    ] {
        assert!(drawn.contains(s), "the caption lacks {s:?}: {drawn}");
    }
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
