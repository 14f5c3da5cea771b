//! The power spectral density of a channel's rate by Welch's method (P. D. Welch, IEEE
//! Trans. Audio Electroacoust. 15 (1967) 70-73): Hann-windowed segments overlapping by
//! half, each segment's periodogram `|X_k|^2 / (fs sum w^2)`, averaged, and made one-sided
//! (the bins between 0 and the Nyquist frequency doubled).
//!
//! The white rate noise of the Allan polynomial, `sigma^2 = N^2 / tau`, is a flat spectrum:
//! a rate of variance `N^2 / dt` per sample has the one-sided PSD `S = 2 N^2` (two-sided
//! `N^2`, IEEE Std 952's convention), so `N = sqrt(S / 2)`: [`noise_density`].

use rustfft::FftPlanner;

use crate::model::{Coefficients, Term};
use rustfft::num_complex::Complex;

/// Why a spectrum could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    /// A segment length below 8 samples.
    #[error("a Welch segment needs at least 8 samples (asked for {0})")]
    SegmentTooShort(usize),
    /// The rate is shorter than one segment.
    #[error("{samples} samples are fewer than one segment of {segment}")]
    TooFewSamples {
        /// Rate samples given.
        samples: usize,
        /// The segment length asked for.
        segment: usize,
    },
    /// A sample interval that is not finite and > 0 (s).
    #[error("the sample interval dt = {0} s must be a finite number > 0")]
    BadInterval(f64),
    /// A rate sample that is NaN or infinite; holds its 0-based index.
    #[error("sample {0} is not a finite number")]
    NonFinite(usize),
}

/// A one-sided PSD: `psd[k]` (rate unit^2 / Hz) at `freq_hz[k]`, from `segments` averaged
/// segments of `segment_len` samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    /// Bin frequencies, `k fs / segment_len` for k = 0 ..= segment_len / 2 (Hz).
    pub freq_hz: Vec<f64>,
    /// One-sided PSD at each frequency, (rate unit)^2 / Hz.
    pub psd: Vec<f64>,
    /// Segments averaged (half-overlapping).
    pub segments: usize,
    /// Samples per segment (the FFT length).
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

/// The two-sided rate PSD (rate unit^2 / Hz) of the noise terms of `c` at `f_hz`, sampled
/// every `dt_s` (IEEE Std 952-1997 Annex C): Q `4 Q^2 sin^2(pi f dt) / dt`, N `N^2`, B
/// `B^2 / (2 pi f)`, K `K^2 / (2 pi f)^2`, R `R^2 / (2 pi f)^3`. Returns (white, the rest).
pub fn term_psd(c: &Coefficients, f_hz: f64, dt_s: f64) -> (f64, f64) {
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let get = |t: Term| c.get(t).unwrap_or(0.0);
    let q = 4.0 * get(Term::Q).powi(2) * (std::f64::consts::PI * f_hz * dt_s).sin().powi(2) / dt_s;
    let rest = q
        + get(Term::B).powi(2) / w
        + (get(Term::K) / w).powi(2)
        + get(Term::R).powi(2) / w.powi(3);
    (get(Term::N).powi(2), rest)
}

/// The band where white noise rules the fitted polynomial `c`: the longest run of bins of
/// `psd` (below 0.8 of the Nyquist frequency, above the first bin) where `N^2` is at least
/// `WHITE_MARGIN` times the other terms together. `None` when there is none (no N, or no
/// bin where it leads).
pub fn white_band(psd: &Psd, c: &Coefficients, dt_s: f64) -> Option<(f64, f64)> {
    let nyquist = 0.5 / dt_s;
    let mut best: Option<(usize, usize)> = None;
    let mut start: Option<usize> = None;
    let n = psd.freq_hz.len();
    for i in 0..=n {
        let white = i < n && {
            let f = psd.freq_hz[i];
            let (w, rest) = term_psd(c, f, dt_s);
            i > 1 && f <= 0.8 * nyquist && w > 0.0 && w >= WHITE_MARGIN * rest
        };
        match (white, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                if best.is_none_or(|(a, b)| i - s > b - a) {
                    best = Some((s, i));
                }
                start = None;
            }
            _ => {}
        }
    }
    best.filter(|(a, b)| b - a >= 3)
        .map(|(a, b)| (psd.freq_hz[a], psd.freq_hz[b - 1]))
}

/// The white level read off a spectrum over the band of a fitted polynomial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WhiteReading {
    /// The flat stretch the level was read over (Hz).
    pub lo_hz: f64,
    /// Upper end of that stretch (Hz).
    pub hi_hz: f64,
    /// Mean one-sided PSD over the stretch, each of its log-spaced bins weighing the same
    /// (rate unit^2 / Hz).
    pub level: f64,
    /// Welch bins in the stretch.
    pub bins: usize,
    /// Relative standard error of `level`: each Welch bin is a mean of about `segments`
    /// (Hann, half overlap: about 0.95 segments' worth each) chi-squared(2) periodograms,
    /// the log bins' means combined with equal weights.
    pub rel_error: f64,
}

impl WhiteReading {
    /// `N = sqrt(S / 2)` (rate unit / sqrt(Hz)): the white rate noise of the Allan fit.
    pub fn n(&self) -> f64 {
        noise_density(self.level)
    }
}

/// Log-spaced bins per decade of [`read_white`].
pub const LOG_BINS_PER_DECADE: f64 = 10.0;

