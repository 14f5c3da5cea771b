//! Gaps in a run's time column, as positions in its rate: trimmed with the run, filled by
//! linear interpolation, or made the boundaries of segments analysed together.

use crate::load::Gap;
use crate::series::SampleKind;

/// A gap before rate sample `at` (0-based, in the rate as read), `missing` samples long.
/// For a cumulative angle, the rate sample `at - 1` is the difference across the gap
/// (`spanning`): its angle change belongs to `missing + 1` intervals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RateGap {
    pub at: usize,
    pub missing: usize,
    pub spanning: bool,
}

/// The gaps of a file's rows as positions in the rate of a series of `kind` (the rate of
/// increments and rates has a sample per row; that of an angle one per difference of rows).
pub fn rate_gaps(gaps: &[Gap], kind: SampleKind) -> Vec<RateGap> {
    gaps.iter()
        .filter(|g| g.row > 0 && g.missing > 0)
        .map(|g| RateGap {
            at: g.row,
            missing: g.missing,
            spanning: kind == SampleKind::Angle,
        })
        .collect()
}

/// The gaps left when the first `start` and last `end` of `samples` rate samples are
/// trimmed, in the trimmed run's positions (a gap needs a kept sample on each side).
pub(super) fn trim_gaps(
    gaps: &[RateGap],
    start: usize,
    end: usize,
    samples: usize,
) -> Vec<RateGap> {
    gaps.iter()
        .filter(|g| g.at > start && g.at + end < samples)
        .map(|g| RateGap {
            at: g.at - start,
            ..*g
        })
        .collect()
}

/// Where the output of a gap step came from: from output index `from` on, the index in
/// the trimmed input is the output's minus `shift` (the last entry at or before it).
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct Shifts(Vec<(usize, isize)>);

impl Shifts {
    /// The trimmed input's index of output sample `i`.
    pub fn input_index(&self, i: usize) -> usize {
        let k = self.0.partition_point(|&(from, _)| from <= i);
        let shift = if k == 0 { 0 } else { self.0[k - 1].1 };
        (i as isize - shift).max(0) as usize
    }
}

/// The mean of `values` (0 for none).
fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len().max(1) as f64
}

/// `values` with each gap filled: `missing` samples on the straight line between the
/// means of as many samples on each side (up to the neighbouring gap or the run's end: a
/// line between two single noisy samples would put their noise on the whole gap); a
/// spanning sample (an angle's difference across the gap) becomes `missing + 1` equal
/// samples of its mean rate, the angle interpolated linearly (with `interpolate_spanning`,
/// for a temperature, the line between the samples on each side).
fn filled(values: &[f64], gaps: &[RateGap], interpolate_spanning: bool) -> Vec<f64> {
    let extra: usize = gaps.iter().map(|g| g.missing).sum();
    let mut out = Vec::with_capacity(values.len() + extra);
    let mut next = 0;
    for g in gaps {
        let k = g.missing;
        if g.spanning {
            out.extend_from_slice(&values[next..g.at - 1]);
            let (a, b) = (values[g.at - 1], values[g.at]);
            for j in 0..=k {
                out.push(if interpolate_spanning {
                    a + (b - a) * j as f64 / (k + 1) as f64
                } else {
                    a / (k + 1) as f64
                });
            }
        } else {
            out.extend_from_slice(&values[next..g.at]);
            let end = gaps
                .iter()
                .find(|h| h.at > g.at)
                .map_or(values.len(), |h| h.at);
            let before = &values[next.max(g.at.saturating_sub(k))..g.at];
            let after = &values[g.at..end.min(g.at + k)];
            let (a, b) = (mean(before), mean(after));
            out.extend((1..=k).map(|j| a + (b - a) * j as f64 / (k + 1) as f64));
        }
        next = g.at;
    }
    out.extend_from_slice(&values[next..]);
    out
}

