//! The estimators, term counts and confidence bounds against Stable32 results and the
//! NIST SP 1065 tables (public reference data in `tests/data/allantools`).

mod common;

use allan_core::{AnalysisOptions, Estimator, TauGrid, analyze};
use common::*;

const ESTIMATORS: [(Estimator, &str); 5] = [
    (Estimator::NonOverlapping, "adev"),
    (Estimator::Overlapping, "oadev"),
    (Estimator::Modified, "mdev"),
    (Estimator::Hadamard, "hdev"),
    (Estimator::OverlappingHadamard, "ohdev"),
];

fn table31(stat: &str) -> [f64; 3] {
    let text =
        std::fs::read_to_string(reference("nbs14/sp1065_table31_1000point_expected.txt")).unwrap();
    let line = text
        .lines()
        .find(|l| l.split_whitespace().next() == Some(stat))
        .unwrap();
    let v: Vec<f64> = line
        .split_whitespace()
        .skip(1)
        .take(3)
        .map(|x| x.parse().unwrap())
        .collect();
    [v[0], v[1], v[2]]
}

#[test]
fn sp1065_table31_from_frequency_and_phase() {
    let y = read_values("nbs14/nbs14_1000point_frequency.txt", 2);
    assert_eq!(y.len(), 1000);
    let x = read_values("phasedat/PHASE.DAT", 0);
    assert_eq!(x.len(), 1001);
    for series in [rate_series(y, 1.0), phase_series(x)] {
        for (est, name) in ESTIMATORS {
            let expected = table31(&name.to_ascii_uppercase());
            let opts = AnalysisOptions {
                estimator: est,
                grid: TauGrid::List(vec![1, 10, 100]),
                confidence: None,
            };
            let curve = analyze(&series, &opts).unwrap();
            for (pt, want) in curve.points.iter().zip(expected) {
                let rel = (pt.adev() / want - 1.0).abs();
                assert!(rel < 5e-7, "{name} m={}: {} vs {want}", pt.m, pt.adev());
            }
        }
    }
}

#[test]
fn sp1065_table30_ten_point_set() {
    let y = vec![
        892.0, 809.0, 823.0, 798.0, 671.0, 644.0, 883.0, 903.0, 677.0,
    ];
    let expected = [
        (Estimator::NonOverlapping, [91.22945, 115.8082]),
        (Estimator::Overlapping, [91.22945, 85.95287]),
        (Estimator::Modified, [91.22945, 74.78849]),
        (Estimator::Hadamard, [70.80608, 116.7980]),
        (Estimator::OverlappingHadamard, [70.80607, 85.61487]),
    ];
    let series = rate_series(y, 1.0);
    assert!(
        series.is_integer(),
        "integer frequency values take the exact path"
    );
    for (est, want) in expected {
        let opts = AnalysisOptions {
            estimator: est,
            grid: TauGrid::List(vec![1, 2]),
            confidence: None,
        };
        let curve = analyze(&series, &opts).unwrap();
        for (pt, w) in curve.points.iter().zip(want) {
            assert!(
                (pt.adev() / w - 1.0).abs() < 2e-7,
                "{est} m={}: {} vs {w}",
                pt.m,
                pt.adev()
            );
        }
    }
}

#[test]
fn phase_dat_all_tau() {
    let series = phase_series(read_values("phasedat/PHASE.DAT", 0));
    for (est, name) in ESTIMATORS {
        check_against(
            &series,
            est,
            &format!("phasedat/phase_dat_{name}.txt"),
            1.0,
            false,
        );
    }
}

#[test]
fn phase_dat_octave_with_confidence() {
    let series = phase_series(read_values("phasedat/PHASE.DAT", 0));
    for (est, name) in ESTIMATORS {
        let file = format!("phasedat/phase_dat_{name}_octave.txt");
        let curve = check_against(&series, est, &file, 1.0, true);
        // Our lag-1 ACF noise identification gives Stable32's alpha where it runs.
        for (row, pt) in read_stable32(&file).iter().zip(&curve.points) {
            if pt.alpha_identified {
                assert_eq!(pt.alpha, Some(row.alpha), "{file} m = {}", row.af);
            }
        }
    }
}

#[test]
fn ocxo_all_tau() {
    let y: Vec<f64> = read_values("ocxo/ocxo_frequency.txt.gz", 0)
        .iter()
        .map(|f| (f - 1e7) / 1e7)
        .collect();
    let series = rate_series(y, 1.0);
    for (est, name) in ESTIMATORS {
        check_against(
            &series,
            est,
            &format!("ocxo/stable32_{name}_alltau.txt"),
            1.0,
            false,
        );
    }
}

#[test]
fn pink_frequency_all_tau() {
    let series = rate_series(read_values("pink_frequency/pink_frequency.txt.gz", 0), 42.0);
    for (est, name) in ESTIMATORS {
        check_against(
            &series,
            est,
            &format!("pink_frequency/{name}.txt"),
            42.0,
            false,
        );
    }
}

#[test]
fn gps_octave_with_confidence() {
    let series = phase_series(read_values("gps/gps_1pps_phase_data.txt.gz", 0));
    check_against(
        &series,
        Estimator::NonOverlapping,
        "gps/stable32_ADEV_decade.txt",
        1.0,
        true,
    );
    for (est, name) in [
        (Estimator::Overlapping, "OADEV"),
        (Estimator::Modified, "MDEV"),
        (Estimator::Hadamard, "HDEV"),
        (Estimator::OverlappingHadamard, "OHDEV"),
    ] {
        let file = format!("gps/stable32_{name}_octave.txt");
        let curve = check_against(&series, est, &file, 1.0, true);
        let rows = read_stable32(&file);
        let identified = curve.points.iter().filter(|p| p.alpha_identified).count();
        let agree = rows
            .iter()
            .zip(&curve.points)
            .filter(|(r, p)| p.alpha_identified && p.alpha == Some(r.alpha))
            .count();
        eprintln!(
            "{file}: noise type agrees with Stable32 at {agree} of {identified} identified points"
        );
        assert!(agree * 10 >= identified * 9, "{file}: {agree}/{identified}");
    }
}

#[test]
fn keysight_all_tau_and_octave() {
    let series = phase_series(read_values(
        "Keysight53230A_ti_noise_floor/tic_phase.txt.gz",
        0,
    ));
    check_against(
        &series,
        Estimator::NonOverlapping,
        "Keysight53230A_ti_noise_floor/tic_adev.txt",
        1.0,
        false,
    );
    for (est, name) in [
        (Estimator::Overlapping, "oadev"),
        (Estimator::Modified, "mdev"),
        (Estimator::Hadamard, "hdev"),
        (Estimator::OverlappingHadamard, "ohdev"),
    ] {
        check_against(
            &series,
            est,
            &format!("Keysight53230A_ti_noise_floor/tic_{name}.txt"),
            1.0,
            true,
        );
    }
}
