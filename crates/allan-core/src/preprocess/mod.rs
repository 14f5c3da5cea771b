//! Preprocessing of a run's rate before its variance is computed: the steps an expert
//! applies to a real static recording (a warm-up to cut, spikes, a drift with the room's
//! temperature, a rate that is oversampled), each optional, explicit, applied in a fixed
//! order and logged, on a copy of the samples (the input file is never touched).
//!
//! Order (as Stable32's Part, Remove Outliers, Remove Drift, Average; gaps and temperature
//! between them, below):
//!
//! 1. **Trim** the start and/or the end, by time or by samples.
//! 2. **Outliers**: a median-absolute-deviation test in windows of `window` samples side by
//!    side: a sample is an outlier when `|x - median| > factor * 1.4826 * MAD` (1.4826 MAD
//!    estimates the standard deviation of normal noise; Hampel's identifier, as in
//!    Pearson, "Outliers in process modeling and identification", IEEE TCST 10 (2002));
//!    each is replaced by its window's median, or (`mad:6:split`) left out with the run
//!    split there: no difference of the variance spans it, as at a gap.
//! 3. **Drift**: the least-squares line or parabola of the rate against time is removed;
//!    its coefficients are reported. A removed linear drift is what the R term (rate ramp)
//!    would have shown: a fit of R after it reads only what is left.
//! 4. **Average**: consecutive groups of `factor` samples become their mean; the sample
//!    interval becomes `factor * dt` (a last partial group is dropped and counted).
//!
//! Two more, where the file gives what they need:
//!
//! - **Gaps** in the time column (after the outliers): filled on the line between the
//!   means on each side, or the run split into its segments, whose variance sums are pooled
//!   so that no difference spans a gap ([`crate::segments`]); a split run is averaged
//!   within each segment.
//! - **Temperature** (before the drift): a temperature column's correlation with the rate
//!   and the rate's slope on it are always logged; a linear compensation `rate - k (T - T0)`
//!   is applied when asked for, fitted together with the drift when both are asked for.
//!
//! Every step works on the rate (physical unit/s, as [`crate::Series::rate`] gives it),
//! which is then analysed as [`crate::SampleKind::Rate`]: the Allan variance of the
//! increments or the cumulative angle it came from is the same curve.

mod gaps;
mod log;
mod spec;
mod steps;
mod temperature;
#[cfg(test)]
mod tests;
mod text;

pub use gaps::{RateGap, Segments, rate_gaps};
pub use log::{
    AverageLog, Contamination, DetrendLog, GapLog, OutlierLog, PreprocessLog, TemperatureLog,
};
pub use spec::{Detrend, GapMode, Outliers, Preprocess, PreprocessError, Span, Step, TempComp};
pub use steps::{average, detrend, detrend_segments, detrend_with_temperature, outliers, trim};
pub use text::{StepError, StepsText};

use crate::load::{Column, Gap};
use crate::series::SampleKind;

/// One run of one channel, as its steps take it: the rate (physical unit/s), its interval,
/// the gaps of its time column and the file's temperature column.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The rate samples, in the physical unit per second (e.g. deg/s), one per interval.
    pub rate: Vec<f64>,
    /// The sample interval (s).
    pub dt_s: f64,
    /// The time column's gaps, as positions in `rate`.
    pub gaps: Vec<RateGap>,
    /// The temperature's column name and its value at each rate sample.
    pub temperature: Option<(String, Vec<f64>)>,
}

impl Run {
    /// The run of a series of `kind` whose rate is `rate`: the file's gaps placed in the
    /// rate, and its temperature column at the rate's samples (for an angle, whose rate
    /// sample is the difference of two rows, the mean of those rows' temperatures).
    pub fn new(
        rate: Vec<f64>,
        dt_s: f64,
        kind: SampleKind,
        gaps: &[Gap],
        temperature: Option<&Column>,
    ) -> Self {
        let temperature = temperature.map(|c| {
            let t = if kind == SampleKind::Angle {
                c.values.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect()
            } else {
                c.values.clone()
            };
            (c.name.clone(), t)
        });
        Self {
            rate,
            dt_s,
            gaps: rate_gaps(gaps, kind),
            temperature,
        }
    }

    /// A run without gaps or temperature.
    pub fn plain(rate: Vec<f64>, dt_s: f64) -> Self {
        Self {
            rate,
            dt_s,
            gaps: Vec::new(),
            temperature: None,
        }
    }
}

/// A run after its steps: the rate to analyse (as [`SampleKind::Rate`]), its interval, its
/// segments (one unless split at gaps) and the log.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    /// The rate to analyse, physical unit per second; the segments' samples back to back.
    pub rate: Vec<f64>,
    /// Its sample interval (s): the one read, times the averaging factor.
    pub dt_s: f64,
    /// The segments of `rate` and their places in time (one unless split at gaps or outliers).
    pub segments: Segments,
    /// What each step did.
    pub log: PreprocessLog,
}

