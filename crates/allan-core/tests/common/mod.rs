//! Readers for the public reference data in `tests/data/allantools` (taken from
//! aewallin/allantools; its README says where each file comes from and how it is laid out).
#![allow(dead_code)]

pub mod pieces;

use std::io::Read;
use std::path::PathBuf;

use allan_core::{AnalysisOptions, Estimator, SampleKind, Series, TauGrid, analyze};

/// A file of the reference data, by its path under `tests/data/allantools`.
pub fn reference(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/allantools")
        .join(rel)
}

fn read_text(rel: &str) -> String {
    let path = reference(rel);
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let bytes = if rel.ends_with(".gz") {
        let mut out = Vec::new();
        flate2::read::GzDecoder::new(&bytes[..])
            .read_to_end(&mut out)
            .unwrap();
        out
    } else {
        bytes
    };
    // Non-ASCII header bytes (the ê of Theo1): lossy is fine, the numbers are ASCII.
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Column `col` (0-based) of the non-comment lines of a data file.
pub fn read_values(rel: &str, col: usize) -> Vec<f64> {
    read_text(rel)
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| l.split_whitespace().nth(col).unwrap().parse().unwrap())
        .collect()
}

/// One row of a Stable32 result file.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    pub af: usize,
    pub tau: f64,
    pub n: usize,
    pub alpha: i32,
    pub min: f64,
    pub sigma: f64,
    pub max: f64,
}

pub fn read_stable32(rel: &str) -> Vec<Row> {
    read_text(rel)
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| {
            let f: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            assert_eq!(f.len(), 7, "{rel}: {l}");
            Row {
                af: f[0] as usize,
                tau: f[1],
                n: f[2] as usize,
                alpha: f[3] as i32,
                min: f[4],
                sigma: f[5],
                max: f[6],
            }
        })
        .collect()
}

/// Deviation agreement to Stable32's print precision (5 significant digits).
pub const PRINT_TOL: f64 = 5.1e-5;

/// Checks sigma and the term count of every row of `file` (and, with `ci`, the Min/Max
/// bounds computed from the file's own alpha). Returns the curve for further checks.
pub fn check_against(
    series: &Series,
    est: Estimator,
    file: &str,
    tau0: f64,
    ci: bool,
) -> allan_core::AllanVariance {
    let rows = read_stable32(file);
    let grid = TauGrid::List(rows.iter().map(|r| r.af).collect());
    let curve = analyze(
        series,
        &AnalysisOptions {
            estimator: est,
            grid,
            confidence: Some(allan_core::confidence::ONE_SIGMA),
        },
    )
    .unwrap();
    let mut worst = 0.0f64;
    for (row, pt) in rows.iter().zip(&curve.points) {
        assert_eq!(row.af, pt.m);
        assert!(
            (row.tau / (est.tau_ratio() * pt.m as f64 * tau0) - 1.0).abs() < 1e-4,
            "{file}: tau {}",
            row.tau
        );
        // Theo1's counts of 10^5 and more are printed to five digits.
        let printed = if pt.terms >= 100_000 {
            let scale = 10f64.powi((pt.terms as f64).log10().floor() as i32 - 4);
            ((pt.terms as f64 / scale).round() * scale) as usize
        } else {
            pt.terms
        };
        assert!(
            row.n == pt.terms || row.n == printed,
            "{file}: m = {}: term count {} vs {}",
            row.af,
            pt.terms,
            row.n
        );
        let rel = (pt.adev() / row.sigma - 1.0).abs();
        worst = worst.max(rel);
        assert!(
            rel < PRINT_TOL,
            "{file}: m = {}: {} vs Stable32 {} (rel {rel:.1e})",
            row.af,
            pt.adev(),
            row.sigma
        );
        if ci && row.max > 0.0 {
            let edf =
                allan_core::edf::point_edf(est, row.alpha, row.af, curve.intervals, 1).unwrap();
            let (lo, hi) = allan_core::confidence::chi2_interval(
                pt.avar,
                edf,
                allan_core::confidence::ONE_SIGMA,
            )
            .unwrap();
            let (rlo, rhi) = (
                (lo.sqrt() / row.min - 1.0).abs(),
                (hi.sqrt() / row.max - 1.0).abs(),
            );
            assert!(
                rlo < 1e-3 && rhi < 1e-3,
                "{file}: m = {} alpha {}: CI {:.5e}..{:.5e} vs {:.5e}..{:.5e}",
                row.af,
                row.alpha,
                lo.sqrt(),
                hi.sqrt(),
                row.min,
                row.max
            );
        }
    }
    eprintln!(
        "{file}: {} rows, worst rel. deviation {worst:.1e}",
        rows.len()
    );
    curve
}

pub fn phase_series(values: Vec<f64>) -> Series {
    Series::new(values, 1.0, SampleKind::Angle).unwrap()
}

pub fn rate_series(values: Vec<f64>, dt: f64) -> Series {
    Series::new(values, dt, SampleKind::Rate).unwrap()
}

// ---- simulated fit cases shared by the fit tests ----

use allan_core::sim::{NoiseSpec, simulate};

/// (tau, avar) of the points with eq. (1) error <= 0.1 of a simulated run.
pub fn points(
    spec: NoiseSpec,
    dt: f64,
    len: usize,
    grid: TauGrid,
    seed: u64,
) -> (Vec<f64>, Vec<f64>) {
    let series = Series::new(simulate(&spec, dt, len, seed), dt, SampleKind::Increments).unwrap();
    let c = analyze(
        &series,
        &AnalysisOptions {
            grid,
            confidence: None,
            ..Default::default()
        },
    )
    .unwrap();
    c.points
        .iter()
        .filter(|p| p.rel_error <= 0.1)
        .map(|p| (p.tau_s, p.avar))
        .unzip()
}

pub fn cases() -> Vec<(&'static str, Vec<f64>, Vec<f64>)> {
    let gyro = NoiseSpec {
        q: 0.13,
        n: 1.0,
        b: 0.67,
        k: 0.0,
        r: 0.0,
    };
    let accel = NoiseSpec {
        q: 2e-3,
        n: 1e-5,
        b: 2e-4,
        k: 2e-6,
        r: 0.0,
    };
    let all = NoiseSpec {
        q: 0.05,
        n: 0.3,
        b: 0.1,
        k: 0.02,
        r: 0.002,
    };
    let (a, b) = points(gyro, 0.004, 1 << 18, TauGrid::Octave, 1);
    let (c, d) = points(gyro, 0.004, 1 << 18, TauGrid::PerDecade(8), 2);
    let (e, f) = points(accel, 0.004, 1 << 17, TauGrid::Octave, 3);
    let (g, h) = points(all, 0.01, 1 << 17, TauGrid::PerDecade(5), 4);
    let (i, j) = points(all, 0.01, 1 << 13, TauGrid::Octave, 5);
    let (k, l) = points(gyro, 0.004, 1 << 18, TauGrid::PerDecade(6), 6);
    let (m, n) = points(accel, 0.004, 1 << 17, TauGrid::PerDecade(8), 7);
    vec![
        ("gyro octave", a, b),
        ("gyro 8/decade", c, d),
        ("accelerometer", e, f),
        ("all five terms", g, h),
        ("short noisy run", i, j),
        ("gyro 6/decade", k, l),
        ("accelerometer 8/decade", m, n),
    ]
}
