//! Welch against a direct DFT, and the white level on simulated runs.

use super::*;
use crate::sim::{NoiseSpec, simulate};

/// Welch's estimate written out with a direct DFT (no FFT), the reference.
fn naive(rate: &[f64], dt_s: f64, n: usize) -> Vec<f64> {
    let pi = std::f64::consts::PI;
    let w: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * pi * i as f64 / n as f64).cos())
        .collect();
    let u: f64 = w.iter().map(|x| x * x).sum();
    let mut out = vec![0.0; n / 2 + 1];
    let mut count = 0;
    let mut s = 0;
    while s + n <= rate.len() {
        let seg = &rate[s..s + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for (k, o) in out.iter_mut().enumerate() {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, (&x, &wj)) in seg.iter().zip(&w).enumerate() {
                let a = -2.0 * pi * (k * j) as f64 / n as f64;
                re += (x - mean) * wj * a.cos();
                im += (x - mean) * wj * a.sin();
            }
            let both = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
            *o += both * (re * re + im * im) * dt_s / u;
        }
        count += 1;
        s += n / 2;
    }
    out.iter().map(|o| o / count as f64).collect()
}

#[test]
fn welch_equals_the_direct_dft() {
    let rate: Vec<f64> = (0..300)
        .map(|i| ((i * 7919) % 101) as f64 * 0.01 + (i as f64 * 0.3).sin())
        .collect();
    let p = welch(&rate, 0.01, 64).unwrap();
    let r = naive(&rate, 0.01, 64);
    assert_eq!(p.segments, 8);
    assert_eq!(p.freq_hz.len(), 33);
    assert!((p.freq_hz[32] - 50.0).abs() < 1e-12, "Nyquist of 100 Hz");
    for (a, b) in p.psd.iter().zip(&r) {
        assert!((a - b).abs() <= 1e-10 * b.max(1e-6), "{a} vs {b}");
    }
}

/// White rate noise of known N: the flat level gives N back (8 seeds, 2^18 samples).
#[test]
fn the_white_level_gives_n_back() {
    let (n, dt) = (0.02, 0.005);
    for seed in 0..8 {
        let inc = simulate(
            &NoiseSpec {
                n,
                ..NoiseSpec::default()
            },
            dt,
            1 << 18,
            seed,
        );
        let rate: Vec<f64> = inc.iter().map(|x| x / dt).collect();
        let p = welch(&rate, dt, 1024).unwrap();
        // The median of chi-squared bins sits below their mean: over many segments
        // the average is nearly normal, so the median is the mean here.
        let level = median_level(&p, 1.0, 90.0).unwrap();
        let got = noise_density(level);
        assert!(
            (got / n - 1.0).abs() < 0.02,
            "seed {seed}: N = {got} for {n}"
        );
    }
}

