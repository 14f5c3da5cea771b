//! The preprocessing steps, each on a rate series (see the module's documentation).

use super::gaps::Segments;
use super::spec::{Detrend, Outliers, PreprocessError};

/// `rate` without its first `start` and last `end` samples; at least 2 must stay.
pub fn trim(mut rate: Vec<f64>, start: usize, end: usize) -> Result<Vec<f64>, PreprocessError> {
    let samples = rate.len();
    let trimmed = start.saturating_add(end);
    if samples < trimmed.saturating_add(2) {
        return Err(PreprocessError::TrimTooLong { trimmed, samples });
    }
    rate.truncate(samples - end);
    rate.drain(..start);
    Ok(rate)
}

/// Replaces the outliers of `rate` by their window's median and returns their indices.
///
/// The run is cut into `samples / window` windows of (nearly) equal length, each at least
/// `o.window` long. In each, a sample `x` is an outlier when
/// `|x - median| > o.factor * 1.4826 * MAD`, MAD the median of `|x - median|` (Hampel's
/// identifier; 1.4826 MAD is the standard deviation of normal noise). Where the MAD is 0
/// (a quantised rate whose codes are mostly one value), `1.2533 x` the mean absolute
/// deviation from the median stands in for it (the same standard deviation for normal
/// noise; a spike of size A raises it by only A / window, so a burst of spikes cannot hide
/// itself as it would in the standard deviation), but never less than one quantum (the
/// smallest nonzero deviation): a code one step from the usual one is not a spike.
pub fn outliers(rate: &mut [f64], o: Outliers) -> Vec<usize> {
    find_outliers(rate, o)
        .into_iter()
        .map(|(i, median)| {
            rate[i] = median;
            i
        })
        .collect()
}

/// The outliers of `rate` as [`outliers`] finds them, each with its window's median; the
/// rate is left as it is.
fn find_outliers(rate: &[f64], o: Outliers) -> Vec<(usize, f64)> {
    let n = rate.len();
    let windows = (n / o.window).max(1);
    let mut found = Vec::new();
    let mut scratch = Vec::with_capacity(2 * o.window);
    for w in 0..windows {
        let (lo, hi) = (w * n / windows, (w + 1) * n / windows);
        let block = &rate[lo..hi];
        let Some(median) = median(block.iter().copied(), &mut scratch) else {
            continue;
        };
        let mad = median_of_abs_dev(block, median, &mut scratch);
        let scale = if mad > 0.0 {
            1.4826 * mad
        } else {
            quantised_scale(block, median)
        };
        if scale.is_nan() || scale <= 0.0 {
            continue;
        }
        let limit = o.factor * scale;
        found.extend(
            block
                .iter()
                .enumerate()
                .filter(|(_, x)| (*x - median).abs() > limit)
                .map(|(i, _)| (lo + i, median)),
        );
    }
    found
}

/// The median of `values` (the upper one of the two middle values of an even count),
/// `None` for none or a NaN among them.
fn median(values: impl Iterator<Item = f64>, scratch: &mut Vec<f64>) -> Option<f64> {
    scratch.clear();
    scratch.extend(values);
    if scratch.is_empty() || scratch.iter().any(|v| v.is_nan()) {
        return None;
    }
    let mid = scratch.len() / 2;
    let (_, m, _) = scratch.select_nth_unstable_by(mid, f64::total_cmp);
    Some(*m)
}

fn median_of_abs_dev(block: &[f64], center: f64, scratch: &mut Vec<f64>) -> f64 {
    median(block.iter().map(|x| (x - center).abs()), scratch).unwrap_or(0.0)
}

/// The scale of a window whose MAD is 0: `1.2533 x` the mean absolute deviation from the
/// median, at least the smallest nonzero deviation (one quantum); 0 for a constant window.
fn quantised_scale(block: &[f64], median: f64) -> f64 {
    let deviations = block.iter().map(|x| (x - median).abs());
    let mean = deviations.clone().sum::<f64>() / block.len() as f64;
    let quantum = deviations
        .filter(|&d| d > 0.0)
        .fold(f64::INFINITY, f64::min);
    if quantum.is_finite() {
        (1.2533 * mean).max(quantum)
    } else {
        0.0
    }
}

