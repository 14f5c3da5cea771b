//! The unit description: a complete file, and each way one can be wrong.

use std::path::Path;

use allan_core::load::{Delimiter, Format};
use allan_core::unit::{parse_unit, read_unit};
use allan_core::units::SensorKind;

const EXAMPLE: &str = r#"
name = "BINS-01 SN 0421"
dt = 0.004
delimiter = "semicolon"
decimal_comma = true
runs = ["run1.csv", "run2.csv"]

[[channel]]
name = "MA1"
kind = "accelerometer"
column = "ax"
scale = 1.0e-6
unit = "m/s^2"
limits = { B = 400e-6, Q = 0.24e-6 }

[[channel]]
name = "FOG1"
kind = "gyro"
column = 5
scale = 1.0e-7
limits = { B = 30e-3, N = 5e-3, B_definition = "adev_min" }
"#;

fn dir_with_runs() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    for r in ["run1.csv", "run2.csv"] {
        std::fs::write(d.path().join(r), "ax\n1\n").unwrap();
    }
    d
}

#[test]
fn a_complete_unit() {
    let d = dir_with_runs();
    let path = d.path().join("unit.toml");
    std::fs::write(&path, EXAMPLE).unwrap();
    let u = read_unit(&path).unwrap();
    assert_eq!(u.name, "BINS-01 SN 0421");
    assert_eq!(u.dt_s, Some(0.004));
    assert_eq!(u.format, Format::Text);
    assert_eq!(u.text.delimiter, Some(Delimiter::Semicolon));
    assert_eq!(u.text.decimal_comma, Some(true));
    assert_eq!(
        u.runs,
        vec![d.path().join("run1.csv"), d.path().join("run2.csv")]
    );
    let (a, g) = (&u.channels[0], &u.channels[1]);
    assert_eq!(
        (a.sensor, a.column.as_str(), a.scale),
        (SensorKind::Accelerometer, "ax", 1e-6)
    );
    assert_eq!(a.limits, [Some(0.24e-6), None, Some(400e-6), None, None]);
    assert_eq!(
        (g.sensor, g.column.as_str(), g.unit.label.as_str()),
        (SensorKind::Gyro, "5", "deg/s")
    );
    assert_eq!(g.limits[1], Some(5e-3));
    // The gyro's B limit is of the Allan deviation's minimum; the accelerometer's of B.
    use allan_core::unit::BiasLimit;
    assert_eq!(
        (a.bias_limit, g.bias_limit),
        (BiasLimit::Coefficient, BiasLimit::DeviationMinimum)
    );
}

