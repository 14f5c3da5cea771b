//! The import dialog keeps what the user typed (egui_kittest, no display): a typed
//! interval, channel name, scale and limits survive a new separator, decimal comma or
//! header (the files are read again on the worker); a file without a time column is not
//! analysed until its interval is given; Tab out of the dt field does not let the rate
//! field put back the old interval.

use std::path::{Path, PathBuf};

use crate::common::{command, harness_with, settle, type_into};
use allan_studio::app::model::import_spec::Interval;
use allan_studio::app::{Command, Model, Settings, Studio};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable};

/// Rows of three gyro rates (deg/s, white noise plus a slow drift), deterministic.
fn rates(rows: usize) -> Vec<[f64; 3]> {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    (0..rows)
        .map(|i| {
            let drift = 1e-3 * (i as f64 * 1e-3).sin();
            [0.03 * uniform() + drift, 0.03 * uniform(), 0.03 * uniform()]
        })
        .collect()
}

/// A CSV of `rates` in `dir`: `sep` between fields, decimal commas if `comma`, a time
/// column at 100 Hz if `time`.
fn csv(dir: &Path, name: &str, sep: &str, comma: bool, time: bool) -> PathBuf {
    let number = |v: f64| {
        let s = format!("{v:.6e}");
        if comma { s.replace('.', ",") } else { s }
    };
    let mut text = String::new();
    if time {
        text += &format!("time{sep}");
    }
    text += &["gx", "gy", "gz"].join(sep);
    text += "\n";
    for (i, r) in rates(4000).iter().enumerate() {
        if time {
            text += &format!("{}{sep}", number(i as f64 * 0.01));
        }
        text += &r.map(number).join(sep);
        text += "\n";
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn harness() -> Harness<'static, Studio> {
    harness_with(Model::new(Settings::default()))
}

/// The text of the input field named `label`.
fn value(h: &Harness<'static, Studio>, label: &str) -> String {
    h.get_by_role_and_label(Role::TextInput, label)
        .value()
        .unwrap_or_default()
}

fn enabled(h: &Harness<'static, Studio>, label: &str) -> bool {
    !h.get_by_label(label).accesskit_node().is_disabled()
}

/// Types `text` into the field named `label` and presses Enter.
fn enter(h: &mut Harness<'static, Studio>, label: &str, text: &str) {
    type_into(h, label, text);
    h.key_press(egui::Key::Enter);
    settle(h);
}

/// What the user typed, as the dialog shows it.
fn typed(h: &Harness<'static, Studio>) -> [String; 5] {
    [
        value(h, "dt"),
        value(h, "or rate"),
        value(h, "channel name of gx"),
        value(h, "scale of gx"),
        value(h, "limits of gy"),
    ]
}

#[test]
fn typed_choices_survive_a_new_separator_decimal_comma_and_header() {
    let dir = tempfile::tempdir().unwrap();
    let file = csv(dir.path(), "run.csv", ";", true, false);
    let mut h = harness();
    command(&mut h, Command::Open(vec![file]));
    enter(&mut h, "dt", "0.02");
    enter(&mut h, "channel name of gx", "GX");
    enter(&mut h, "scale of gx", "2");
    enter(&mut h, "limits of gy", "N=0.15");
    let want = ["0.02", "50", "GX", "2", "N=0.15"].map(String::from);
    assert_eq!(typed(&h), want);
    // The separator named instead of detected: the files are read again, the choices stay.
    let separator = h.get_by_role_and_label(Role::ComboBox, "separator");
    assert_eq!(separator.value().as_deref(), Some("detected: semicolon"));
    separator.click();
    h.run_steps(2);
    h.get_by_label("semicolon").click();
    settle(&mut h);
    assert_eq!(
        h.state()
            .model
            .import
            .as_ref()
            .unwrap()
            .reread
            .as_ref()
            .map(|r| r.text.delimiter),
        Some(Some(allan_core::load::Delimiter::Semicolon)),
        "read again"
    );
    assert_eq!(typed(&h), want);
    // Without decimal commas the numbers do not read: said, and nothing can be analysed.
    h.get_by_label("decimal comma").click();
    settle(&mut h);
    h.get_by_label_contains("is not a number");
    assert!(!enabled(&h, "Analyse"));
    h.get_by_label("decimal comma").click();
    settle(&mut h);
    assert_eq!(typed(&h), want);
    // The header row taken as data does not read either; back, the choices are there.
    h.get_by_label("header row").click();
    settle(&mut h);
    assert!(!enabled(&h, "Analyse"));
    h.get_by_label("header row").click();
    settle(&mut h);
    assert_eq!(typed(&h), want);
    h.get_by_label("Analyse").click();
    settle(&mut h);
    let s = &h.state().model.sources[0];
    let spec = s.import.as_ref().unwrap();
    assert_eq!(spec.interval, Interval::Dt(0.02));
    assert_eq!(s.unit.runs[0].dt_s, 0.02);
    assert_eq!(
        (spec.columns[0].name.as_str(), spec.columns[0].scale),
        ("GX", 2.0)
    );
    assert_eq!(spec.columns[1].limits[1], Some(0.15));
    assert_eq!(s.unit.spec.channels[0].name, "GX");
}

#[test]
fn a_header_given_to_a_file_without_one_keeps_the_choices_by_position() {
    let dir = tempfile::tempdir().unwrap();
    let with = csv(dir.path(), "with.csv", ",", false, false);
    // The same numbers without the header line.
    let text = std::fs::read_to_string(&with).unwrap();
    let file = dir.path().join("bare.csv");
    std::fs::write(&file, text.split_once('\n').unwrap().1).unwrap();
    let mut h = harness();
    command(&mut h, Command::Open(vec![file]));
    enter(&mut h, "or rate", "200");
    enter(&mut h, "channel name of column 1", "X");
    assert_eq!(value(&h, "dt"), "0.005");
    // The first row read as the header: the columns are named by its numbers now, and the
    // first one keeps its name by position.
    h.get_by_label("header row").click();
    settle(&mut h);
    assert!(h.query_by_label("channel name of column 1").is_none());
    let names = &h
        .state()
        .model
        .import
        .as_ref()
        .unwrap()
        .reread
        .as_ref()
        .unwrap();
    let first = names.previews.as_ref().unwrap()[0].names[0].clone();
    assert_eq!(value(&h, &format!("channel name of {first}")), "X");
    assert_eq!(value(&h, "dt"), "0.005");
    assert_eq!(value(&h, "or rate"), "200");
}

#[test]
fn a_file_without_a_time_column_needs_an_interval() {
    let dir = tempfile::tempdir().unwrap();
    let file = csv(dir.path(), "no_time.csv", ",", false, false);
    let mut h = harness();
    command(&mut h, Command::Open(vec![file.clone()]));
    // No silent default: the fields are empty and required, Analyse refuses and says why.
    h.get_by_label("required: the file has no time column");
    assert_eq!(value(&h, "dt"), "");
    h.get_by_label_contains("no time column: give the sample interval");
    assert!(!enabled(&h, "Analyse"));
    assert!(!enabled(&h, "Save as unit file…"));
    h.get_by_label("Analyse").click();
    settle(&mut h);
    assert!(h.state().model.sources.is_empty());
    assert!(h.state().model.import.is_some(), "the dialog stays");
    // Typed: analysed at the typed interval, and the data panel says where it came from.
    enter(&mut h, "dt", "0.01");
    assert!(enabled(&h, "Analyse"));
    h.get_by_label("Analyse").click();
    settle(&mut h);
    let s = &h.state().model.sources[0];
    assert_eq!(s.unit.runs[0].dt_s, 0.01);
    assert_eq!(s.unit.spec.dt_s, Some(0.01));
    h.get_by_label("dt 0.01 s (100 Hz), typed in the import dialog");
    // The default of Settings only when confirmed (the remembered choice is typed 0.01:
    // edit it away first).
    let id = s.id;
    command(&mut h, Command::Close(id));
    h.state_mut().model.settings.imports.clear();
    command(&mut h, Command::Open(vec![file]));
    assert!(!enabled(&h, "Analyse"));
    h.get_by_label("use the default 0.004 s (250 Hz) from Settings")
        .click();
    settle(&mut h);
    assert_eq!(value(&h, "dt"), "0.004");
    h.get_by_label("Analyse").click();
    settle(&mut h);
    let s = &h.state().model.sources[0];
    assert_eq!(s.unit.runs[0].dt_s, 0.004);
    assert_eq!(
        s.import.as_ref().unwrap().interval,
        Interval::SettingsDefault(0.004)
    );
    h.get_by_label("dt 0.004 s (250 Hz), the default of Settings");
}

#[test]
fn tab_out_of_dt_then_a_click_elsewhere_keeps_the_typed_dt() {
    let dir = tempfile::tempdir().unwrap();
    let file = csv(dir.path(), "timed.csv", ",", false, true);
    let mut h = harness();
    command(&mut h, Command::Open(vec![file]));
    h.get_by_label_contains("time column 'time': dt 0.01 s (100 Hz)");
    h.get_by_label("typed").click();
    settle(&mut h);
    assert_eq!(
        (value(&h, "dt"), value(&h, "or rate")),
        ("0.01".into(), "100".into())
    );
    type_into(&mut h, "dt", "0.02");
    h.key_press(egui::Key::Tab);
    h.run_steps(2);
    assert!(
        h.get_by_role_and_label(Role::TextInput, "or rate")
            .is_focused()
    );
    assert_eq!(
        value(&h, "or rate"),
        "50",
        "the rate field shows the new rate"
    );
    // A click elsewhere takes the focus from the rate field, which was only passed through.
    h.get_by_role_and_label(Role::TextInput, "unit name")
        .click();
    settle(&mut h);
    assert_eq!(
        (value(&h, "dt"), value(&h, "or rate")),
        ("0.02".into(), "50".into())
    );
    h.get_by_label("Analyse").click();
    settle(&mut h);
    let s = &h.state().model.sources[0];
    assert_eq!(s.import.as_ref().unwrap().interval, Interval::Dt(0.02));
    assert_eq!(s.unit.runs[0].dt_s, 0.02);
}

#[test]
fn removing_the_first_file_takes_the_columns_of_the_one_left() {
    let dir = tempfile::tempdir().unwrap();
    let first = csv(dir.path(), "gyros.csv", ",", false, true);
    // Another file with other columns (a, b): not a run of the same unit.
    let mut text = String::from("time,a,b\n");
    for (i, r) in rates(4000).iter().enumerate() {
        text += &format!("{:.2},{:.6e},{:.6e}\n", i as f64 * 0.01, r[0], r[1]);
    }
    let other = dir.path().join("ab.csv");
    std::fs::write(&other, text).unwrap();
    let mut h = harness();
    command(&mut h, Command::Open(vec![first, other.clone()]));
    h.get_by_label_contains("files are runs of one unit only when their columns match");
    assert!(!enabled(&h, "Analyse"));
    // × of run 1: what is left is ab.csv, with its own columns and name.
    h.get_all_by_label("×")
        .next()
        .expect("a × per file")
        .click();
    settle(&mut h);
    assert!(
        h.query_by_label_contains("files are runs of one unit only")
            .is_none(),
        "the mismatch is gone"
    );
    assert_eq!(value(&h, "unit name"), "ab");
    assert_eq!(value(&h, "channel name of a"), "a");
    assert!(h.query_by_label_contains("channel name of gx").is_none());
    assert!(enabled(&h, "Analyse"));
    h.get_by_label("Analyse").click();
    settle(&mut h);
    assert!(
        h.state().model.errors.is_empty(),
        "{:?}",
        h.state().model.errors
    );
    let s = &h.state().model.sources[0];
    let names: Vec<&str> = s
        .unit
        .spec
        .channels
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(names, ["a", "b"]);
    assert_eq!(s.unit.spec.runs, vec![other]);
}

#[test]
fn a_file_of_one_row_is_refused_before_the_dialog() {
    let dir = tempfile::tempdir().unwrap();
    let one = dir.path().join("one.csv");
    std::fs::write(&one, "time,gx\n0.0,0.1\n").unwrap();
    let mut h = harness();
    command(&mut h, Command::Open(vec![one]));
    assert!(h.state().model.import.is_none(), "no dialog for one row");
    let errors = &h.state().model.errors;
    assert!(
        errors
            .iter()
            .any(|e| e.contains("one.csv") && e.contains("1 data row")),
        "{errors:?}"
    );
}
