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

/// Interval and jitter of `times` (one per data row, read from `lines`). A step that is not
/// positive is an error; so is a step over 1.5 intervals (a gap) unless `ignore_gaps`.
/// Returns `(dt, jitter)` with `jitter = max |step - dt| / dt` over the regular steps.
pub(super) fn check(
    times: &[f64],
    lines: &[u64],
    ignore_gaps: bool,
) -> Result<Option<(f64, f64)>, (u64, String)> {
    if times.len() < 2 {
        return Ok(None);
    }
    let steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    if let Some(i) = steps.iter().position(|&s| s.is_nan() || s <= 0.0) {
        return Err((
            lines[i + 1],
            format!(
                "the time does not increase: {} s after {} s",
                times[i + 1],
                times[i]
            ),
        ));
    }
    let mut sorted = steps.clone();
    let mid = sorted.len() / 2;
    let (_, &mut median, _) = sorted.select_nth_unstable_by(mid, f64::total_cmp);
    let gap = |s: f64| s > 1.5 * median;
    if !ignore_gaps && let Some(i) = steps.iter().position(|&s| gap(s)) {
        return Err((
            lines[i + 1],
            format!(
                "a gap in the time: {} s after {} s, where the sample interval is {median} s (ignore gaps to read on)",
                times[i + 1],
                times[i]
            ),
        ));
    }
    let regular: Vec<f64> = steps.iter().copied().filter(|&s| !gap(s)).collect();
    let any_gap = regular.len() < steps.len();
    // Without gaps the mean step (first to last) is the most precise interval.
    let dt = if any_gap {
        median
    } else {
        (times[times.len() - 1] - times[0]) / steps.len() as f64
    };
    let jitter = regular
        .iter()
        .map(|s| (s - dt).abs() / dt)
        .fold(0.0, f64::max);
    Ok(Some((dt, jitter)))
}