/// Removes from `rate` (interval `dt_s`) its least-squares polynomial of time of the
/// degree `kind` gives, and returns that polynomial's coefficients `c[k]` of `t^k`, t in s
/// from the first sample (so `c[1]` is the drift in unit/s per s).
///
/// The fit is made in `x = (i - c) / h`, the sample index centred and scaled to [-1, 1],
/// where the normal equations are well conditioned (odd sums of x vanish), then expanded
/// into powers of t.
pub fn detrend(rate: &mut [f64], dt_s: f64, kind: Detrend) -> Result<Vec<f64>, PreprocessError> {
    detrend_segments(rate, dt_s, kind, &Segments::whole())
}

/// [`detrend`] of a run split at its gaps: each sample at its own time (the gaps'
/// missing samples counted), so the polynomial is that of the whole run's time.
pub fn detrend_segments(
    rate: &mut [f64],
    dt_s: f64,
    kind: Detrend,
    segments: &Segments,
) -> Result<Vec<f64>, PreprocessError> {
    let n = rate.len();
    let degree = kind.degree();
    if n < degree + 2 {
        return Err(PreprocessError::DetrendTooShort {
            kind,
            needed: degree + 2,
            samples: n,
        });
    }
    let (c, h) = time_axis(n, segments);
    let x = |i: usize| (segments.position(i) - c) / h;
    // Sums of x^k (k = 0..4) and of x^k r (k = 0..2).
    let (mut sx, mut sr) = ([0.0f64; 5], [0.0f64; 3]);
    for (i, &r) in rate.iter().enumerate() {
        let xi = x(i);
        let mut p = 1.0;
        for k in 0..5 {
            sx[k] += p;
            if k < 3 {
                sr[k] += p * r;
            }
            p *= xi;
        }
    }
    let a = match kind {
        Detrend::Linear => solve(&[[sx[0], sx[1]], [sx[1], sx[2]]], [sr[0], sr[1]]).to_vec(),
        Detrend::Quadratic => solve(
            &[
                [sx[0], sx[1], sx[2]],
                [sx[1], sx[2], sx[3]],
                [sx[2], sx[3], sx[4]],
            ],
            [sr[0], sr[1], sr[2]],
        )
        .to_vec(),
    };
    for (i, r) in rate.iter_mut().enumerate() {
        let xi = x(i);
        *r -= a.iter().rev().fold(0.0, |acc, &ak| acc * xi + ak);
    }
    let a2 = a.get(2).copied().unwrap_or(0.0);
    Ok(powers_of_t([a[0], a[1], a2], degree, dt_s, (c, h)))
}