/// Applies the steps of `p` in order to `run`; the log says what each did.
pub fn preprocess(run: Run, p: &Preprocess) -> Result<Prepared, PreprocessError> {
    let Run {
        rate,
        dt_s,
        gaps,
        temperature,
    } = run;
    let n = rate.len();
    let mut log = PreprocessLog {
        samples_in: n,
        ..PreprocessLog::default()
    };
    let start = p.trim_start.map_or(0, |s| s.samples(dt_s));
    let end = p.trim_end.map_or(0, |s| s.samples(dt_s));
    let mut rate = trim(rate, start, end)?;
    if p.trim_start.is_some() {
        log.trim_start_s = Some(start as f64 * dt_s);
    }
    if p.trim_end.is_some() {
        log.trim_end_s = Some(end as f64 * dt_s);
    }
    let (column, mut temp) = match temperature {
        Some((c, t)) if t.len() == n => (Some(c), Some(t[start..start + rate.len()].to_vec())),
        Some((c, t)) => {
            return Err(PreprocessError::TemperatureLength {
                column: c,
                values: t.len(),
                samples: n,
            });
        }
        None => (None, None),
    };
    let gaps = gaps::trim_gaps(&gaps, start, end, n);
    // Outliers first, on the samples as read: a gap is filled from clean neighbours, and
    // the positions are those of the run as read. Where the run is split at them, they
    // are replaced too (a gap beside one is filled from clean values) and left out once
    // the gaps are dealt with (their times then known). An angle's difference across a
    // gap is tested as the mean rate over the intervals it spans.
    let mut split_at = Vec::new();
    if let Some(o) = p.outliers {
        let spanning: Vec<(usize, f64)> = if p.gaps.is_some() {
            gaps.iter()
                .filter(|g| g.spanning)
                .map(|g| (g.at - 1, (g.missing + 1) as f64))
                .collect()
        } else {
            Vec::new()
        };
        for &(i, k) in &spanning {
            rate[i] /= k;
        }
        let found = outliers(&mut rate, o);
        for &(i, k) in &spanning {
            rate[i] *= k;
        }
        let all_positions: Vec<usize> = found.iter().map(|&i| i + start).collect();
        log.outliers = Some(OutlierLog {
            count: found.len(),
            tested: rate.len(),
            positions: all_positions
                .iter()
                .take(OutlierLog::LISTED)
                .copied()
                .collect(),
            all_positions,
            segments: None,
        });
        if o.split {
            split_at = found;
        }
    }
    let split_times = gaps::times(&split_at, if p.gaps.is_some() { &gaps } else { &[] });
    let mut segments = Segments::whole();
    if let Some(mode) = p.gaps {
        let missing = gaps.iter().map(|g| g.missing).sum();
        let mut g = GapLog {
            mode,
            count: gaps.len(),
            missing,
            filled: 0,
            segments: 1,
            dropped: 0,
        };
        match mode {
            GapMode::Fill => {
                let (r, t, made) = gaps::fill(&rate, temp.as_deref(), &gaps);
                (rate, temp, g.filled) = (r, t, made);
            }
            GapMode::Split => {
                let (r, t, segs, dropped) = gaps::split(rate, temp, &gaps);
                g.segments = segs.starts.len();
                g.dropped = dropped;
                (rate, temp, segments) = (r, t, segs);
            }
        }
        log.gaps = Some(g);
    }
    if !split_times.is_empty() {
        let (r, t, segs) = gaps::remove_at_times(rate, temp, &segments, &split_times);
        (rate, temp, segments) = (r, t, segs);
    }
    segments.normalise();
    match (&column, &temp) {
        (Some(c), Some(t)) => {
            let mut survey = temperature::survey(&rate, t, c);
            match (p.temp_comp, p.detrend) {
                // Both: fitted together (a temperature that ramps with time would
                // otherwise be read as a drift, or a drift as a temperature slope).
                (Some(_), Some(kind)) => {
                    if survey.slope.is_none() {
                        return Err(PreprocessError::ConstantTemperature(c.clone()));
                    }
                    let (coefficients, k) =
                        detrend_with_temperature(&mut rate, dt_s, kind, &segments, t, survey.mean)?;
                    survey.slope = Some(k);
                    survey.compensated = true;
                    survey.joint = true;
                    log.detrend = Some(DetrendLog { kind, coefficients });
                }
                (Some(_), None) => temperature::compensate(&mut rate, t, &mut survey)?,
                (None, _) => {}
            }
            log.temperature = Some(survey);
        }
        _ if p.temp_comp.is_some() => return Err(PreprocessError::NoTemperature),
        _ => {}
    }
    if let Some(kind) = p.detrend
        && log.detrend.is_none()
    {
        let coefficients = detrend_segments(&mut rate, dt_s, kind, &segments)?;
        log.detrend = Some(DetrendLog { kind, coefficients });
    }
    let mut dt = dt_s;
    if let Some(factor) = p.average {
        if factor == 0 {
            return Err(PreprocessError::AverageZero);
        }
        let before = rate.len();
        let dropped = if segments.starts.len() > 1 {
            let (r, s, dropped) = gaps::average_segments(&rate, &segments, factor);
            if r.len() < 2 {
                return Err(PreprocessError::AverageTooLong {
                    factor,
                    samples: before,
                    groups: r.len(),
                });
            }
            (rate, segments) = (r, s);
            dropped
        } else {
            rate = average(&rate, factor)?;
            before - rate.len() * factor
        };
        dt = dt_s * factor as f64;
        log.average = Some(AverageLog {
            factor,
            dt_s: dt,
            dropped,
        });
    }
    if let Some(o) = log
        .outliers
        .as_mut()
        .filter(|_| p.outliers.is_some_and(|o| o.split))
    {
        o.segments = Some(segments.starts.len());
    }
    log.samples_out = rate.len();
    Ok(Prepared {
        rate,
        dt_s: dt,
        segments,
        log,
    })
}
