//! `analyze --model`: a noise model with a Gauss-Markov term fitted beside the polynomial,
//! from a file of simulated white rate noise plus a Gauss-Markov rate (known truth), with
//! its filter parameters in the JSON; the errors of a model that cannot be fitted.

use allan_core::gauss_markov::{GaussMarkov, simulate as gauss_markov};
use allan_core::sim::{NoiseSpec, simulate};

use crate::common::cli::{run, run_ok};

const DT: f64 = 0.01;

/// A one-column rate file: white noise N = 1e-3 u/sqrt(s) plus `gm`, 2^19 samples.
fn write_run(dir: &std::path::Path, gm: GaussMarkov) -> std::path::PathBuf {
    let n = 1 << 19;
    let white = NoiseSpec {
        n: 1e-3,
        ..NoiseSpec::default()
    };
    let increments = simulate(&white, DT, n, 3);
    let correlated = gauss_markov(&gm, DT, n, 4);
    let mut text = String::from("gz\n");
    for (inc, c) in increments.iter().zip(&correlated) {
        text.push_str(&format!("{:.9e}\n", inc / DT + c));
    }
    let path = dir.join("gm.csv");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_gauss_markov_model_comes_with_its_filter_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let truth = GaussMarkov {
        sigma: 2e-3,
        tau_c_s: 10.0,
    };
    let path = write_run(dir.path(), truth);
    let file = path.to_str().unwrap();
    let common = [
        "analyze", "--dt", "0.01", "--input", "rate", "--format", "json",
    ];
    let text = run_ok(
        &[
            &common[..],
            &["--model", "n+gm", "--filter-dt", "0.005", file],
        ]
        .concat(),
    );
    let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    let model = &doc["channels"][0]["model"];
    assert_eq!(model["spec"], "N+GM");
    let n = model["coefficients"]["N"].as_f64().unwrap();
    assert!((n / 1e-3 - 1.0).abs() < 0.05, "N {n}");
    let gm = &model["gauss_markov"][0];
    let (sigma, tau_c) = (
        gm["sigma"].as_f64().unwrap(),
        gm["tau_c_s"].as_f64().unwrap(),
    );
    assert!((sigma / truth.sigma - 1.0).abs() < 0.15, "sigma {sigma}");
    assert!((tau_c / truth.tau_c_s - 1.0).abs() < 0.25, "T_c {tau_c}");
    assert_eq!(gm["resolved"], true);
    // The filter parameters follow from sigma and T_c.
    let close = |a: &serde_json::Value, b: f64| (a.as_f64().unwrap() / b - 1.0).abs() < 1e-12;
    assert!(close(&gm["beta_per_s"], 1.0 / tau_c));
    assert!(close(&gm["q_c"], 2.0 * sigma * sigma / tau_c));
    let phi = (-DT / tau_c).exp();
    assert!(close(&gm["phi"], phi) && close(&gm["dt_s"], DT));
    assert!(close(&gm["q_d"], sigma * sigma * (1.0 - phi * phi)));
    let half = (-0.005 / tau_c).exp();
    assert!(close(&gm["filter"]["phi"], half));
    assert!(close(
        &gm["filter"]["q_d"],
        sigma * sigma * (1.0 - half * half)
    ));
    assert_eq!(gm["q_c_unit"], "(u/s)^2/Hz");
    assert_eq!(model["misses_points"], false);
    // Without --model there is no block (the contract's fields are unchanged).
    let plain: serde_json::Value =
        serde_json::from_str(&run_ok(&[&common[..], &[file]].concat())).unwrap();
    assert!(plain["channels"][0].get("model").is_none());
}

#[test]
fn a_model_that_cannot_be_fitted_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_run(
        dir.path(),
        GaussMarkov {
            sigma: 2e-3,
            tau_c_s: 10.0,
        },
    );
    let file = path.to_str().unwrap();
    let fails = |args: &[&str], words: &str| {
        let out = run(&[
            &["analyze", "--dt", "0.01", "--input", "rate"][..],
            args,
            &[file],
        ]
        .concat());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains(words),
            "{args:?}: {err}"
        );
    };
    fails(
        &["--model", "N+GM", "--estimator", "mvar"],
        "fitted to the Allan variance",
    );
    fails(&["--model", "N+4GM"], "1 to 3 Gauss-Markov terms");
    fails(&["--model", "N+X"], "no term 'X'");
    fails(
        &["--model", "N+GM", "--filter-dt", "0"],
        "--filter-dt 0 must be",
    );
    fails(&["--filter-dt", "0.01"], "--model");
}
