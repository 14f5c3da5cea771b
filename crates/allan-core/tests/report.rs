//! The report of a simulated unit: the truth comes back within the engine's tolerances,
//! averaged over runs, and the verdicts follow the limits.

use allan_core::FitMethod;
use allan_core::Term;
use allan_core::report::{ReportOptions, build_report};
use allan_core::sim::{NoiseSpec, quantize, simulate};
use allan_core::unit::read_unit;

#[test]
fn simulated_unit_report() {
    let d = tempfile::tempdir().unwrap();
    let dt = 0.004;
    let len = 1 << 19;
    // Gyro in deg (rate deg/s): N = 1e-4 deg/sqrt(s), B = 2e-5 deg/s; codes of 1e-6 deg.
    let gyro = NoiseSpec {
        q: 0.0,
        n: 1e-4,
        b: 2e-5,
        k: 0.0,
        r: 0.0,
    };
    // Accelerometer in m/s (rate m/s^2): Q dominant, codes of 1e-5 m/s.
    let accel = NoiseSpec {
        q: 2e-5,
        n: 2e-6,
        b: 1e-5,
        k: 0.0,
        r: 0.0,
    };
    for run in 0..2u64 {
        let g = quantize(&simulate(&gyro, dt, len, 10 + run), 1e-6, run);
        let a = quantize(&simulate(&accel, dt, len, 20 + run), 1e-5, run);
        let mut text = String::from("gx,ax\n");
        for (x, y) in g.iter().zip(&a) {
            text.push_str(&format!("{x},{y}\n"));
        }
        std::fs::write(d.path().join(format!("run{run}.csv")), text).unwrap();
    }
    let toml = r#"
        name = "sim"
        dt = 0.004
        runs = ["run0.csv", "run1.csv"]
        [[channel]]
        name = "G"
        kind = "gyro"
        column = "gx"
        scale = 1e-6
        limits = { N = 5e-3, B = 0.05 }
        [[channel]]
        name = "A"
        kind = "accelerometer"
        column = "ax"
        scale = 1e-5
        limits = { Q = 1e-5, B = 1e-3 }
    "#;
    let path = d.path().join("unit.toml");
    std::fs::write(&path, toml).unwrap();
    let unit = read_unit(&path).unwrap();
    let report = build_report(&unit, &ReportOptions::default()).unwrap();
    let entry = |ch: usize, term: Term, method: FitMethod| {
        report
            .entries
            .iter()
            .find(|e| e.channel == ch && e.term == term && e.method == method)
            .unwrap()
    };
    // Truth in report units: gyro N 1e-4 deg/sqrt(s) = 6e-3 deg/sqrt(h); B 2e-5 deg/s = 0.072 deg/h.
    let n = entry(0, Term::N, FitMethod::Mpo);
    assert_eq!(n.unit, "deg/sqrt(h)");
    assert_eq!(n.per_run.len(), 2);
    assert!((n.mean / 6e-3 - 1.0).abs() < 0.03, "N {}", n.mean);
    let b = entry(0, Term::B, FitMethod::Mpo);
    assert!((b.mean / 0.072 - 1.0).abs() < 0.15, "B {}", b.mean);
    // Verdicts: N 6e-3 > 5e-3 fails, B 0.072 > 0.05 fails; the accelerometer's Q (the
    // simulated 2e-5 plus the 1e-5/sqrt(12) of its codes, about 2.1e-5 m/s) is over 1e-5.
    assert_eq!(n.pass, Some(false));
    let q = entry(1, Term::Q, FitMethod::Mpo);
    assert_eq!(q.unit, "m/s");
    let q_truth = (2e-5f64.powi(2) + 1e-10 / 12.0).sqrt();
    assert!(
        (q.mean / q_truth - 1.0).abs() < 0.05,
        "Q {} vs {q_truth}",
        q.mean
    );
    assert_eq!(q.pass, Some(false));
    let ab = entry(1, Term::B, FitMethod::Mpo);
    assert_eq!(ab.pass, Some(true), "B {} under 1e-3", ab.mean);
    assert_eq!(
        entry(1, Term::K, FitMethod::Ls).pass,
        None,
        "no limit, no verdict"
    );
    // Mean and spread are those of the runs.
    let m = n.per_run.iter().sum::<f64>() / 2.0;
    assert!((n.mean - m).abs() < 1e-15);
    assert!((n.spread - (n.per_run[0] - n.per_run[1]).abs() / 2f64.sqrt()).abs() < 1e-12);
}

/// A curve that is exactly white noise, `sigma^2 = N^2 / tau`, at 2^k taus.
fn white_curve(n: f64) -> allan_core::AllanVariance {
    let points = (0..12)
        .map(|k| {
            let tau_s = 0.01 * f64::from(1u32 << k);
            allan_core::AllanPoint {
                m: 1 << k,
                tau_s,
                avar: n * n / tau_s,
                terms: 1000,
                rel_error: 0.01,
                alpha: None,
                alpha_identified: false,
                edf: None,
                ci: None,
                averaged: 1,
                response: [1.0; 5],
            }
        })
        .collect();
    allan_core::AllanVariance {
        estimator: allan_core::Estimator::Overlapping,
        dt_s: 0.01,
        intervals: 1 << 20,
        kind: allan_core::SampleKind::Rate,
        confidence: None,
        points,
        preprocess: None,
    }
}