/// The white level of `psd` over the flat part of [`white_band`] of `c`. The band is cut
/// into log-spaced bins, [`LOG_BINS_PER_DECADE`] a decade (their levels the mean of the
/// Welch bins inside, so every decade weighs the same, not the highest one most), each less
/// the fit's other terms there. The stretch read is the **longest run of consecutive log
/// bins that all agree with their common level**: each bin within three of its standard
/// errors plus [`FLAT_TOLERANCE`] of the run's mean (of equal-weight bins), the run with the
/// smallest sum of squared deviations (in standard errors) among the longest. A roll-off or
/// a rise at either end leaves it out; a bin that happens to read low at the band's edge
/// does not end the stretch (growing from the low end did: on the sample unit's FOG1 it
/// stopped after one log bin, 0.55-0.69 Hz, 3.8 % below the fit, in a band flat from 0.55
/// to 100 Hz). The level is the stretch's mean, `N = sqrt(S / 2)` by [`noise_density`].
pub fn read_white(psd: &Psd, c: &Coefficients, dt_s: f64) -> Option<WhiteReading> {
    let (lo_hz, hi_hz) = white_band(psd, c, dt_s)?;
    let per_bin = 0.95 * psd.segments as f64;
    let log_bins = log_bins(psd, c, dt_s, lo_hz, hi_hz);
    let se = |b: &LogBin| 1.0 / (per_bin * b.count as f64).sqrt();
    // (first, last, sum of squared deviations) of the best run so far.
    let mut best: Option<(usize, usize, f64)> = None;
    for i in 0..log_bins.len() {
        for j in i..log_bins.len() {
            let run = &log_bins[i..=j];
            let mean = run.iter().map(|b| b.level).sum::<f64>() / run.len() as f64;
            if mean.is_nan() || mean <= 0.0 {
                continue;
            }
            let mut dev2 = 0.0;
            let agree = run.iter().all(|b| {
                let d = (b.level / mean - 1.0).abs();
                dev2 += (d / se(b)).powi(2);
                d <= 3.0 * se(b) + FLAT_TOLERANCE
            });
            let better = best.is_none_or(|(a, z, v)| j - i > z - a || (j - i == z - a && dev2 < v));
            if agree && better {
                best = Some((i, j, dev2));
            }
        }
    }
    let (i, j, _) = best?;
    let flat = &log_bins[i..=j];
    let kept = flat.len();
    let level = flat.iter().map(|b| b.level).sum::<f64>() / kept as f64;
    let bins: usize = flat.iter().map(|b| b.count).sum();
    // Var of the equal-weight mean of the log bins' means.
    let var: f64 = flat.iter().map(|b| se(b).powi(2)).sum::<f64>() / (kept * kept) as f64;
    let (first, last) = (flat[0], flat[kept - 1]);
    Some(WhiteReading {
        lo_hz: first.lo_hz,
        hi_hz: last.top_bin_hz,
        level,
        bins,
        rel_error: var.sqrt(),
    })
}

/// How far a log bin may stand from the flat stretch's level beyond three of its standard
/// errors in [`read_white`] (the method's 5 % model accuracy, docs/method.md §4).
pub const FLAT_TOLERANCE: f64 = 0.05;

/// A log-spaced bin of [`read_white`].
#[derive(Debug, Clone, Copy)]
struct LogBin {
    /// The lowest and the highest Welch bin inside (Hz).
    lo_hz: f64,
    top_bin_hz: f64,
    /// Mean one-sided PSD of its Welch bins less the fit's other terms at its centre.
    level: f64,
    /// Welch bins inside.
    count: usize,
}

/// The band `lo_hz..=hi_hz` cut into log bins that each hold a Welch bin.
fn log_bins(psd: &Psd, c: &Coefficients, dt_s: f64, lo_hz: f64, hi_hz: f64) -> Vec<LogBin> {
    let step = 10f64.powf(1.0 / LOG_BINS_PER_DECADE);
    let mut out = Vec::new();
    let mut edge = lo_hz;
    while edge <= hi_hz {
        let top = (edge * step).min(hi_hz * (1.0 + 1e-12));
        let inside: Vec<(f64, f64)> = psd
            .freq_hz
            .iter()
            .zip(&psd.psd)
            .filter(|(f, _)| **f >= edge && (**f < top || (top >= hi_hz && **f <= top)))
            .map(|(f, s)| (*f, *s))
            .collect();
        if let (Some(first), Some(last)) = (inside.first(), inside.last()) {
            // Less the fit's other terms (one-sided: twice the two-sided PSD) at the bin's
            // centre, so that flicker at the band's low end does not lift the level.
            let rest = 2.0 * term_psd(c, (edge * top).sqrt(), dt_s).1;
            let mean = inside.iter().map(|x| x.1).sum::<f64>() / inside.len() as f64;
            out.push(LogBin {
                lo_hz: first.0.max(edge),
                top_bin_hz: last.0,
                level: mean - rest,
                count: inside.len(),
            });
        }
        edge = top;
        if top >= hi_hz {
            break;
        }
    }
    out
}

/// How much white noise must exceed the other terms in [`white_band`].
pub const WHITE_MARGIN: f64 = 10.0;

/// Welch segment length for `samples`: the power of two nearest below `samples / 64` (at
/// least 64 segments' worth of averaging), between 256 and 16384.
pub fn segment_for(samples: usize) -> usize {
    let target = (samples / 64).max(1);
    let mut pow = (1usize << (usize::BITS - 1 - target.leading_zeros())).clamp(256, 16384);
    while pow > samples.max(8) {
        pow /= 2;
    }
    pow
}

#[cfg(test)]
#[path = "spectrum_tests.rs"]
mod tests;