/// A gyro-like run (Q, N, K): the band chosen from the true polynomial avoids the Q
/// rise and the K fall, and its level gives N back; the term PSDs match the spectrum at
/// both ends.
#[test]
fn white_band_reads_n_between_q_and_k() {
    let spec = NoiseSpec {
        q: 2e-3,
        n: 0.02,
        k: 2e-3,
        ..NoiseSpec::default()
    };
    let dt = 0.004;
    let inc = simulate(&spec, dt, 1 << 20, 3);
    let rate: Vec<f64> = inc.iter().map(|x| x / dt).collect();
    let p = welch(&rate, dt, segment_for(rate.len())).unwrap();
    assert_eq!(p.segment_len, 16384);
    let reading = read_white(&p, &spec.coefficients(), dt).unwrap();
    let (lo, hi) = (reading.lo_hz, reading.hi_hz);
    // K^2 / (2 pi f)^2 = N^2 / 10 at f = sqrt(10) K / (2 pi N); Q's 4 Q^2 sin^2 / dt =
    // N^2 / 10 near f = N / (sqrt(40) pi Q sqrt(dt)) (sin x ~ x).
    let f_k = 10f64.sqrt() * 2e-3 / (2.0 * std::f64::consts::PI * 0.02);
    let f_q = 0.02 / (40f64.sqrt() * std::f64::consts::PI * 2e-3 * dt.sqrt());
    let bin = p.freq_hz[1];
    assert!(lo >= f_k && lo <= f_k + bin, "{lo} vs {f_k}");
    assert!(hi <= f_q * 1.01 && hi > f_q * 0.9, "{hi} vs {f_q}");
    let got = reading.n();
    assert!((got / 0.02 - 1.0).abs() < 0.03, "N = {got}");
    // One-sided spectrum = twice the two-sided terms, at the top and the bottom.
    for f in [0.05, 100.0] {
        let band = median_level(&p, f * 0.9, f * 1.1).unwrap();
        let (w, rest) = term_psd(&spec.coefficients(), f, dt);
        let r = band / (2.0 * (w + rest));
        assert!(
            (r - 1.0).abs() < 0.25,
            "f = {f}: {band} vs model, ratio {r}"
        );
    }
    assert_eq!(segment_for(200), 128);
    assert_eq!(segment_for(1 << 16), 1024);
}

#[test]
fn bad_input_is_an_error() {
    assert_eq!(
        welch(&[1.0; 100], 0.1, 4),
        Err(SpectrumError::SegmentTooShort(4))
    );
    assert!(matches!(
        welch(&[1.0; 10], 0.1, 16),
        Err(SpectrumError::TooFewSamples { .. })
    ));
    assert_eq!(
        welch(&[1.0; 100], 0.0, 16),
        Err(SpectrumError::BadInterval(0.0))
    );
    let mut v = vec![1.0; 100];
    v[7] = f64::NAN;
    assert_eq!(welch(&v, 0.1, 16), Err(SpectrumError::NonFinite(7)));
}

/// White rate noise and a rate random walk of known N and K: the white level is read over
/// the whole band where N leads (from where K^2 / (2 pi f)^2 = N^2 / 10 up to 0.8 of the
/// Nyquist frequency, over three decades), and gives the true N within 2 %, as the fit does.
#[test]
fn the_white_level_is_read_over_the_whole_flat_band() {
    let (n, k, dt) = (0.02, 2e-3, 0.004);
    let spec = NoiseSpec {
        n,
        k,
        ..NoiseSpec::default()
    };
    let f_k = 10f64.sqrt() * k / (2.0 * std::f64::consts::PI * n);
    for seed in 0..3 {
        let inc = simulate(&spec, dt, 1 << 20, 40 + seed);
        let series = crate::Series::new(inc.clone(), dt, crate::SampleKind::Increments).unwrap();
        let curve = crate::analyze(&series, &crate::AnalysisOptions::default()).unwrap();
        let fit = crate::fit_curve(&curve, &crate::FitOptions::default()).unwrap();
        let fit_n = fit.coefficients.get(Term::N).unwrap();
        let rate: Vec<f64> = inc.iter().map(|x| x / dt).collect();
        let p = welch(&rate, dt, segment_for(rate.len())).unwrap();
        let w = read_white(&p, &fit.coefficients, dt).unwrap();
        println!(
            "seed {seed}: spectrum N {:.5e}, fit N {fit_n:.5e}, truth {n:e}, over {:.3}..{:.2} Hz",
            w.n(),
            w.lo_hz,
            w.hi_hz
        );
        assert!(
            w.lo_hz < 2.0 * f_k && w.hi_hz > 0.75 / dt * 0.5,
            "{w:?}, f_k {f_k}"
        );
        assert!((w.n() / n - 1.0).abs() < 0.02, "seed {seed}: {w:?}");
        assert!((fit_n / n - 1.0).abs() < 0.02, "seed {seed}: fit N {fit_n}");
        assert!((w.n() / fit_n - 1.0).abs() < 0.02, "seed {seed}");
    }
}
