//! The rate against a temperature column: correlation, slope, and a linear compensation.

use super::log::TemperatureLog;
use super::spec::PreprocessError;

/// The temperature's mean and range over `t`, and the rate's correlation with it and
/// least-squares slope on it:
/// `k = sum (r - r̄)(T - T̄) / sum (T - T̄)^2`, `rho = k sd(T) / sd(r)` (two passes, about
/// the means, so an offset of either costs no digits).
pub(super) fn survey(rate: &[f64], t: &[f64], column: &str) -> TemperatureLog {
    let n = rate.len().min(t.len()).max(1) as f64;
    let (rate, t) = (
        &rate[..rate.len().min(t.len())],
        &t[..rate.len().min(t.len())],
    );
    let mean_r = rate.iter().sum::<f64>() / n;
    let mean_t = t.iter().sum::<f64>() / n;
    let (mut srt, mut stt, mut srr) = (0.0, 0.0, 0.0);
    for (r, tt) in rate.iter().zip(t) {
        let (dr, dtt) = (r - mean_r, tt - mean_t);
        srt += dr * dtt;
        stt += dtt * dtt;
        srr += dr * dr;
    }
    let varies = stt > 0.0 && stt.is_finite();
    TemperatureLog {
        column: column.to_owned(),
        mean: mean_t,
        min: t.iter().copied().fold(f64::INFINITY, f64::min),
        max: t.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        correlation: (varies && srr > 0.0).then(|| srt / (stt * srr).sqrt()),
        slope: varies.then(|| srt / stt),
        compensated: false,
        joint: false,
    }
}

/// `rate - k (T - T0)` with the slope and mean of `log` (which then says so).
pub(super) fn compensate(
    rate: &mut [f64],
    t: &[f64],
    log: &mut TemperatureLog,
) -> Result<(), PreprocessError> {
    let k = log
        .slope
        .ok_or_else(|| PreprocessError::ConstantTemperature(log.column.clone()))?;
    for (r, tt) in rate.iter_mut().zip(t) {
        *r -= k * (tt - log.mean);
    }
    log.compensated = true;
    Ok(())
}
