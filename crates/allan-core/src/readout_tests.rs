//! Readings on simulated sensors of known truth.

use super::*;
use crate::sim::{NoiseSpec, simulate};
use crate::{
    AnalysisOptions, FitOptions, SampleKind, Series, TauGrid, TermSet, analyze, fit_curve,
};

/// White rate noise N and flicker B at 100 Hz through a first-order low-pass of `cutoff_hz`
/// (a sensor's output filter), as increments.
fn filtered_run(n: f64, b: f64, cutoff_hz: f64, len: usize, seed: u64) -> Vec<f64> {
    let dt = 0.01;
    let spec = NoiseSpec {
        n,
        b,
        ..Default::default()
    };
    let raw = simulate(&spec, dt, len, seed);
    let a = (-2.0 * std::f64::consts::PI * cutoff_hz * dt).exp();
    let mut state = 0.0;
    raw.iter()
        .map(|&inc| {
            state = a * state + (1.0 - a) * inc;
            state
        })
        .collect()
}

/// The octave curve of `inc` (100 Hz increments) and its MPO fit on QNBK.
fn curve_and_fit(inc: Vec<f64>, grid: TauGrid) -> (crate::AllanVariance, crate::Fit) {
    let series = Series::new(inc, 0.01, SampleKind::Increments).unwrap();
    let curve = analyze(
        &series,
        &AnalysisOptions {
            grid,
            ..Default::default()
        },
    )
    .unwrap();
    // The fit of every point (the band-limited ones too): what the readings must cope with.
    let fit = fit_curve(
        &curve,
        &FitOptions {
            terms: "QNBK".parse::<TermSet>().unwrap(),
            skip_band_limited: false,
            ..Default::default()
        },
    )
    .unwrap();
    (curve, fit)
}

#[test]
fn a_band_limited_sensor_gives_no_false_tangent() {
    let (n, b) = (2e-3, 2e-4);
    for seed in 0..3 {
        let inc = filtered_run(n, b, 5.0, 1 << 20, 40 + seed);
        let (curve, fit) = curve_and_fit(inc, TauGrid::PerDecade(10));
        let limited = band_limited(&curve, &fit);
        assert!(
            limited[0],
            "seed {seed}: the 0.01 s point is pulled down by the filter"
        );
        let fitted_n = fit.coefficients.get(Term::N).unwrap();
        let tg = tangent(&curve, &fit, Term::N, 0.1).expect("N dominates somewhere");
        assert!(
            tg.coefficient >= 0.98 * fitted_n,
            "seed {seed}: N tangent {} below the fitted N {fitted_n}",
            tg.coefficient
        );
        // The old reading, the lowest -1 line over every point within the bound, touched the
        // filtered short-tau end and gave a false bound well below the truth.
        let naive = curve
            .points
            .iter()
            .filter(|p| p.rel_error <= 0.1)
            .map(|p| (p.avar * p.tau_s).sqrt())
            .fold(f64::INFINITY, f64::min);
        assert!(naive < 0.9 * n, "seed {seed}: naive {naive}");
        let r = readouts(&curve, &fit, 0.1);
        let n1 = r.n_at_1s.unwrap();
        assert!((n1 / n - 1.0).abs() < 0.05, "seed {seed}: N at 1 s {n1}");
        // The minimum over 0.664 holds the white noise still there (no K to turn the curve
        // up: the minimum is the last point): a reading above B, as datasheets' is.
        let bm = r.b_from_min.unwrap();
        assert!(bm > 0.9 * b && bm < 2.0 * b, "seed {seed}: B from min {bm}");
        assert!(r.tau_adev_min_s.unwrap() > 10.0);
    }
}

#[test]
fn readings_need_a_dominant_term() {
    // White noise alone: no K anywhere, so no K reading; N everywhere.
    let spec = NoiseSpec {
        n: 1e-3,
        ..Default::default()
    };
    let series = Series::new(
        simulate(&spec, 0.01, 1 << 18, 9),
        0.01,
        SampleKind::Increments,
    )
    .unwrap();
    let curve = analyze(&series, &AnalysisOptions::default()).unwrap();
    let fit = fit_curve(&curve, &FitOptions::default()).unwrap();
    let r = readouts(&curve, &fit, 0.1);
    assert!(r.k_at_3s.is_none(), "{r:?}");
    assert!(tangent(&curve, &fit, Term::K, 0.1).is_none());
    assert!((r.n_at_1s.unwrap() / 1e-3 - 1.0).abs() < 0.03, "{r:?}");
}

#[test]
fn the_spectrum_reads_white_noise_where_it_is_flat() {
    use crate::spectrum::{read_white, segment_for, welch};
    let (n, b) = (2e-3, 2e-4);
    let dt = 0.01;
    let mut errors = Vec::new();
    for seed in 0..3 {
        let inc = filtered_run(n, b, 5.0, 1 << 20, 60 + seed);
        let (_, fit) = curve_and_fit(inc.clone(), TauGrid::Octave);
        let rate: Vec<f64> = inc.iter().map(|x| x / dt).collect();
        let psd = welch(&rate, dt, segment_for(rate.len())).unwrap();
        let w = read_white(&psd, &fit.coefficients, dt).unwrap();
        assert!(
            w.hi_hz < 3.0,
            "seed {seed}: the stretch ran into the roll-off: {w:?}"
        );
        errors.push(w.n() / n - 1.0);
    }
    for e in &errors {
        assert!(
            e.abs() < 0.03,
            "white level off by {:.1} %: {errors:?}",
            100.0 * e
        );
    }
}

#[test]
fn band_limited_points_can_be_left_out_of_the_fit() {
    let (n, b) = (2e-3, 2e-4);
    let inc = filtered_run(n, b, 5.0, 1 << 20, 80);
    let series = Series::new(inc, 0.01, SampleKind::Increments).unwrap();
    let curve = analyze(&series, &AnalysisOptions::default()).unwrap();
    let options = FitOptions {
        terms: "QNBK".parse::<TermSet>().unwrap(),
        skip_band_limited: false,
        ..Default::default()
    };
    let all = fit_curve(&curve, &options).unwrap();
    let skipped = fit_curve(
        &curve,
        &FitOptions {
            skip_band_limited: true,
            ..options
        },
    )
    .unwrap();
    let limited = band_limited(&curve, &all);
    assert!(limited[0] && all.used[0] && !skipped.used[0]);
    for (i, &l) in limited.iter().enumerate() {
        assert_eq!(skipped.used[i], all.used[i] && !l, "point {i}");
    }
    // Without the filtered points the fit no longer bends to them: its N is the truth's.
    let n_skipped = skipped.coefficients.get(Term::N).unwrap();
    assert!((n_skipped / n - 1.0).abs() < 0.03, "N {n_skipped}");
    // Its Q no longer absorbs the filter's dip (a filter takes power away, Q adds it).
    let q = |f: &crate::Fit| f.coefficients.get(Term::Q).unwrap_or(0.0);
    assert!(q(&skipped) <= q(&all) + 1e-12);
}