#[test]
fn wrong_units_are_refused_with_the_reason() {
    let d = dir_with_runs();
    let path = d.path().join("unit.toml");
    let cases: [(&str, &str, &str); 10] = [
        (
            "B_definition = \"adev_min\"",
            "B_definition = \"minimum\"",
            "B_definition = \"minimum\" is not \"coefficient\" (the fitted B) or \"adev_min\" (the Allan deviation's minimum)",
        ),
        (
            "dt = 0.004",
            "dt = -1",
            "dt = -1 must be a number of seconds > 0",
        ),
        (
            "kind = \"gyro\"",
            "kind = \"magnetometer\"",
            "channel 'FOG1': kind 'magnetometer' is not gyro or accelerometer",
        ),
        (
            "unit = \"m/s^2\"",
            "unit = \"deg/s\"",
            "channel 'MA1': unit 'deg/s' is for gyros, not accelerometers",
        ),
        (
            "name = \"FOG1\"",
            "name = \"MA1\"",
            "channel 'MA1': the name is used twice",
        ),
        (
            "Q = 0.24e-6",
            "Q = -0.24e-6",
            "channel 'MA1': limit Q = -0.00000024 must be a number > 0",
        ),
        ("\"run2.csv\"]", "\"run3.csv\"]", "run 'run3.csv'"),
        (
            "decimal_comma = true",
            "decimal_coma = true",
            "unknown field `decimal_coma`",
        ),
        (
            "delimiter = \"semicolon\"",
            "delimiter = \"pipe\"",
            "delimiter 'pipe' is not one of",
        ),
        (
            "column = 5",
            "column = 0",
            "channel 'FOG1': column numbers start at 1",
        ),
    ];
    for (from, to, want) in cases {
        let text = EXAMPLE.replacen(from, to, 1);
        assert_ne!(text, EXAMPLE, "{from}");
        let e = parse_unit(&text, &path).unwrap_err().to_string();
        assert!(e.starts_with(&path.display().to_string()), "{e}");
        assert!(e.contains(want), "{to}: {e}");
    }
    let e = parse_unit("runs = [\n", &path).unwrap_err().to_string();
    assert!(
        e.contains("line 1") || e.contains("TOML parse error"),
        "{e}"
    );
    let e = read_unit(Path::new("/nonexistent/unit.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("/nonexistent/unit.toml"), "{e}");
}

#[test]
fn a_written_unit_reads_back_the_same() {
    let d = dir_with_runs();
    let original = parse_unit(EXAMPLE, &d.path().join("unit.toml")).unwrap();
    // Written into another folder of the same tree: the runs are found again.
    let sub = d.path().join("reports");
    std::fs::create_dir(&sub).unwrap();
    let text = allan_core::unit::to_toml(&original, &sub).unwrap();
    let again = parse_unit(&text, &sub.join("copy.toml")).unwrap();
    assert_eq!(again.runs, original.runs);
    assert_eq!(again.channels, original.channels);
    assert_eq!(
        (again.dt_s, again.input, &again.text),
        (original.dt_s, original.input, &original.text)
    );
    assert_eq!(again.name, original.name);
    // Beside its runs, the file names them relatively.
    let text = allan_core::unit::to_toml(&original, d.path()).unwrap();
    assert!(
        text.contains(r#"runs = ["run1.csv", "run2.csv"]"#),
        "{text}"
    );
    let same = parse_unit(&text, &d.path().join("unit2.toml")).unwrap();
    assert_eq!(same.channels, original.channels);
}

/// A unit's `[preprocess]`, a run's own steps and the temperature column read as the
/// CLI's flags do, and are written back as read.
#[test]
fn preprocessing_steps_read_and_write_back() {
    use allan_core::preprocess::{Detrend, GapMode, Outliers, Span, TempComp};
    let d = dir_with_runs();
    let text = EXAMPLE
        .replacen(
            r#"runs = ["run1.csv", "run2.csv"]"#,
            r#"runs = ["run1.csv", { file = "run2.csv", preprocess = { trim_start = "5000samples", detrend = "quadratic" } }]
temperature_column = "T_degC"

[preprocess]
trim_start = "10min"
outliers = "mad:6"
detrend = "linear"
average = 2
gaps = "split"
temp_comp = "linear""#,
            1,
        );
    assert_ne!(text, EXAMPLE);
    let u = parse_unit(&text, &d.path().join("unit.toml")).unwrap();
    assert_eq!(u.preprocess.trim_start, Some(Span::Seconds(600.0)));
    assert_eq!(
        u.preprocess.outliers,
        Some(Outliers::new(6.0, 1000).unwrap())
    );
    assert_eq!(u.preprocess.gaps, Some(GapMode::Split));
    assert_eq!(u.preprocess.temp_comp, Some(TempComp::Linear));
    assert_eq!(u.text.temperature_column.as_deref(), Some("T_degC"));
    // Gaps split are read on over.
    assert!(u.text.ignore_gaps);
    // Run 2's own steps over the unit's, the rest the unit's.
    let second = u.steps(1);
    assert_eq!(second.trim_start, Some(Span::Samples(5000)));
    assert_eq!(second.detrend, Some(Detrend::Quadratic));
    assert_eq!(second.average, Some(2));
    assert_eq!(u.steps(0), u.preprocess);
    let written = allan_core::unit::to_toml(&u, d.path()).unwrap();
    let again = parse_unit(&written, &d.path().join("again.toml")).unwrap();
    assert_eq!(again.preprocess, u.preprocess, "{written}");
    assert_eq!(again.run_preprocess, u.run_preprocess, "{written}");
    assert_eq!(again.text, u.text);
    // The gap step taken out (the window's emptied field): the gaps are refused again;
    // the other steps stay, of the unit and of run 2.
    let mut without = u.clone();
    without.drop_steps(&[allan_core::preprocess::Step::Gaps]);
    assert!(!without.text.ignore_gaps);
    assert_eq!(without.preprocess.gaps, None);
    assert_eq!(without.preprocess.outliers, u.preprocess.outliers);
    assert_eq!(without.steps(1).trim_start, Some(Span::Samples(5000)));
    // A step that does not read names its key and the run.
    let bad = text.replacen(r#"detrend = "quadratic""#, r#"detrend = "cubic""#, 1);
    let e = parse_unit(&bad, &d.path().join("unit.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("run 'run2.csv': preprocess: detrend = \"cubic\""),
        "{e}"
    );
}
