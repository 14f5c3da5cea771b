//! The total variances and Theo1 against naive implementations written from NIST SP 1065's
//! formulas, and against Stable32 results and SP 1065 Table 31 (`tests/data/allantools`).

mod common;

use allan_core::{AnalysisOptions, Estimator, SampleKind, Series, TauGrid, analyze};
use common::*;

/// TOTVAR from its definition: the phase extended to 3N - 4 points by inverted reflection.
fn naive_total(x: &[f64], m: usize) -> f64 {
    let n = x.len();
    let mut ext: Vec<f64> = (1..n - 1).rev().map(|j| 2.0 * x[0] - x[j]).collect();
    ext.extend_from_slice(x);
    ext.extend((1..n - 1).map(|j| 2.0 * x[n - 1] - x[n - 1 - j]));
    let c = n - 2; // ext index of x_0
    let s: f64 = (1..n - 1)
        .map(|i| {
            let d = ext[c + i - m] - 2.0 * ext[c + i] + ext[c + i + m];
            d * d
        })
        .sum();
    s / (2.0 * (m * m) as f64 * (n - 2) as f64)
}

/// The MTOT/HTOT inner step from its definition: each 3m window detrended by its
/// half-average line, reflected to 9m, and the mean square of the 6m second differences of
/// m-point averages.
fn naive_reflected(v: &[f64], m: usize) -> f64 {
    let w = 3 * m;
    let runs = v.len() + 1 - w;
    let mut total = 0.0;
    for s in 0..runs {
        let seg = &v[s..s + w];
        let h = w / 2;
        let mean1: f64 = seg[..h].iter().sum::<f64>() / h as f64;
        let mean2: f64 = seg[w - h..].iter().sum::<f64>() / h as f64;
        let c1 = (h as f64 - 1.0) / 2.0;
        let c2 = (w - h) as f64 + c1;
        let slope = (mean2 - mean1) / (c2 - c1);
        let d: Vec<f64> = seg
            .iter()
            .enumerate()
            .map(|(j, &a)| a - slope * j as f64)
            .collect();
        let mut ext: Vec<f64> = d.iter().rev().copied().collect();
        ext.extend_from_slice(&d);
        ext.extend(d.iter().rev());
        let avg = |k: usize| ext[k..k + m].iter().sum::<f64>() / m as f64;
        let sq: f64 = (0..2 * w)
            .map(|t| (avg(t) - 2.0 * avg(t + m) + avg(t + 2 * m)).powi(2))
            .sum();
        total += sq / (2 * w) as f64;
    }
    total / runs as f64
}

fn naive_mtot(x: &[f64], m: usize) -> f64 {
    naive_reflected(x, m) / (2.0 * (m * m) as f64)
}

fn naive_htot(x: &[f64], m: usize) -> f64 {
    let y: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    naive_reflected(&y, m) / 6.0
}

fn naive_theo1(x: &[f64], m: usize) -> f64 {
    let n = x.len();
    let h = m / 2;
    let mut s = 0.0;
    for i in 0..n - m {
        for d in 0..h {
            let t = x[i] - x[i + h - d] + x[i + m] - x[i + h + d];
            s += t * t / (h - d) as f64;
        }
    }
    s / (0.75 * (n - m) as f64 * (m * m) as f64)
}

fn curve(series: &Series, est: Estimator, m: &[usize]) -> allan_core::AllanVariance {
    let opts = AnalysisOptions {
        estimator: est,
        grid: TauGrid::List(m.to_vec()),
        confidence: None,
    };
    analyze(series, &opts).unwrap()
}

#[test]
fn estimators_equal_their_definitions() {
    // A random walk in phase (white FM) plus drift, as phase data with dt = 1: the engine's
    // phase is the data itself less a line, which none of these statistics sees.
    let x = read_values("phasedat/PHASE.DAT", 0);
    let series = phase_series(x.clone());
    type Naive = fn(&[f64], usize) -> f64;
    let cases: [(Estimator, Naive, &[usize]); 4] = [
        (Estimator::Total, naive_total, &[1, 2, 3, 7, 50, 333, 500]),
        (
            Estimator::ModifiedTotal,
            naive_mtot,
            &[1, 2, 3, 5, 16, 64, 333],
        ),
        (
            Estimator::HadamardTotal,
            naive_htot,
            &[2, 3, 5, 16, 64, 333],
        ),
        (Estimator::Theo1, naive_theo1, &[10, 12, 26, 100, 500, 1000]),
    ];
    for (est, naive, ms) in cases {
        let c = curve(&series, est, ms);
        for pt in &c.points {
            let want = naive(&x, pt.m);
            assert_eq!(pt.averaged, 1);
            let rel = (pt.avar / want - 1.0).abs();
            assert!(
                rel < 1e-9,
                "{est} m={}: {} vs naive {want} ({rel:.1e})",
                pt.m,
                pt.avar
            );
        }
    }
}

