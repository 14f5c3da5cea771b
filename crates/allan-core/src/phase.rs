//! The cumulative output ("phase") every estimator works on.
//!
//! All estimators are finite differences of the cumulative output
//! `theta_k = sum_{i<k} N(t_i)` (METHOD.md §2). Two numerical rules hold here:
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
    pub p: Vec<f64>,
    pub to_rate: f64,
}

impl Phase {
    /// Number of intervals `L`.
    pub fn intervals(&self) -> usize {
        self.p.len() - 1
    }
}

pub(crate) fn phase(series: &Series) -> Result<Phase, SeriesError> {
    let kind = series.kind();
    let to_rate = match kind {
        SampleKind::Rate => series.scale(),
        SampleKind::Increments | SampleKind::Angle => series.scale() / series.dt_s(),
    };
    let p = match (&series.samples, kind) {
        (Samples::Int(v), SampleKind::Angle) => {
            let mut inc = Vec::with_capacity(v.len() - 1);
            for (i, w) in v.windows(2).enumerate() {
                inc.push(w[1].checked_sub(w[0]).ok_or(SeriesError::Overflow(i + 1))?);
            }
            integrate_codes(&inc)?
        }
        (Samples::Int(v), _) => integrate_codes(v)?,
        (Samples::Float(v), SampleKind::Angle) => detrend_angle(v),
        (Samples::Float(v), _) => integrate_floats(v),
    };
    Ok(Phase { p, to_rate })
}

