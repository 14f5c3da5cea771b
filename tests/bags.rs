//! ROS bags in, VIO configs out. The fixtures in `tests/data/bags` were written by
//! `scripts/make_bags.py` (the Python `rosbags` package): one simulated IMU recording as a
//! ROS 1 bag, a ROS 2 SQLite bag and an MCAP bag, each with a second topic of another type,
//! and the same samples as CSV; a ROS 1 bag with a repeated stamp and a dropped message; an
//! empty ROS 2 bag.

use std::path::{Path, PathBuf};
use std::process::Command;

use allan_core::fit::FitOptions;
use allan_core::load::bag::{CHANNELS, topics};
use allan_core::load::{Format, LoadError, TextOptions, load};
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{AnalysisOptions, SampleKind, analyze_samples};
use allan_studio::export::vio::{Coefficient, axis_noise};

/// Runs the built binary with `args`.
fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_allan-studio"))
        .args(args)
        .output()
        .unwrap()
}

/// Runs the built binary, which must succeed, and gives its stdout.
fn run_ok(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/bags")
        .join(name)
}

fn bag(
    path: &Path,
    topic: Option<&str>,
    ignore_gaps: bool,
) -> Result<allan_core::load::Table, LoadError> {
    let text = TextOptions {
        ignore_gaps,
        ..Default::default()
    };
    let format = Format::Bag {
        topic: topic.map(str::to_string),
    };
    load(path, &format, &text, &[], None)
}

/// The script's CSV: stamps (s) and the six channels.
fn csv_columns() -> (Vec<f64>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(data("imu.csv")).unwrap();
    let head: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(head[1..], CHANNELS.map(String::from));
    let mut t = Vec::new();
    let mut cols = vec![Vec::new(); 6];
    for rec in r.records() {
        let rec = rec.unwrap();
        t.push(rec[0].parse::<f64>().unwrap());
        for (k, c) in cols.iter_mut().enumerate() {
            c.push(rec[k + 1].parse::<f64>().unwrap());
        }
    }
    (t, cols)
}

#[test]
fn three_formats_give_the_samples_of_the_csv() {
    let (t, want) = csv_columns();
    assert_eq!(t.len(), 400);
    for name in [
        "imu.bag",
        "imu_db3",
        "imu_db3/imu_db3.db3",
        "imu_mcap",
        "imu_mcap/imu_mcap.mcap",
    ] {
        let table = bag(&data(name), None, false).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(table.topic.as_deref(), Some("/imu0"), "{name}");
        let names: Vec<&str> = table.columns.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, CHANNELS, "{name}");
        for (c, w) in table.columns.iter().zip(&want) {
            // Bit for bit: the same float64 the script wrote.
            assert_eq!(&c.values, w, "{name} {}", c.name);
        }
        // 10 ms from the header stamps (not the record times, 2 ms later).
        assert!((table.dt_s.unwrap() - 0.01).abs() < 1e-12, "{name}");
        assert!(table.notes.is_empty(), "{name}: {:?}", table.notes);
    }
}

#[test]
fn topics_are_listed_with_type_count_and_rate() {
    for name in ["imu.bag", "imu_db3", "imu_mcap"] {
        let list = topics(&data(name)).unwrap();
        assert_eq!(list.len(), 2, "{name}");
        let imu = &list[0];
        assert_eq!(imu.name, "/imu0");
        assert!(imu.is_imu(), "{}", imu.msg_type);
        assert_eq!(imu.count, 400);
        // Record times: 400 messages 10 ms apart.
        assert!((imu.rate_hz().unwrap() - 100.0).abs() < 1e-9, "{name}");
        assert!((imu.duration_s() - 3.99).abs() < 1e-9);
        assert_eq!(list[1].name, "/status");
        assert!(list[1].msg_type.ends_with("String"));
        assert_eq!(list[1].count, 4);
    }
    let text = run_ok(&["topics", data("imu_mcap").to_str().unwrap()]);
    assert!(
        text.contains("/imu0") && text.contains("sensor_msgs/msg/Imu") && text.contains("<- IMU"),
        "{text}"
    );
    assert!(
        text.contains("/status") && text.contains("std_msgs/msg/String"),
        "{text}"
    );
    assert!(text.contains("100.00"), "{text}");
}