/// The rate (and temperature) with every gap filled, the samples made up, and where the
/// output came from.
pub(super) fn fill(
    rate: &[f64],
    temperature: Option<&[f64]>,
    gaps: &[RateGap],
) -> (Vec<f64>, Option<Vec<f64>>, usize, Shifts) {
    let mut shifts = Vec::new();
    let mut total = 0isize;
    for g in gaps {
        let first_new = g.at + total as usize - usize::from(g.spanning);
        total += g.missing as isize;
        shifts.push((first_new + g.missing + usize::from(g.spanning), total));
    }
    let made: usize = gaps.iter().map(|g| g.missing).sum();
    (
        filled(rate, gaps, false),
        temperature.map(|t| filled(t, gaps, true)),
        made,
        Shifts(shifts),
    )
}

/// The segments of a run split at its gaps.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Segments {
    /// The first sample of each segment (the first is 0).
    pub starts: Vec<usize>,
    /// Samples of the run's interval missing before each segment, cumulated (0 for the
    /// first): sample `i` of segment `s` lies at `(i + offsets[s]) dt` from the run's start.
    pub offsets: Vec<usize>,
}

impl Segments {
    /// One segment: a run without gaps.
    pub fn whole() -> Self {
        Self {
            starts: vec![0],
            offsets: vec![0],
        }
    }

    /// The time of sample `i` from the first, in intervals.
    pub fn position(&self, i: usize) -> f64 {
        let s = self.starts.partition_point(|&st| st <= i).max(1) - 1;
        (i + self.offsets[s]) as f64
    }
}

/// The rate (and temperature) split at its gaps: a spanning sample is left out (its
/// difference crosses the gap). Returns them, the segments, the samples left out, and where
/// the output came from.
pub(super) fn split(
    rate: Vec<f64>,
    temperature: Option<Vec<f64>>,
    gaps: &[RateGap],
) -> (Vec<f64>, Option<Vec<f64>>, Segments, usize, Shifts) {
    let mut segments = Segments::whole();
    let (mut removed, mut offset) = (0usize, 0usize);
    let mut shifts = Vec::new();
    let mut drop = Vec::new();
    for g in gaps {
        offset += g.missing;
        if g.spanning {
            drop.push(g.at - 1);
            removed += 1;
            offset += 1;
            shifts.push((g.at - removed, -(removed as isize)));
        }
        segments.starts.push(g.at - removed);
        segments.offsets.push(offset);
    }
    let keep = |values: Vec<f64>| -> Vec<f64> {
        if drop.is_empty() {
            return values;
        }
        values
            .into_iter()
            .enumerate()
            .filter(|(i, _)| drop.binary_search(i).is_err())
            .map(|(_, v)| v)
            .collect()
    };
    (
        keep(rate),
        temperature.map(keep),
        segments,
        drop.len(),
        Shifts(shifts),
    )
}

/// The means of consecutive groups of `factor` samples within each segment (each
/// segment's last partial group dropped), the new segments, and the samples dropped.
pub(super) fn average_segments(
    rate: &[f64],
    segments: &Segments,
    factor: usize,
) -> (Vec<f64>, Segments, usize) {
    let mut out = Vec::with_capacity(rate.len() / factor.max(1));
    let mut next = Segments {
        starts: Vec::new(),
        offsets: Vec::new(),
    };
    let mut dropped = 0;
    for (s, &start) in segments.starts.iter().enumerate() {
        let end = segments.starts.get(s + 1).copied().unwrap_or(rate.len());
        let seg = &rate[start..end];
        let groups = seg.len() / factor;
        dropped += seg.len() - groups * factor;
        if groups == 0 {
            continue;
        }
        next.starts.push(out.len());
        next.offsets.push(segments.offsets[s] / factor);
        out.extend(
            seg.chunks_exact(factor)
                .map(|g| g.iter().sum::<f64>() / factor as f64),
        );
    }
    if next.starts.is_empty() {
        next = Segments::whole();
    }
    (out, next, dropped)
}
