//! The time column: the sample interval it implies, and its jitter, gaps and order.

/// Header names taken for a time column (compared without case).
pub(super) const TIME_NAMES: [&str; 9] = [
    "t",
    "time",
    "time_s",
    "time(s)",
    "time (s)",
    "t_s",
    "timestamp",
    "sec",
    "seconds",
];

/// Header names taken for a temperature column (compared without case).
pub(super) const TEMPERATURE_NAMES: [&str; 10] = [
    "temp",
    "temperature",
    "t_degc",
    "temp_c",
    "temp_degc",
    "temperature_c",
    "temperature_degc",
    "temp(c)",
    "temperature (degc)",
    "imu_temp",
];

/// Interval and jitter of `times` (one per data row, read from `lines`). A step that is not
/// positive is an error; so is a step over 1.5 intervals (a gap) unless `ignore_gaps`.
/// Returns `(dt, jitter)` with `jitter = max |step - dt| / dt` over the regular steps.
pub(super) fn check(
    times: &[f64],
    lines: &[u64],
    ignore_gaps: bool,
) -> Result<Option<(f64, f64)>, (u64, String)> {
    let Some(s) = survey_times(times, lines) else {
        return Ok(None);
    };
    // The row of a line of the survey.
    let row = |line: u64| lines.iter().position(|&l| l == line).unwrap_or(1);
    if let Some(&line) = s.backwards.first() {
        let i = row(line);
        return Err((
            line,
            format!(
                "the time does not increase: {} s after {} s",
                times[i],
                times[i - 1]
            ),
        ));
    }
    if !ignore_gaps && let Some(&(line, _)) = s.gaps.first() {
        let i = row(line);
        return Err((
            line,
            format!(
                "a gap in the time: {} s after {} s, where the sample interval is {} s (split or fill the gaps, or ignore them, to read on)",
                times[i],
                times[i - 1],
                s.dt_s
            ),
        ));
    }
    Ok(Some(interval(times, &s)))
}

/// The interval and jitter of `times` surveyed as `s`: the median step and its jitter when
/// there are gaps; without gaps the mean step (first to last), the most precise interval.
pub(super) fn interval(times: &[f64], s: &TimeSurvey) -> (f64, f64) {
    if !s.gaps.is_empty() {
        return (s.dt_s, s.jitter);
    }
    let dt = (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64;
    let jitter = times
        .windows(2)
        .map(|w| (w[1] - w[0] - dt).abs() / dt)
        .fold(0.0, f64::max);
    (dt, jitter)
}

/// What the time column says.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSurvey {
    /// The median step (s).
    pub dt_s: f64,
    /// Largest deviation of a regular step from `dt_s`, relative.
    pub jitter: f64,
    /// Lines where a step of more than 1.5 intervals ends, with the step (s).
    pub gaps: Vec<(u64, f64)>,
    /// Lines where the time does not increase.
    pub backwards: Vec<u64>,
}

/// Steps of `times` (one per row, from `lines`): median, jitter, gaps, backward steps.
pub fn survey_times(times: &[f64], lines: &[u64]) -> Option<TimeSurvey> {
    if times.len() < 2 {
        return None;
    }
    let steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    let backwards: Vec<u64> = (0..steps.len())
        .filter(|&i| steps[i].is_nan() || steps[i] <= 0.0)
        .map(|i| lines[i + 1])
        .collect();
    let mut sorted: Vec<f64> = steps.iter().copied().filter(|s| *s > 0.0).collect();
    if sorted.is_empty() {
        return Some(TimeSurvey {
            dt_s: f64::NAN,
            jitter: f64::NAN,
            gaps: Vec::new(),
            backwards,
        });
    }
    let mid = sorted.len() / 2;
    let (_, &mut dt_s, _) = sorted.select_nth_unstable_by(mid, f64::total_cmp);
    let gaps: Vec<(u64, f64)> = (0..steps.len())
        .filter(|&i| steps[i] > 1.5 * dt_s)
        .map(|i| (lines[i + 1], steps[i]))
        .collect();
    let jitter = steps
        .iter()
        .filter(|&&s| s > 0.0 && s <= 1.5 * dt_s)
        .map(|s| (s - dt_s).abs() / dt_s)
        .fold(0.0, f64::max);
    Some(TimeSurvey {
        dt_s,
        jitter,
        gaps,
        backwards,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_with_a_gap_and_a_step_back() {
        // 0.01 s steps; lines 2.. (line 1 the header); a gap ending on line 6, a step back on
        // line 8.
        let t = [0.0, 0.01, 0.02, 0.03, 0.06, 0.07, 0.065, 0.08];
        let lines: Vec<u64> = (2..10).collect();
        let s = survey_times(&t, &lines).unwrap();
        assert!((s.dt_s - 0.01).abs() < 1e-12);
        assert_eq!(s.gaps.len(), 1);
        assert_eq!(s.gaps[0].0, 6);
        assert!((s.gaps[0].1 - 0.03).abs() < 1e-12);
        assert_eq!(s.backwards, vec![8]);
    }
}
