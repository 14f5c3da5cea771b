//! Preprocessing chosen in the import dialog, and a unit's own step taken out in the
//! Preprocessing panel: the curves are the engine's on the unit with those steps, the
//! dialog opened again shows what was typed.

use std::path::Path;

use crate::common::{assert_engine_curves, command, harness_with, settle, type_into};
use allan_core::preprocess::Step;
use allan_core::sim::{NoiseSpec, simulate};
use allan_studio::app::model::settings::Settings;
use allan_studio::app::{Command, CurveId, Model};
use egui::accesskit::Role;
use egui_kittest::kittest::{NodeT, Queryable};

/// A rate file `gx,gy` of white noise (0.01 s), a spike in gx at row 3000.
fn write_run(dir: &Path) -> std::path::PathBuf {
    let spec = NoiseSpec {
        n: 1e-3,
        ..NoiseSpec::default()
    };
    let (x, y) = (
        simulate(&spec, 0.01, 20_000, 1),
        simulate(&spec, 0.01, 20_000, 2),
    );
    let mut text = String::from("gx,gy\n");
    for (i, (a, b)) in x.iter().zip(&y).enumerate() {
        let spike = if i == 3_000 { 5.0 } else { 0.0 };
        text.push_str(&format!("{:.9e},{:.9e}\n", a / 0.01 + spike, b / 0.01));
    }
    let path = dir.join("run.csv");
    std::fs::write(&path, text).unwrap();
    path
}

fn press(h: &mut egui_kittest::Harness<'static, allan_studio::app::Studio>, label: &str) {
    // (Focused and pressed: the button may lie below a fold.)
    h.get_by_label(label).focus();
    h.step();
    h.key_press(egui::Key::Enter);
    h.run_steps(2);
    settle(h);
}

#[test]
fn steps_typed_in_the_import_dialog_are_the_units_and_stay_typed() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_run(dir.path());
    let before = std::fs::read(&file).unwrap();
    let mut h = harness_with(Model::new(Settings::default()));
    command(&mut h, Command::Open(vec![file.clone()]));
    type_into(&mut h, "dt", "0.01");
    h.key_press(egui::Key::Enter);
    settle(&mut h);
    type_into(&mut h, "trim start", "20s");
    type_into(&mut h, "outliers", "mad:6:split");
    // A step that does not read holds Analyse back and says why.
    type_into(&mut h, "trim end", "ten");
    settle(&mut h);
    h.get_by_label_contains("preprocessing: trim_end = \"ten\"");
    assert!(h.get_by_label("Analyse").accesskit_node().is_disabled());
    type_into(&mut h, "trim end", "");
    settle(&mut h);
    press(&mut h, "Analyse");
    let s = &h.state().model.sources[0];
    let p = &s.unit.spec.preprocess;
    assert_eq!(p.trim_start, "20s".parse().ok());
    assert_eq!(p.outliers, "mad:6:split".parse().ok());
    let log = s.curve(0, 0).unwrap().preprocess.clone().unwrap();
    assert_eq!(log.trim_start_s, Some(20.0));
    let o = log.outliers.unwrap();
    assert_eq!((o.positions.clone(), o.segments), (vec![3_000], Some(2)));
    assert_engine_curves(&h);
    // Edit import: the dialog opens with the steps as typed.
    let id = s.id;
    command(&mut h, Command::EditImport(id));
    settle(&mut h);
    // (The panel beside it shows the steps in force too: both fields hold them.)
    let values = |h: &egui_kittest::Harness<'static, allan_studio::app::Studio>, l: &str| {
        h.get_all_by_role_and_label(Role::TextInput, l)
            .map(|n| n.value().unwrap_or_default())
            .collect::<Vec<_>>()
    };
    assert_eq!(values(&h, "trim start"), ["20s", "20s"]);
    // (The panel's in the unit's normalised form, the dialog's as typed.)
    assert_eq!(values(&h, "outliers"), ["mad:6:1000:split", "mad:6:split"]);
    command(&mut h, Command::CancelImport);
    // The unit's own trim taken out in the panel: emptied and applied.
    command(
        &mut h,
        Command::Select(CurveId {
            source: id,
            channel: 0,
            run: 0,
        }),
    );
    type_into(&mut h, "trim start", "");
    press(&mut h, "apply");
    let s = &h.state().model.sources[0];
    assert_eq!(s.steps.off, vec![Step::TrimStart]);
    assert_eq!(s.unit.spec.preprocess.trim_start, None);
    assert_eq!(s.unit.spec.preprocess.outliers, "mad:6:split".parse().ok());
    assert_eq!(
        s.curve(0, 0)
            .unwrap()
            .preprocess
            .as_ref()
            .unwrap()
            .trim_start_s,
        None
    );
    assert_engine_curves(&h);
    // Edit import again: the dialog shows the steps in force (no trim), and analysing
    // makes them the unit's, nothing typed over them.
    command(&mut h, Command::EditImport(id));
    settle(&mut h);
    assert_eq!(values(&h, "trim start"), ["", ""]);
    press(&mut h, "Analyse");
    let s = &h.state().model.sources[0];
    assert!(s.steps.is_empty(), "{:?}", s.steps);
    assert_eq!(s.import.as_ref().unwrap().preprocess.trim_start, None);
    assert_eq!(s.unit.spec.preprocess.outliers, "mad:6:split".parse().ok());
    assert_engine_curves(&h);
    assert_eq!(std::fs::read(&file).unwrap(), before);
}
