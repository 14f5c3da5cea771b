//! The power spectral density of a channel's rate by Welch's method (P. D. Welch, IEEE
//! Trans. Audio Electroacoust. 15 (1967) 70-73): Hann-windowed segments overlapping by
//! half, each segment's periodogram `|X_k|^2 / (fs sum w^2)`, averaged, and made one-sided
//! (the bins between 0 and the Nyquist frequency doubled).
//!
//! The white rate noise of the Allan polynomial, `sigma^2 = N^2 / tau`, is a flat spectrum:
//! a rate of variance `N^2 / dt` per sample has the one-sided PSD `S = 2 N^2` (two-sided
//! `N^2`, IEEE Std 952's convention), so `N = sqrt(S / 2)`: [`noise_density`].

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// Why a spectrum could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    #[error("a Welch segment needs at least 8 samples (asked for {0})")]
    SegmentTooShort(usize),
    #[error("{samples} samples are fewer than one segment of {segment}")]
    TooFewSamples { samples: usize, segment: usize },
    #[error("the sample interval dt = {0} s must be a finite number > 0")]
    BadInterval(f64),
    #[error("sample {0} is not a finite number")]
    NonFinite(usize),
}

/// A one-sided PSD: `psd[k]` (rate unit^2 / Hz) at `freq_hz[k]`, from `segments` averaged
/// segments of `segment_len` samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    pub freq_hz: Vec<f64>,
    pub psd: Vec<f64>,
    pub segments: usize,
    pub segment_len: usize,
}

/// Welch's one-sided PSD of `rate` (samples every `dt_s`), segments of `segment_len`
/// samples overlapping by half, each with its mean removed and a Hann window.
pub fn welch(rate: &[f64], dt_s: f64, segment_len: usize) -> Result<Psd, SpectrumError> {
    if segment_len < 8 {
        return Err(SpectrumError::SegmentTooShort(segment_len));
    }
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(SpectrumError::BadInterval(dt_s));
    }
    if rate.len() < segment_len {
        return Err(SpectrumError::TooFewSamples {
            samples: rate.len(),
            segment: segment_len,
        });
    }
    if let Some(i) = rate.iter().position(|x| !x.is_finite()) {
        return Err(SpectrumError::NonFinite(i));
    }
    let n = segment_len;
    // Periodic Hann window (the one whose half-overlapped copies sum to a constant).
    let window: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
        .collect();
    let power: f64 = window.iter().map(|w| w * w).sum();
    let fft = FftPlanner::new().plan_fft_forward(n);
    let step = n / 2;
    let starts: Vec<usize> = (0..=(rate.len() - n) / step).map(|s| s * step).collect();
    let mut acc = vec![0.0; n / 2 + 1];
    let mut buf = vec![Complex::new(0.0, 0.0); n];
    for &s in &starts {
        let seg = &rate[s..s + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for ((b, &x), &w) in buf.iter_mut().zip(seg).zip(&window) {
            *b = Complex::new((x - mean) * w, 0.0);
        }
        fft.process(&mut buf);
        for (a, b) in acc.iter_mut().zip(&buf) {
            *a += b.norm_sqr();
        }
    }
    let fs = 1.0 / dt_s;
    let scale = 1.0 / (fs * power * starts.len() as f64);
    let psd = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            // One-sided: the bins strictly between 0 and Nyquist carry both halves.
            let both = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
            a * scale * both
        })
        .collect();
    Ok(Psd {
        freq_hz: (0..=n / 2).map(|k| k as f64 * fs / n as f64).collect(),
        psd,
        segments: starts.len(),
        segment_len: n,
    })
}

/// The median of the PSD over `lo_hz <= f <= hi_hz` (a flat stretch's level, robust to
/// spurs), or `None` when no bin lies there.
pub fn median_level(psd: &Psd, lo_hz: f64, hi_hz: f64) -> Option<f64> {
    let mut v: Vec<f64> = psd
        .freq_hz
        .iter()
        .zip(&psd.psd)
        .filter(|(f, _)| **f >= lo_hz && **f <= hi_hz && **f > 0.0)
        .map(|(_, s)| *s)
        .collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    Some(if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    })
}

/// The white rate noise coefficient `N` (rate unit x sqrt(s), i.e. rate unit / sqrt(Hz))
/// of a flat one-sided PSD level `s` (rate unit^2 / Hz): `N = sqrt(s / 2)`.
pub fn noise_density(s: f64) -> f64 {
    (s / 2.0).sqrt()
}

#[cfg(test)]
mod tests {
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
}