#[test]
fn a_term_fitted_to_zero_is_not_resolved_and_never_passes() {
    use allan_core::report::{Verdict, report_from_curves};
    // White noise only: every fit puts all of it in N and sets B to zero exactly (any B > 0
    // would raise each objective above its zero minimum). B has a limit it would "pass".
    let unit = white_unit(
        [None, Some(1.0), Some(1.0), None, None],
        allan_core::unit::BiasLimit::Coefficient,
    );
    let curves = vec![vec![white_curve(1e-3)], vec![white_curve(1.1e-3)]];
    let options = nb_without_bootstrap();
    let r = report_from_curves(&unit, &curves, &options).unwrap();
    for method in [FitMethod::Mpo, FitMethod::Ls] {
        let e = |t| {
            r.entries
                .iter()
                .find(|e| e.term == t && e.method == method)
                .unwrap()
        };
        let b = e(Term::B);
        assert_eq!(b.per_run, vec![0.0, 0.0], "{method}");
        assert_eq!(b.resolved, vec![false, false]);
        assert_eq!((b.pass, b.verdict()), (None, Verdict::NotResolved));
        // N is resolved: 1e-3 deg/sqrt(s) = 0.06 deg/sqrt(h), within its limit of 1.
        let n = e(Term::N);
        assert!((n.per_run[0] - 0.06).abs() < 1e-6 && (n.per_run[1] - 0.066).abs() < 1e-6);
        assert_eq!(n.verdict(), Verdict::Pass);
    }
}

#[test]
fn a_limit_of_the_deviation_minimum_is_judged_against_the_measured_minimum() {
    use allan_core::report::{Verdict, report_from_curves};
    use allan_core::unit::BiasLimit;
    // White noise only: B fits to zero (not resolved), but the deviation's minimum is
    // measured: its last point within the bound, sqrt(N^2 / tau).
    let curves = vec![vec![white_curve(1e-3)], vec![white_curve(1.1e-3)]];
    let limit_deg_h = |tight: bool| if tight { 0.1 } else { 100.0 };
    for tight in [false, true] {
        let unit = white_unit(
            [None, None, Some(limit_deg_h(tight)), None, None],
            BiasLimit::DeviationMinimum,
        );
        let options = nb_without_bootstrap();
        let r = report_from_curves(&unit, &curves, &options).unwrap();
        let b = r
            .entries
            .iter()
            .find(|e| e.term == Term::B && e.method == FitMethod::Mpo)
            .unwrap();
        // The minimum of each run, by hand, in deg/h.
        let min = |c: &allan_core::AllanVariance| {
            c.points
                .iter()
                .filter(|p| p.rel_error <= 0.1)
                .map(|p| p.avar.sqrt())
                .fold(f64::INFINITY, f64::min)
                * 3600.0
        };
        let want = (min(&curves[0][0]) + min(&curves[1][0])) / 2.0;
        let judged = b.judged.unwrap();
        assert!((judged - want).abs() < 1e-9 * want, "{judged} vs {want}");
        assert_eq!(b.resolved, vec![false, false], "the fitted B is zero");
        let verdict = if tight { Verdict::Fail } else { Verdict::Pass };
        assert_eq!(
            b.verdict(),
            verdict,
            "limit {} deg/h, minimum {want}",
            limit_deg_h(tight)
        );
    }
}

/// A two-run unit of one gyro `gx` in deg/s with `limits`.
fn white_unit(
    limits: [Option<f64>; 5],
    bias_limit: allan_core::unit::BiasLimit,
) -> allan_core::unit::UnitSpec {
    allan_core::unit::UnitSpec {
        path: "unit.toml".into(),
        name: "white".into(),
        dt_s: Some(0.01),
        fallback_dt_s: None,
        input: allan_core::SampleKind::Rate,
        format: Default::default(),
        text: Default::default(),
        runs: vec!["a.csv".into(), "b.csv".into()],
        preprocess: Default::default(),
        run_preprocess: Vec::new(),
        channels: vec![allan_core::unit::ChannelSpec {
            name: "gx".into(),
            sensor: allan_core::units::SensorKind::Gyro,
            column: "gx".into(),
            scale: 1.0,
            unit: "deg/s".parse().unwrap(),
            limits,
            bias_limit,
        }],
    }
}

/// Fits of N and B without the bootstrap.
fn nb_without_bootstrap() -> ReportOptions {
    ReportOptions {
        fit: allan_core::FitOptions {
            terms: "NB".parse().unwrap(),
            ..Default::default()
        },
        bootstrap: 0,
        ..Default::default()
    }
}
