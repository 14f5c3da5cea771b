//! The import's guesses from names and values, and limits as typed.

use super::*;

#[test]
fn names_say_the_kind() {
    for g in ["gx", "gyro_x", "Gyro Z", "wz", "omega_y", "rate_x"] {
        assert_eq!(kind_from_name(g), Some(SensorKind::Gyro), "{g}");
    }
    for a in ["ax", "acc_y", "accel_z", "f_x", "AZ"] {
        assert_eq!(kind_from_name(a), Some(SensorKind::Accelerometer), "{a}");
    }
    assert_eq!(kind_from_name("temperature"), None);
    assert_eq!(
        unit_from_name("wz[rad/s]", SensorKind::Gyro),
        Some(Rate::RadPerS)
    );
    assert_eq!(
        unit_from_name("az_g", SensorKind::Accelerometer),
        Some(Rate::G)
    );
}

#[test]
fn the_gyros_of_a_file_get_one_unit() {
    // gx and gz quiet (std 0.005: rad/s alone), gy noisier (0.02: deg/s alone): one
    // guess for the three, from the noisiest.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("imu.csv");
    let mut text = String::from("time,gx,gy,gz\n");
    for i in 0..400 {
        let s = if i % 2 == 0 { 1.0 } else { -1.0 };
        text.push_str(&format!(
            "{:.2},{},{},{}\n",
            f64::from(i) * 0.01,
            0.005 * s,
            0.02 * s,
            0.005 * s
        ));
    }
    std::fs::write(&path, text).unwrap();
    let p = allan_core::load::preview(&path, &TextOptions::default()).unwrap();
    let g = guess(vec![path], &p, None);
    let units: Vec<Rate> = g.columns.iter().map(|c| c.unit).collect();
    assert_eq!(units, [Rate::DegPerS; 3]);
}

#[test]
fn limits_as_typed() {
    let l = parse_limits("N=0.15, b=3").unwrap();
    assert_eq!(l, [None, Some(0.15), Some(3.0), None, None]);
    assert_eq!(format_limits(&l), "N=0.15 B=3");
    assert!(parse_limits("X=1").unwrap_err().contains("not one of"));
    assert!(parse_limits("B=-1").unwrap_err().contains("must be > 0"));
}