#[test]
fn each_bad_bag_gives_its_message() {
    let msg = |path: &Path, topic: Option<&str>| bag(path, topic, false).unwrap_err().to_string();
    let e = msg(&data("imu.bag"), Some("/nope"));
    assert!(e.contains("imu.bag: topic /nope: no such topic (the bag has: /imu0 (sensor_msgs/Imu), /status (std_msgs/String))"), "{e}");
    let e = msg(&data("imu_mcap"), Some("/status"));
    assert!(
        e.contains("topic /status: is std_msgs/msg/String, not sensor_msgs/Imu"),
        "{e}"
    );
    let e = msg(&data("empty_db3"), None);
    assert!(
        e.contains("empty_db3: no sensor_msgs/Imu topic (the bag has: none)"),
        "{e}"
    );
    // Truncated copies of each format: an error naming the file, never a panic.
    let dir = tempfile::tempdir().unwrap();
    for (name, keep) in [
        ("imu.bag", 20_000),
        ("imu_mcap/imu_mcap.mcap", 60_000),
        ("imu_db3/imu_db3.db3", 60_000),
    ] {
        let bytes = std::fs::read(data(name)).unwrap();
        let cut = dir.path().join(Path::new(name).file_name().unwrap());
        std::fs::write(&cut, &bytes[..keep]).unwrap();
        let e = msg(&cut, None);
        assert!(e.starts_with(&cut.display().to_string()), "{e}");
        assert!(
            e.contains("truncated") || e.contains("malformed") || e.contains("ended in the middle"),
            "{name}: {e}"
        );
    }
    // The CLI: exit 1, the message on stderr, nothing on stdout.
    let out = run(&[
        "analyze",
        data("imu.bag").to_str().unwrap(),
        "--topic",
        "/status",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("topic /status: is std_msgs/String, not sensor_msgs/Imu")
    );
}

#[test]
fn repeated_stamps_and_dropped_messages_are_counted() {
    let path = data("imu_gaps.bag");
    // 100 messages written; the 41st repeats the 40th's stamp, the 71st is missing.
    let e = bag(&path, None, false).unwrap_err().to_string();
    assert!(e.contains("topic /imu0: message 42: a gap of 20.000 ms in the header stamps where the interval is 10.000 ms"), "{e}");
    let t = bag(&path, None, true).unwrap();
    assert_eq!(t.columns[0].values.len(), 99);
    assert_eq!(
        t.notes,
        vec![
            "1 messages with a repeated stamp left out".to_string(),
            // The repeated stamp's own slot and the dropped message.
            "2 gaps, about 2 messages dropped".to_string()
        ]
    );
    assert!((t.dt_s.unwrap() - 0.01).abs() < 1e-9);
}

/// `analyze` of the bag as JSON.
fn analyze_json(path: &Path) -> serde_json::Value {
    let text = run_ok(&["analyze", path.to_str().unwrap(), "--format", "json"]);
    serde_json::from_str(&text).unwrap()
}

#[test]
fn kalibr_values_are_the_fits_of_analyze_in_si_units() {
    let path = data("imu_db3");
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
fn a_unit_file_takes_bag_runs_and_a_topic() {
    let dir = tempfile::tempdir().unwrap();
    let unit = dir.path().join("imu.toml");
    let runs = [data("imu.bag"), data("imu_mcap")];
    std::fs::write(
        &unit,
        format!(
            "name = \"IMU\"\ntopic = \"/imu0\"\nruns = [{:?}, {:?}]\n[[channel]]\nname = \"gx\"\nkind = \"gyro\"\ncolumn = \"gyro_x\"\nunit = \"rad/s\"\n[[channel]]\nname = \"az\"\nkind = \"accelerometer\"\ncolumn = \"accel_z\"\n",
            runs[0].display().to_string(),
            runs[1].display().to_string()
        ),
    )
    .unwrap();
    let text = run_ok(&[
        "report",
        unit.to_str().unwrap(),
        "--format",
        "json",
        "--bootstrap",
        "0",
        "--terms",
        "QN",
    ]);
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let n = json["entries"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["channel"] == "gx" && e["term"] == "N" && e["method"] == "mpo")
        .unwrap();
    // The same samples in both formats: the same N, as analyze gives it (deg/sqrt(h)).
    let per_run: Vec<f64> = n["per_run"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(per_run[0], per_run[1]);
    assert_eq!(n["unit"], "deg/sqrt(h)");
    // A topic of another type in the unit file is refused naming run and topic.
    let text = std::fs::read_to_string(&unit)
        .unwrap()
        .replace("/imu0", "/status");
    std::fs::write(&unit, text).unwrap();
    let out = run(&["report", unit.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("imu.bag: topic /status: is std_msgs/String, not sensor_msgs/Imu"),
        "{e}"
    );
}

#[test]
fn zero_header_stamps_fall_back_to_the_record_times() {
    let t = bag(&data("imu_nostamp.bag"), None, false).unwrap();
    assert_eq!(t.columns[0].values.len(), 50);
    // Recorded every 10 ms (2 ms after the stamps that would have been).
    assert!((t.dt_s.unwrap() - 0.01).abs() < 1e-12);
    assert_eq!(
        t.time_column.as_deref(),
        Some("/imu0 record times (the header stamps are zero)")
    );
}

/// The value of `key` in `imu-config`'s YAML.
fn yaml_value(yaml: &str, key: &str) -> f64 {
    let line = yaml
        .lines()
        .find(|l| l.starts_with(&format!("{key}:")))
        .unwrap_or_else(|| panic!("no {key} in\n{yaml}"));
    line[key.len() + 1..]
        .split('#')
        .next()
        .unwrap()
        .trim()
        .parse()
        .unwrap()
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
fn damaged_bags_give_errors_never_panics() {
    // Bytes overwritten at seeded places, in every format: an error or a table, never a
    // panic (a table only when the damage missed what is read, e.g. a covariance).
    let dir = tempfile::tempdir().unwrap();
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    for name in ["imu.bag", "imu_mcap/imu_mcap.mcap", "imu_db3/imu_db3.db3"] {
        let clean = std::fs::read(data(name)).unwrap();
        let path = dir.path().join(Path::new(name).file_name().unwrap());
        let (mut errors, mut tables) = (0, 0);
        for _ in 0..200 {
            let mut bytes = clean.clone();
            for _ in 0..1 + next() % 8 {
                let at = (next() % bytes.len() as u64) as usize;
                bytes[at] = next() as u8;
            }
            std::fs::write(&path, &bytes).unwrap();
            match std::panic::catch_unwind(|| bag(&path, None, true)) {
                Ok(Ok(_)) => tables += 1,
                Ok(Err(e)) => {
                    assert!(
                        e.to_string().starts_with(&path.display().to_string()),
                        "{e}"
                    );
                    errors += 1;
                }
                Err(_) => panic!("{name}: the reader panicked on a damaged copy"),
            }
        }
        eprintln!("{name}: {errors} errors, {tables} tables read");
    }
}
