//! The cumulative output ("phase") every estimator works on.
//!
//! All estimators are finite differences of the cumulative output
//! `theta_k = sum_{i<k} N(t_i)` (docs/method.md §2). Two numerical rules hold here:
//!
//! * **The mean is removed before integrating.** A constant rate (a gyro's bias, the Earth
//!   rate, gravity on an accelerometer) makes `theta` grow linearly, and the second
//!   difference `theta_{k+2l} - 2 theta_{k+l} + theta_k` of a 3-hour run would be the small
//!   difference of numbers a million times larger: digits lost in floating point. The
//!   difference operators cancel any linear term exactly, so removing it changes nothing
//!   but the rounding.
//! * **Integer codes are summed exactly.** Pendulum accelerometers and FOGs output integer
//!   code increments. They are summed in `i64` after subtracting the integer nearest to
//!   their mean, and the sums (a random walk that stays far below 2^53) are stored as
//!   `f64` integers, which are exact: every difference of them taken later is exact too,
//!   so the variance of integer data carries no accumulated rounding at all.
//!   Floating-point samples are summed with Neumaier's compensated summation.

use crate::series::{F64_EXACT_INT, SampleKind, Samples, Series, SeriesError};

/// Cumulative output `p_0 = 0, p_1, ..., p_L` in sample units (mean rate removed), and the
/// factor that turns `(p_{k+m} - p_k) / m` into the physical rate.
#[derive(Debug, Clone)]
pub(crate) struct Phase {
    pub data: PhaseData,
    pub to_rate: f64,
}

/// How the cumulative output is stored.
#[derive(Debug, Clone)]
pub(crate) enum PhaseData {
    /// Integer codes whose sums stay below [`SMALL_LIMIT`]: 4 bytes a value, half the memory
    /// traffic of `f64`, and every difference up to the third is exact in `i32`.
    Small(Vec<i32>),
    /// Everything else, as `f64` (exact integers for codes below 2^53).
    Wide(Vec<f64>),
}

/// Bound of `|p|` for [`PhaseData::Small`]: a third difference (weights 1 3 3 1) of such
/// values stays below 2^30 in magnitude.
pub(crate) const SMALL_LIMIT: i64 = 1 << 27;

impl Phase {
    /// Number of intervals `L`.
    pub fn intervals(&self) -> usize {
        match &self.data {
            PhaseData::Small(v) => v.len() - 1,
            PhaseData::Wide(v) => v.len() - 1,
        }
    }

    /// The values as `f64` (borrowed when they are stored so).
    pub fn as_f64(&self) -> std::borrow::Cow<'_, [f64]> {
        match &self.data {
            PhaseData::Small(v) => v.iter().map(|&p| p as f64).collect(),
            PhaseData::Wide(v) => std::borrow::Cow::Borrowed(v),
        }
    }

    /// `p_i`.
    pub fn at(&self, i: usize) -> f64 {
        match &self.data {
            PhaseData::Small(v) => v[i] as f64,
            PhaseData::Wide(v) => v[i],
        }
    }
}

/// The factor from `(p_{k+m} - p_k) / m` to the physical rate.
fn rate_factor(series: &Series) -> f64 {
    match series.kind() {
        SampleKind::Rate => series.scale(),
        SampleKind::Increments | SampleKind::Angle => series.scale() / series.dt_s(),
    }
}

/// The cumulative output of `series`, which is used up: floating-point samples become their
/// cumulative sum in place, so a long recording is never held twice.
pub(crate) fn into_phase(series: Series) -> Result<Phase, SeriesError> {
    let mut to_rate = rate_factor(&series);
    let kind = series.kind();
    let data = match series.samples {
        Samples::Float(v) => {
            let mut p = match kind {
                SampleKind::Angle => detrend_angle(v),
                SampleKind::Rate | SampleKind::Increments => integrate_floats(v),
            };
            to_rate *= normalize(&mut p);
            PhaseData::Wide(p)
        }
        Samples::Int(v) => integrate_ints(&v, kind)?,
    };
    Ok(Phase { data, to_rate })
}

/// Magnitudes of the cumulative output beyond `2^±NORMAL_EXPONENT` are scaled into range.
const NORMAL_EXPONENT: i32 = 200;

/// Scales `p` by a power of two (exactly) when its largest magnitude lies beyond
/// `2^±NORMAL_EXPONENT`, so that the squares the estimators sum neither overflow nor
/// underflow (rates near 1e154 or 1e-154); returns the factor the results take back (1
/// for ordinary data, which is left untouched).
fn normalize(p: &mut [f64]) -> f64 {
    let max = p.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if max == 0.0 || !max.is_finite() {
        return 1.0;
    }
    let e = max.log2().floor() as i32;
    if e.abs() <= NORMAL_EXPONENT {
        return 1.0;
    }
    // Two steps, as 2^-e alone may itself not be representable.
    let (a, b) = (-e / 2, -e - (-e / 2));
    let (fa, fb) = (2f64.powi(a), 2f64.powi(b));
    for x in p.iter_mut() {
        *x = *x * fa * fb;
    }
    2f64.powi(-a) * 2f64.powi(-b)
}

