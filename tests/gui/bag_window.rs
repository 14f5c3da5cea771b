//! ROS bags through the window (egui_kittest, no display): the bag dialog, the six-channel
//! unit it opens against the CLI's curve, and File > Export IMU config against `imu-config`.

use std::path::PathBuf;

use crate::common::cli::yaml_value;
use crate::common::{command, harness_with, settle};
use allan_core::units::SensorKind;
use allan_studio::app::{Command, Model, Settings, Studio};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

fn harness() -> Harness<'static, Studio> {
    harness_with(Model::new(Settings::default()))
}

#[test]
fn a_bag_opens_through_the_bag_dialog_as_an_imu_unit() {
    let mut h = harness();
    let bags = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/bags");
    let bag = bags.join("imu_mcap");
    // A good bag and one without Imu messages: the bad one is listed, the good one stays.
    command(
        &mut h,
        Command::Open(vec![bag.clone(), bags.join("empty_db3")]),
    );
    assert!(
        h.state().model.import.is_none(),
        "no import dialog for a bag"
    );
    let errors = h.state().model.errors.clone();
    assert_eq!(errors.len(), 1, "{errors:?}");
    assert!(
        errors[0].contains("empty_db3: no sensor_msgs/Imu topic (the bag has: none)"),
        "{errors:?}"
    );
    // The dialog lists both topics with their counts and rates, the Imu one chosen.
    h.get_by_label("Open ROS bags");
    h.get_by_label("/status");
    h.get_by_label("sensor_msgs/msg/Imu");
    h.get_by_label("400");
    h.get_by_label("100.00");
    h.get_by_label("Analyse").click();
    settle(&mut h);
    assert!(h.state().model.bag.is_none());
    assert_eq!(h.state().model.sources.len(), 1);
    let s = &h.state().model.sources[0];
    let names: Vec<&str> = s
        .unit
        .spec
        .channels
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert_eq!(
        names,
        [
            "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"
        ]
    );
    assert_eq!(s.unit.spec.channels[0].sensor, SensorKind::Gyro);
    assert_eq!(s.unit.spec.channels[0].unit.label, "rad/s");
    // The curve is the one the CLI computes from the same bag.
    let curve = s.analysed(0, 0).unwrap();
    assert!((curve.dt_s - 0.01).abs() < 1e-12);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_allan-studio"))
        .args([
            "analyze",
            bag.to_str().unwrap(),
            "--format",
            "json",
            "--columns",
            "gyro_x",
        ])
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let avar: Vec<f64> = json["channels"][0]["avar"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(curve.points.len(), avar.len());
    for (p, a) in curve.points.iter().zip(&avar) {
        // The same samples; the sums may round in another order (last bits).
        assert!((p.avar / a - 1.0).abs() < 1e-12, "{} {a}", p.avar);
    }
}

#[test]
fn the_imu_config_export_matches_the_cli() {
    let mut h = harness();
    let bag = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/bags/imu.bag");
    command(&mut h, Command::Open(vec![bag.clone()]));
    h.get_by_label("Analyse").click();
    settle(&mut h);
    let dir = tempfile::tempdir().unwrap();
    let mut vio = h.state().model.settings.vio;
    vio.target = allan_report::vio::Target::OpenVins;
    command(&mut h, Command::SetVio(vio));
    let path = dir.path().join("kalibr_imu_chain.yaml");
    command(&mut h, Command::ExportImuConfig(path.clone()));
    let mine = std::fs::read_to_string(&path).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_allan-studio"))
        .args(["imu-config", bag.to_str().unwrap(), "--target", "openvins"])
        .output()
        .unwrap();
    let cli = String::from_utf8(out.stdout).unwrap();
    assert!(
        mine.contains("imu0:") && mine.contains("rostopic: /imu0"),
        "{mine}"
    );
    for key in [
        "accelerometer_noise_density",
        "accelerometer_random_walk",
        "gyroscope_noise_density",
        "gyroscope_random_walk",
        "update_rate",
    ] {
        let (a, b) = (yaml_value(&mine, key), yaml_value(&cli, key));
        // The window's curves may round in another order than the CLI's (last bits).
        assert!((a / b - 1.0).abs() < 1e-9, "{key}: window {a}, CLI {b}");
    }
    // A unit without 3 + 3 IMU channels is refused with a reason.
    command(
        &mut h,
        Command::Open(vec![allan_studio::app::sample_unit().unwrap()]),
    );
    let sample = h
        .state()
        .model
        .sources
        .iter()
        .find(|s| s.name().contains("BINS"))
        .unwrap();
    let id = sample.id;
    command(
        &mut h,
        Command::Select(allan_studio::app::CurveId {
            source: id,
            channel: 0,
            run: 0,
        }),
    );
    command(&mut h, Command::ExportImuConfig(dir.path().join("x.yaml")));
    let errors = &h.state().model.errors;
    assert!(
        errors
            .iter()
            .any(|e| e.contains("needs 3 gyro and 3 accelerometer channels; the unit has 4 and 4")),
        "{errors:?}"
    );
}
