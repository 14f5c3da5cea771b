//! VIO configs out: `imu-config`'s values against `analyze` of the same data in SI units,
//! every target's keys, and a simulated IMU's N and K given back.

use std::path::Path;

use crate::common::cli::{bag_data, run, run_ok, yaml_value};
use allan_core::fit::FitOptions;
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{AnalysisOptions, SampleKind, analyze_samples};
use allan_report::vio::{Coefficient, axis_noise};

/// `analyze` of the bag as JSON.
fn analyze_json(path: &Path) -> serde_json::Value {
    let text = run_ok(&["analyze", path.to_str().unwrap(), "--format", "json"]);
    serde_json::from_str(&text).unwrap()
}

#[test]
fn kalibr_values_are_the_fits_of_analyze_in_si_units() {
    let path = bag_data("imu_db3");
    let json = analyze_json(&path);
    let out = run(&[
        "imu-config",
        path.to_str().unwrap(),
        "--target",
        "kalibr",
        "--bootstrap",
        "0",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let yaml = String::from_utf8(out.stdout).unwrap();
    let value = |key: &str| yaml_value(&yaml, key);
    // From each axis's report value (deg/sqrt(h) for gyros, m/s/sqrt(h) for accelerometers)
    // back to SI: N [rad/s/sqrt(Hz)] = N [deg/sqrt(h)] * pi/180 / 60.
    let report_n = |axis: &str| -> f64 {
        let c = json["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == axis)
            .unwrap();
        let r = &c["fit"]["report"]["N"];
        let v = r["value"].as_f64().unwrap();
        match r["unit"].as_str().unwrap() {
            "deg/sqrt(h)" => v.to_radians() / 60.0,
            "m/s/sqrt(h)" => v / 60.0,
            u => panic!("report unit {u}"),
        }
    };
    let worst = |axes: [&str; 3]| axes.map(report_n).into_iter().fold(0.0, f64::max);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
    let g = value("gyroscope_noise_density");
    assert!(close(g, worst(["gyro_x", "gyro_y", "gyro_z"])), "{g}");
    let a = value("accelerometer_noise_density");
    assert!(close(a, worst(["accel_x", "accel_y", "accel_z"])), "{a}");
    assert_eq!(value("update_rate"), 100.0);
    assert!(yaml.contains("rostopic: /imu0"));
    // 4 s of data cannot resolve K: said in the file and on stderr, a bound written.
    assert!(
        yaml.contains("# NOTE: gyro x: the rate random walk K is not resolved"),
        "{yaml}"
    );
    assert!(value("gyroscope_random_walk") > 0.0);
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("warning: gyro x: the rate random walk K is not resolved")
    );
    // The other targets carry the same numbers under their own keys.
    for (target, keys) in [
        (
            "openvins",
            ["  gyroscope_noise_density", "  accelerometer_noise_density"],
        ),
        ("vins", ["gyr_n", "acc_n"]),
        ("orbslam3", ["IMU.NoiseGyro", "IMU.NoiseAcc"]),
    ] {
        let out = run(&[
            "imu-config",
            path.to_str().unwrap(),
            "--target",
            target,
            "--bootstrap",
            "0",
            "--inflate",
            "2",
        ]);
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.starts_with("%YAML:1.0\n"), "{text}");
        assert!(text.contains("inflated by 2"), "{text}");
        for (k, want) in keys.iter().zip([g, a]) {
            let line = text
                .lines()
                .find(|l| l.starts_with(&format!("{k}:")))
                .unwrap();
            let v: f64 = line[k.len() + 1..]
                .split('#')
                .next()
                .unwrap()
                .trim()
                .parse()
                .unwrap();
            assert!(close(v, 2.0 * want), "{target} {k}: {v}");
        }
    }
}

#[test]
fn a_simulated_imu_gives_back_its_n_and_k() {
    // Three hours at 100 Hz of white noise and rate random walk (rad/s): N 1e-4, K 2e-5.
    let spec = NoiseSpec {
        q: 0.0,
        n: 1e-4,
        b: 0.0,
        k: 2e-5,
        r: 0.0,
    };
    let dt = 0.01;
    let analysis = AnalysisOptions {
        confidence: Some(allan_core::confidence::ONE_SIGMA),
        ..Default::default()
    };
    let mut n_err: f64 = 0.0;
    let mut k_err: f64 = 0.0;
    for seed in 1..=3 {
        let increments = simulate(&spec, dt, 1_080_000, seed);
        let rates: Vec<f64> = increments.iter().map(|x| x / dt).collect();
        let curve = analyze_samples(rates, dt, SampleKind::Rate, 1.0, &analysis).unwrap();
        let a = axis_noise(&curve, &FitOptions::default(), 0).unwrap();
        n_err = n_err.max((a.n / spec.n - 1.0).abs());
        match a.k {
            Coefficient::Fitted(k) => k_err = k_err.max((k / spec.k - 1.0).abs()),
            Coefficient::Bound(..) => panic!("seed {seed}: K not resolved in 3 h"),
        }
    }
    // Seen: N within 0.3 %, K within 5 % (worst of the 3 seeds); bounds 3 % and 15 %.
    assert!(n_err < 0.03, "N off by {n_err}");
    assert!(k_err < 0.15, "K off by {k_err}");
    eprintln!(
        "worst of 3 seeds: N {:.2} %, K {:.2} %",
        100.0 * n_err,
        100.0 * k_err
    );
}

#[test]
fn kalibr_n_and_k_are_analyzes_report_values_in_si() {
    // 2^18 samples at 100 Hz (44 min) of N and K on six columns (seeded apart).
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("imu.csv");
    let mut args = vec![
        "simulate",
        "--dt",
        "0.01",
        "--samples",
        "262144",
        "--rate",
        "--time",
    ];
    args.extend(["--seed", "3", "-o", csv.to_str().unwrap()]);
    let specs = [
        "gyro_x:n=1e-4,k=2e-5",
        "gyro_y:n=1e-4,k=2e-5",
        "gyro_z:n=1e-4,k=2e-5",
        "accel_x:n=1e-3,k=1e-4",
        "accel_y:n=1e-3,k=1e-4",
        "accel_z:n=1e-3,k=1e-4",
    ];
    for s in &specs {
        args.extend(["--channel", s]);
    }
    run_ok(&args);
    let yaml = run_ok(&[
        "imu-config",
        csv.to_str().unwrap(),
        "--target",
        "kalibr",
        "--bootstrap",
        "0",
    ]);
    assert!(!yaml.contains("NOTE"), "K resolved on every axis:\n{yaml}");
    // analyze in report units: N deg/sqrt(h), K deg/h/sqrt(h) (gyros); m/s/sqrt(h),
    // m/s^2/sqrt(h) (accelerometers).
    let report = |columns: &str, unit: &str, term: &str| -> Vec<f64> {
        let text = run_ok(&[
            "analyze",
            csv.to_str().unwrap(),
            "--input",
            "rate",
            "--unit",
            unit,
            "--columns",
            columns,
            "--format",
            "json",
        ]);
        let json: serde_json::Value = serde_json::from_str(&text).unwrap();
        json["channels"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["fit"]["report"][term]["value"].as_f64().unwrap())
            .collect()
    };
    let worst = |v: Vec<f64>| v.into_iter().fold(0.0, f64::max);
    let gyros = "gyro_x,gyro_y,gyro_z";
    let accels = "accel_x,accel_y,accel_z";
    let deg = std::f64::consts::PI / 180.0;
    let close = |a: f64, b: f64| (a / b - 1.0).abs() <= 1e-12;
    // deg/sqrt(h) -> rad/s/sqrt(Hz): x pi/180 / 60; deg/h/sqrt(h) -> rad/s^2/sqrt(Hz):
    // x pi/180 / 3600 / 60; m/s/sqrt(h) -> m/s^2/sqrt(Hz): / 60; m/s^2/sqrt(h) ->
    // m/s^3/sqrt(Hz): / 60.
    let cases = [
        (
            "gyroscope_noise_density",
            worst(report(gyros, "rad/s", "N")) * deg / 60.0,
        ),
        (
            "gyroscope_random_walk",
            worst(report(gyros, "rad/s", "K")) * deg / 3600.0 / 60.0,
        ),
        (
            "accelerometer_noise_density",
            worst(report(accels, "m/s^2", "N")) / 60.0,
        ),
        (
            "accelerometer_random_walk",
            worst(report(accels, "m/s^2", "K")) / 60.0,
        ),
    ];
    for (key, want) in cases {
        let got = yaml_value(&yaml, key);
        assert!(close(got, want), "{key}: {got} against {want}");
    }
    // And near the simulated truth (the engine's recovery on 44 min).
    let n = yaml_value(&yaml, "gyroscope_noise_density");
    assert!((n / 1e-4 - 1.0).abs() < 0.05, "{n}");
}

#[test]
fn averaging_leaves_the_imu_rate_as_recorded() {
    // Ten minutes at 100 Hz of white rate noise on six axes (a time column gives dt);
    // `--average 4` analyses 25 Hz means, but the estimator still receives 100 Hz
    // samples: update_rate stays 100, and N is the same white level within its scatter.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("imu.csv");
    let spec = NoiseSpec {
        q: 0.0,
        n: 1e-3,
        b: 0.0,
        k: 0.0,
        r: 0.0,
    };
    let dt = 0.01;
    let axes: Vec<Vec<f64>> = (1..=6)
        .map(|seed| simulate(&spec, dt, 60_000, seed))
        .collect();
    let mut text = String::from("time,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z\n");
    for i in 0..60_000 {
        text.push_str(&format!("{:.2}", i as f64 * dt));
        for a in &axes {
            text.push_str(&format!(",{:e}", a[i] / dt));
        }
        text.push('\n');
    }
    std::fs::write(&path, text).unwrap();
    let config = |extra: &[&str]| {
        let mut args = vec![
            "imu-config",
            path.to_str().unwrap(),
            "--target",
            "kalibr",
            "--bootstrap",
            "0",
        ];
        args.extend_from_slice(extra);
        let out = run(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let (plain, averaged) = (config(&[]), config(&["--average", "4"]));
    assert_eq!(yaml_value(&plain, "update_rate"), 100.0);
    assert_eq!(yaml_value(&averaged, "update_rate"), 100.0);
    let (n1, n4) = (
        yaml_value(&plain, "gyroscope_noise_density"),
        yaml_value(&averaged, "gyroscope_noise_density"),
    );
    assert!(
        (n4 / n1 - 1.0).abs() < 0.1,
        "N {n1} plain, {n4} averaged by 4"
    );
}