/// Exact integration of integer increments after removing the integer nearest to their
/// mean. When every partial sum is bounded by `L * max |x - offset| < 2^53`, the sums are
/// formed directly in `f64`, where integer additions below 2^53 are exact (and can be
/// split across threads, since their order does not matter); otherwise in checked `i64`.
fn integrate_codes(v: &[i64]) -> Result<Vec<f64>, SeriesError> {
    let (lo, hi) = v
        .iter()
        .fold((i64::MAX, i64::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    let n = v.len() as i128;
    let total: i128 = if (hi as i128).abs().max((lo as i128).abs()) * n < i64::MAX as i128 {
        v.iter().sum::<i64>() as i128
    } else {
        v.iter().map(|&x| x as i128).sum()
    };
    // Nearest integer to total / n, rounding half away from zero.
    let offset = (2 * total + total.signum() * n) / (2 * n);
    let bound = (hi as i128 - offset).abs().max((lo as i128 - offset).abs()) * n;
    let exact_in_f64 = F64_EXACT_INT as i128;
    if bound < exact_in_f64
        && (hi as i128).abs() < exact_in_f64
        && (lo as i128).abs() < exact_in_f64
    {
        let off = offset as f64;
        let mut p = vec![0.0; v.len() + 1];
        prefix_sum_exact(v, off, &mut p[1..]);
        return Ok(p);
    }
    let offset = i64::try_from(offset).map_err(|_| SeriesError::Overflow(0))?;
    let mut p = Vec::with_capacity(v.len() + 1);
    p.push(0.0);
    let mut acc: i64 = 0;
    for (i, &x) in v.iter().enumerate() {
        acc = x
            .checked_sub(offset)
            .and_then(|d| acc.checked_add(d))
            .ok_or(SeriesError::Overflow(i))?;
        let value = acc as f64;
        if value.abs() > F64_EXACT_INT {
            return Err(SeriesError::Overflow(i));
        }
        p.push(value);
    }
    Ok(p)
}

/// `out[i] = sum_{j<=i} (v[j] - off)`, exact because every term and partial sum is an
/// integer below 2^53 (checked by the caller).
fn prefix_sum_exact(v: &[i64], off: f64, out: &mut [f64]) {
    let serial = |v: &[i64], out: &mut [f64]| {
        let mut acc = 0.0;
        for (o, &x) in out.iter_mut().zip(v) {
            acc += x as f64 - off;
            *o = acc;
        }
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        let chunk = v
            .len()
            .div_ceil(rayon::current_num_threads().max(1))
            .max(1 << 16);
        out.par_chunks_mut(chunk)
            .zip(v.par_chunks(chunk))
            .for_each(|(o, x)| serial(x, o));
        let mut carry = 0.0;
        let carries: Vec<f64> = out
            .chunks(chunk)
            .map(|c| {
                let before = carry;
                carry += c[c.len() - 1];
                before
            })
            .collect();
        out.par_chunks_mut(chunk)
            .zip(carries)
            .skip(1)
            .for_each(|(o, c)| o.iter_mut().for_each(|x| *x += c));
    }
    #[cfg(not(feature = "parallel"))]
    serial(v, out);
}

/// Neumaier-compensated running sum of `x_i - mean(x)`.
fn integrate_floats(v: &[f64]) -> Vec<f64> {
    let mean = compensated_sum(v.iter().copied()) / v.len() as f64;
    let mut p = Vec::with_capacity(v.len() + 1);
    p.push(0.0);
    let (mut sum, mut comp) = (0.0f64, 0.0f64);
    for &x in v {
        let term = x - mean;
        let t = sum + term;
        comp += if sum.abs() >= term.abs() {
            (sum - t) + term
        } else {
            (term - t) + sum
        };
        sum = t;
        p.push(sum + comp);
    }
    p
}

/// Angle samples with the straight line through the first and last sample removed: the
/// mean rate, taken out without integrating anything.
fn detrend_angle(v: &[f64]) -> Vec<f64> {
    let n = v.len() - 1;
    let slope = (v[n] - v[0]) / n as f64;
    v.iter()
        .enumerate()
        .map(|(k, &x)| (x - v[0]) - k as f64 * slope)
        .collect()
}

/// Neumaier's compensated sum.
pub(crate) fn compensated_sum(values: impl Iterator<Item = f64>) -> f64 {
    let (mut sum, mut comp) = (0.0f64, 0.0f64);
    for x in values {
        let t = sum + x;
        comp += if sum.abs() >= x.abs() {
            (sum - t) + x
        } else {
            (x - t) + sum
        };
        sum = t;
    }
    sum + comp
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_phase_is_exact_with_large_bias() {
        // A bias of 10^9 codes per sample: theta would reach 10^15 without mean removal.
        let codes: Vec<i64> = (0..1000).map(|i| 1_000_000_000 + (i % 7) - 3).collect();
        let s = Series::from_codes(codes.clone(), 0.01, SampleKind::Increments).unwrap();
        let ph = phase(&s).unwrap();
        assert_eq!(ph.p.len(), 1001);
        // Second differences equal those of the exact integer sums.
        let mut exact = vec![0i128];
        for &c in &codes {
            exact.push(exact.last().unwrap() + c as i128);
        }
        for k in 0..990 {
            let d_exact = exact[k + 10] - 2 * exact[k + 5] + exact[k];
            let d = ph.p[k + 10] - 2.0 * ph.p[k + 5] + ph.p[k];
            assert_eq!(d, d_exact as f64);
        }
        assert!((ph.to_rate - 100.0).abs() < 1e-12);
    }

    #[test]
    fn angle_and_increments_agree() {
        let inc = [1.5, -0.25, 2.0, 0.75, -1.0];
        let mut ang = vec![10.0];
        for x in inc {
            ang.push(ang.last().unwrap() + x);
        }
        let a = phase(&Series::new(ang, 2.0, SampleKind::Angle).unwrap()).unwrap();
        let b = phase(&Series::new(inc.to_vec(), 2.0, SampleKind::Increments).unwrap()).unwrap();
        for k in 0..a.p.len() {
            assert!((a.p[k] - b.p[k]).abs() < 1e-12, "{k}");
        }
    }

    #[test]
    fn overflow_is_an_error() {
        let s = Series::from_codes(vec![i64::MAX, i64::MIN, 5], 1.0, SampleKind::Angle).unwrap();
        assert!(matches!(phase(&s), Err(SeriesError::Overflow(_))));
    }
}