#[test]
fn sp1065_table31_total_family() {
    // TOTDEV is published; MTOT, HTOT and Theo1 without bias correction are Stable32's values
    // quoted with the table (five digits), HTOT's published value is the unbiased one / 0.995.
    let x = read_values("phasedat/PHASE.DAT", 0);
    let series = phase_series(x);
    let checks: [(Estimator, &[usize], [f64; 3], f64); 4] = [
        (
            Estimator::Total,
            &[1, 10, 100],
            [2.922319e-01, 9.134743e-02, 3.406530e-02],
            5e-7,
        ),
        (
            Estimator::ModifiedTotal,
            &[1, 10, 100],
            [2.0664e-01, 5.5529e-02, 1.9547e-02],
            5e-5,
        ),
        (
            Estimator::Theo1,
            &[10, 100, 1000],
            [1.0757e-01, 3.1789e-02, 5.0524e-03],
            5e-5,
        ),
        (
            Estimator::HadamardTotal,
            &[1, 10, 100],
            [
                2.943883e-01,
                9.614787e-02 * 0.995f64.sqrt(),
                3.058103e-02 * 0.995f64.sqrt(),
            ],
            5e-5,
        ),
    ];
    for (est, ms, want, tol) in checks {
        let c = curve(&series, est, ms);
        for (pt, w) in c.points.iter().zip(want) {
            let rel = (pt.adev() / w - 1.0).abs();
            assert!(
                rel < tol,
                "{est} m={}: {} vs {w} ({rel:.1e})",
                pt.m,
                pt.adev()
            );
        }
    }
}

#[test]
fn stable32_phase_dat() {
    let series = phase_series(read_values("phasedat/PHASE.DAT", 0));
    check_against(
        &series,
        Estimator::Total,
        "phasedat/phase_dat_totdev.txt",
        1.0,
        false,
    );
    // Stable32's TOTDEV bounds: EDF = 1.5 L/m (white FM), SP 1065 Table 7.
    check_against(
        &series,
        Estimator::Total,
        "phasedat/phase_dat_totdev_octave.txt",
        1.0,
        true,
    );
    check_against(
        &series,
        Estimator::ModifiedTotal,
        "phasedat/phase_dat_mtotdev_octave.txt",
        1.0,
        false,
    );
    check_against(
        &series,
        Estimator::HadamardTotal,
        "phasedat/phase_dat_htotdev_octave_nobias.txt",
        1.0,
        false,
    );
    for file in [
        "phase_dat_theo1_alpha0.txt",
        "phase_dat_theo1_alpha0_decade.txt",
    ] {
        check_against(
            &series,
            Estimator::Theo1,
            &format!("phasedat/{file}"),
            1.0,
            false,
        );
    }
}

#[test]
fn stable32_total_deviation_other_sets() {
    let y: Vec<f64> = read_values("ocxo/ocxo_frequency.txt.gz", 0)
        .into_iter()
        .map(|f| (f - 1e7) / 1e7)
        .collect();
    check_against(
        &rate_series(y, 1.0),
        Estimator::Total,
        "ocxo/stable32_totdev_alltau.txt",
        1.0,
        false,
    );
    let pink = read_values("pink_frequency/pink_frequency.txt.gz", 0);
    check_against(
        &rate_series(pink, 42.0),
        Estimator::Total,
        "pink_frequency/totdev_alpha0.txt",
        42.0,
        false,
    );
    let gps = phase_series(read_values("gps/gps_1pps_phase_data.txt.gz", 0));
    check_against(
        &gps,
        Estimator::Total,
        "gps/stable32_TOTDEV_octave.txt",
        1.0,
        false,
    );
}

#[test]
fn integer_codes_and_floats_agree() {
    // The same increments as i32 codes and as f64 rates: the total and Theo estimators see
    // the same phase.
    let mut state = 12345u64;
    let codes: Vec<f64> = (0..3000)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 40) % 2001) as f64 - 1000.0
        })
        .collect();
    let ints = Series::new(codes.clone(), 0.01, SampleKind::Increments).unwrap();
    let floats = Series::new(
        codes.iter().map(|c| c + 0.0).collect(),
        0.01,
        SampleKind::Increments,
    )
    .unwrap();
    for est in [
        Estimator::Total,
        Estimator::ModifiedTotal,
        Estimator::HadamardTotal,
        Estimator::Theo1,
    ] {
        let ms: &[usize] = if est == Estimator::Theo1 {
            &[10, 64, 512]
        } else {
            &[1, 4, 64, 512]
        };
        let a = curve(&ints, est, ms);
        let b = curve(&floats, est, ms);
        for (p, q) in a.points.iter().zip(&b.points) {
            assert!((p.avar / q.avar - 1.0).abs() < 1e-9, "{est} m={}", p.m);
        }
    }
}