/// The cumulative output of `series`, which is kept (floating-point samples are copied
/// first; integer codes are summed into a new vector either way).
pub(crate) fn phase(series: &Series) -> Result<Phase, SeriesError> {
    match &series.samples {
        Samples::Float(_) => into_phase(series.clone()),
        Samples::Int(v) => Ok(Phase {
            data: integrate_ints(v, series.kind())?,
            to_rate: rate_factor(series),
        }),
    }
}

/// The cumulative output of integer codes of `kind` (angle codes differenced first).
fn integrate_ints(v: &[i64], kind: SampleKind) -> Result<PhaseData, SeriesError> {
    match kind {
        SampleKind::Angle => {
            let mut inc = Vec::with_capacity(v.len() - 1);
            for (i, w) in v.windows(2).enumerate() {
                inc.push(w[1].checked_sub(w[0]).ok_or(SeriesError::Overflow(i + 1))?);
            }
            integrate_codes(&inc)
        }
        SampleKind::Rate | SampleKind::Increments => integrate_codes(v),
    }
}

/// Exact integration of integer increments after removing the integer nearest to their
/// mean. The partial sums are written as `i32` when they stay below [`SMALL_LIMIT`], as
/// `f64` below 2^53 (integer additions there are exact in any order), or the series is
/// rejected as overflowing. Two passes over the codes, split across threads where enabled:
/// range and sum; then each chunk's partial sums relative to its start, the chunks' carries
/// added afterwards.
fn integrate_codes(v: &[i64]) -> Result<PhaseData, SeriesError> {
    let chunk = chunk_len(v.len());
    let parts = map_chunks(v, chunk, |c| {
        c.iter()
            .fold((i64::MAX, i64::MIN, 0i64), |(lo, hi, sum), &x| {
                (lo.min(x), hi.max(x), sum.wrapping_add(x))
            })
    });
    let lo = parts.iter().map(|p| p.0).min().unwrap_or(0);
    let hi = parts.iter().map(|p| p.1).max().unwrap_or(0);
    let n = v.len() as i128;
    let total: i128 = if (hi as i128).abs().max((lo as i128).abs()) * n < i64::MAX as i128 {
        parts.iter().map(|p| p.2 as i128).sum() // no partial sum wrapped
    } else {
        v.iter().map(|&x| x as i128).sum()
    };
    // Nearest integer to total / n, rounding half away from zero.
    let offset = (2 * total + total.signum() * n) / (2 * n);
    let worst = (hi as i128 - offset).abs().max((lo as i128 - offset).abs()) * n;
    if worst >= i64::MAX as i128 / 2 {
        return Err(SeriesError::Overflow(0));
    }
    let offset = offset as i64; // |offset| <= max |x|, and no partial sum below overflows
    let local = |out: &mut [i32], x: &[i64], start: i64| {
        let (mut acc, mut lo, mut hi) = (start, start, start);
        for (o, &xi) in out.iter_mut().zip(x) {
            acc += xi - offset;
            lo = lo.min(acc);
            hi = hi.max(acc);
            *o = acc as i32; // exact when the range check below passes
        }
        (acc, lo, hi)
    };
    let mut small = vec![0i32; v.len() + 1];
    let zeros = vec![0i64; v.len().div_ceil(chunk)];
    let stats = fill_chunks(&mut small[1..], v, chunk, &zeros, local);
    let mut carries = Vec::with_capacity(stats.len());
    let (mut carry, mut peak, mut local_peak) = (0i64, 0i64, 0i64);
    for &(sum, lo, hi) in &stats {
        carries.push(carry);
        peak = peak.max((carry + lo).abs()).max((carry + hi).abs());
        local_peak = local_peak.max(lo.abs()).max(hi.abs());
        carry += sum;
    }
    if peak < SMALL_LIMIT && local_peak < i32::MAX as i64 {
        // Every local sum fitted in i32; shift each chunk by its carry.
        add_carries(&mut small[1..], chunk, &carries);
        return Ok(PhaseData::Small(small));
    }
    drop(small);
    if (peak as f64) >= F64_EXACT_INT {
        return Err(SeriesError::Overflow(0));
    }
    let mut wide = vec![0.0; v.len() + 1];
    fill_chunks(
        &mut wide[1..],
        v,
        chunk,
        &carries,
        |out: &mut [f64], x: &[i64], start: i64| {
            let mut acc = start;
            for (o, &xi) in out.iter_mut().zip(x) {
                acc += xi - offset;
                *o = acc as f64;
            }
        },
    );
    Ok(PhaseData::Wide(wide))
}