/// [`detrend_segments`] and the temperature slope fitted together: the least-squares
/// `c0 + c1 t (+ c2 t^2) + k (T - T0)` of the rate, removed whole. Returns the polynomial's
/// coefficients (as [`detrend`]'s) and k (rate unit per temperature unit). Fitted apart,
/// a temperature that ramps with time would be read as a drift or a drift as a slope.
pub fn detrend_with_temperature(
    rate: &mut [f64],
    dt_s: f64,
    kind: Detrend,
    segments: &Segments,
    temperature: &[f64],
    t0: f64,
) -> Result<(Vec<f64>, f64), PreprocessError> {
    let n = rate.len();
    let degree = kind.degree();
    if n < degree + 3 {
        return Err(PreprocessError::DetrendTooShort {
            kind,
            needed: degree + 3,
            samples: n,
        });
    }
    let (c, h) = time_axis(n, segments);
    let pos = |i: usize| segments.position(i);
    // The temperature scaled as the time is: about the mean, by its largest deviation.
    let spread = temperature
        .iter()
        .map(|t| (t - t0).abs())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let basis = |i: usize| -> [f64; 4] {
        let x = (pos(i) - c) / h;
        let u = (temperature[i] - t0) / spread;
        match degree {
            1 => [1.0, x, u, 0.0],
            _ => [1.0, x, x * x, u],
        }
    };
    let k = degree + 2;
    let mut m = [[0.0f64; 4]; 4];
    let mut b = [0.0f64; 4];
    for (i, &r) in rate.iter().enumerate() {
        let f = basis(i);
        for p in 0..k {
            b[p] += f[p] * r;
            for q in 0..k {
                m[p][q] += f[p] * f[q];
            }
        }
    }
    let a: Vec<f64> = if k == 3 {
        let m3 = [
            [m[0][0], m[0][1], m[0][2]],
            [m[1][0], m[1][1], m[1][2]],
            [m[2][0], m[2][1], m[2][2]],
        ];
        solve(&m3, [b[0], b[1], b[2]]).to_vec()
    } else {
        solve(&m, b).to_vec()
    };
    if a.iter().any(|v| !v.is_finite()) {
        return Err(PreprocessError::ConstantTemperature(String::new()));
    }
    for (i, r) in rate.iter_mut().enumerate() {
        let f = basis(i);
        *r -= (0..k).map(|p| a[p] * f[p]).sum::<f64>();
    }
    let a2 = if degree == 2 { a[2] } else { 0.0 };
    Ok((
        powers_of_t([a[0], a[1], a2], degree, dt_s, (c, h)),
        a[k - 1] / spread,
    ))
}

/// The centre `c` and half-span `h` (in intervals) of the samples' times, so that
/// `x = (position - c) / h` runs over [-1, 1].
fn time_axis(n: usize, segments: &Segments) -> (f64, f64) {
    let (first, last) = (segments.position(0), segments.position(n - 1));
    ((first + last) / 2.0, ((last - first) / 2.0).max(1.0))
}

/// The polynomial `a0 + a1 x + a2 x^2` in `x = (t / dt - c) / h` as coefficients of
/// powers of t (s): `x = alpha t + beta`, `alpha = 1 / (dt h)`, `beta = -c / h`.
fn powers_of_t(a: [f64; 3], degree: usize, dt_s: f64, (c, h): (f64, f64)) -> Vec<f64> {
    let (alpha, beta) = (1.0 / (dt_s * h), -c / h);
    let mut out = vec![
        a[0] + a[1] * beta + a[2] * beta * beta,
        a[1] * alpha + 2.0 * a[2] * alpha * beta,
    ];
    if degree == 2 {
        out.push(a[2] * alpha * alpha);
    }
    out
}

/// Solves the small symmetric positive definite system `m a = b` (Gaussian elimination
/// with partial pivoting).
fn solve<const K: usize>(m: &[[f64; K]; K], b: [f64; K]) -> [f64; K] {
    let mut m = *m;
    let mut b = b;
    for col in 0..K {
        let pivot = (col..K)
            .max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))
            .unwrap_or(col);
        m.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..K {
            let f = m[row][col] / m[col][col];
            let pivot_row = m[col];
            for (x, p) in m[row].iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut a = [0.0; K];
    for row in (0..K).rev() {
        let s: f64 = (row + 1..K).map(|k| m[row][k] * a[k]).sum();
        a[row] = (b[row] - s) / m[row][row];
    }
    a
}

/// The means of consecutive groups of `factor` samples of `rate` (a last partial group
/// dropped); at least 2 groups must come out.
pub fn average(rate: &[f64], factor: usize) -> Result<Vec<f64>, PreprocessError> {
    if factor == 0 {
        return Err(PreprocessError::AverageZero);
    }
    let groups = rate.len() / factor;
    if groups < 2 {
        return Err(PreprocessError::AverageTooLong {
            factor,
            samples: rate.len(),
            groups,
        });
    }
    Ok(rate
        .chunks_exact(factor)
        .map(|g| g.iter().sum::<f64>() / factor as f64)
        .collect())
}