fn naive_oavar(x: &[f64], m: usize) -> f64 {
    let n = x.len() - 2 * m;
    let s: f64 = (0..n)
        .map(|i| (x[i + 2 * m] - 2.0 * x[i + m] + x[i]).powi(2))
        .sum();
    s / (2.0 * (m * m) as f64 * n as f64)
}

#[test]
fn theobr_and_theoh_from_their_definitions() {
    // PHASE.DAT: N = 1001, n = floor(1001/30 - 3) = 30, so the bias ratio has 31 terms,
    // all of them used (and no pre-averaging).
    let x = read_values("phasedat/PHASE.DAT", 0);
    let series = phase_series(x.clone());
    let ratio = (0..=30)
        .map(|i| naive_oavar(&x, 9 + 3 * i) / naive_theo1(&x, 12 + 4 * i))
        .sum::<f64>()
        / 31.0;
    let br = curve(&series, Estimator::TheoBr, &[10, 50, 200, 1000]);
    for pt in &br.points {
        let want = ratio * naive_theo1(&x, pt.m);
        assert!((pt.avar / want - 1.0).abs() < 1e-9, "TheoBR m={}", pt.m);
        assert!((pt.tau_s - 0.75 * pt.m as f64).abs() < 1e-12);
    }
    // TheoH on the octave grid: OAVAR for tau < T/10 = 100 s, TheoBR from there on.
    let opts = AnalysisOptions {
        estimator: Estimator::TheoH,
        grid: TauGrid::Octave,
        confidence: None,
    };
    let h = analyze(&series, &opts).unwrap();
    let (allan, theo): (Vec<_>, Vec<_>) = h.points.iter().partition(|p| p.tau_s < 100.0);
    assert_eq!(
        allan.iter().map(|p| p.m).collect::<Vec<_>>(),
        [1, 2, 4, 8, 16, 32, 64]
    );
    for p in allan {
        assert!(
            (p.avar / naive_oavar(&x, p.m) - 1.0).abs() < 1e-9,
            "TheoH m={}",
            p.m
        );
    }
    assert_eq!(
        theo.iter().map(|p| p.m).collect::<Vec<_>>(),
        [192, 384, 768]
    );
    for p in theo {
        let want = ratio * naive_theo1(&x, p.m);
        assert!((p.avar / want - 1.0).abs() < 1e-9, "TheoH m={}", p.m);
    }
}

#[test]
fn stable32_rows_allantools_did_not_reproduce() {
    // The MTOT and HTOT octave rows from m = 32 on are commented out in the reference
    // files (allantools' own test could not reproduce them); the engine does.
    let series = phase_series(read_values("phasedat/PHASE.DAT", 0));
    for (est, file) in [
        (
            Estimator::ModifiedTotal,
            "phasedat/phase_dat_mtotdev_octave.txt",
        ),
        (
            Estimator::HadamardTotal,
            "phasedat/phase_dat_htotdev_octave_nobias.txt",
        ),
    ] {
        let text = std::fs::read(reference(file)).unwrap();
        let rows: Vec<Vec<f64>> = String::from_utf8_lossy(&text)
            .lines()
            .filter_map(|l| l.trim().strip_prefix('#'))
            .filter_map(|l| {
                let v: Vec<f64> = l
                    .split_whitespace()
                    .filter_map(|x| x.parse().ok())
                    .collect();
                (v.len() == 7).then_some(v)
            })
            .collect();
        assert_eq!(rows.len(), 4, "{file}");
        let c = curve(
            &series,
            est,
            &rows.iter().map(|r| r[0] as usize).collect::<Vec<_>>(),
        );
        for (r, p) in rows.iter().zip(&c.points) {
            assert_eq!(p.terms, r[2] as usize, "{file} m = {}", p.m);
            let rel = (p.adev() / r[5] - 1.0).abs();
            assert!(
                rel < PRINT_TOL,
                "{file} m = {}: {} vs {} ({rel:.1e})",
                p.m,
                p.adev(),
                r[5]
            );
        }
    }
}