fn chunk_len(n: usize) -> usize {
    #[cfg(feature = "parallel")]
    let threads = rayon::current_num_threads().max(1);
    #[cfg(not(feature = "parallel"))]
    let threads = 1;
    n.div_ceil(threads).max(1 << 16)
}

fn map_chunks<T: Send>(v: &[i64], chunk: usize, f: impl Fn(&[i64]) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        v.par_chunks(chunk).map(f).collect()
    }
    #[cfg(not(feature = "parallel"))]
    v.chunks(chunk).map(f).collect()
}

/// `f(out_chunk, v_chunk, start)` for matching chunks and their start values, collecting
/// what each returns.
fn fill_chunks<T: Send, R: Send>(
    out: &mut [T],
    v: &[i64],
    chunk: usize,
    starts: &[i64],
    f: impl Fn(&mut [T], &[i64], i64) -> R + Sync + Send,
) -> Vec<R> {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        out.par_chunks_mut(chunk)
            .zip(v.par_chunks(chunk))
            .zip(starts)
            .map(|((o, x), &s)| f(o, x, s))
            .collect()
    }
    #[cfg(not(feature = "parallel"))]
    out.chunks_mut(chunk)
        .zip(v.chunks(chunk))
        .zip(starts)
        .map(|((o, x), &s)| f(o, x, s))
        .collect()
}

/// Adds `carries[i]` to every value of chunk `i` (the caller checked that the sums stay
/// below [`SMALL_LIMIT`], so the carries fit in `i32`).
fn add_carries(out: &mut [i32], chunk: usize, carries: &[i64]) {
    let add = |(o, &c): (&mut [i32], &i64)| {
        if c != 0 {
            let c = c as i32;
            for x in o.iter_mut() {
                *x += c;
            }
        }
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        out.par_chunks_mut(chunk).zip(carries).for_each(add);
    }
    #[cfg(not(feature = "parallel"))]
    out.chunks_mut(chunk).zip(carries).for_each(add);
}

/// Neumaier-compensated running sum of `x_i - mean(x)`, written over its input: `v[k]`
/// becomes the sum before sample `k`, and the total is appended (one more slot: on Linux a
/// large block grows in place).
fn integrate_floats(mut v: Vec<f64>) -> Vec<f64> {
    let mean = mean(&v);
    let mut sum = Neumaier::default();
    for slot in &mut v {
        let x = *slot;
        *slot = sum.value();
        sum.add(x - mean);
    }
    v.reserve_exact(1);
    v.push(sum.value());
    v
}

/// The mean of `v`: eight running sums a block of 4096 (they vectorise), the blocks'
/// sums added with [`Neumaier`]'s compensation. Its rounding (about 512 ulps of a block's
/// sum at worst) only shifts the level taken out before integrating, which the
/// estimators' differences cancel.
pub(crate) fn mean(v: &[f64]) -> f64 {
    const LANES: usize = 8;
    let mut total = Neumaier::default();
    for block in v.chunks(4096) {
        let mut lanes = [0.0f64; LANES];
        let mut rows = block.chunks_exact(LANES);
        for row in &mut rows {
            for (lane, &x) in lanes.iter_mut().zip(row) {
                *lane += x;
            }
        }
        let rest: f64 = rows.remainder().iter().sum();
        total.add(lanes.iter().sum::<f64>() + rest);
    }
    total.value() / v.len() as f64
}

/// Angle samples with the straight line through the first and last sample removed (the
/// mean rate, taken out without integrating anything), written over the input.
fn detrend_angle(mut v: Vec<f64>) -> Vec<f64> {
    let n = v.len() - 1;
    let (first, slope) = (v[0], (v[n] - v[0]) / n as f64);
    for (k, x) in v.iter_mut().enumerate() {
        *x = (*x - first) - k as f64 * slope;
    }
    v
}

/// Neumaier's compensated summation (improved Kahan): the running sum and the rounding
/// error it has lost so far.
#[derive(Debug, Default, Clone, Copy)]
pub(crate) struct Neumaier {
    sum: f64,
    lost: f64,
}

impl Neumaier {
    #[inline(always)]
    pub(crate) fn add(&mut self, x: f64) {
        let t = self.sum + x;
        // The larger in magnitude first; chosen by a select, not a branch (the operands'
        // order is the same as a branch's, so the sums are too).
        let sum_larger = self.sum.abs() >= x.abs();
        let big = if sum_larger { self.sum } else { x };
        let small = if sum_larger { x } else { self.sum };
        self.lost += (big - t) + small;
        self.sum = t;
    }

    pub(crate) fn value(&self) -> f64 {
        self.sum + self.lost
    }
}

#[cfg(test)]
#[path = "phase_tests.rs"]
mod tests;
