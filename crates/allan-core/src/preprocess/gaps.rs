//! Gaps in a run's time column, as positions in its rate: trimmed with the run, filled by
//! linear interpolation, or made the boundaries of segments analysed together.

use crate::load::Gap;
use crate::series::SampleKind;

/// A gap before rate sample `at` (0-based, in the rate as read), `missing` samples long.
/// For a cumulative angle, the rate sample `at - 1` is the difference across the gap
/// (`spanning`): its angle change belongs to `missing + 1` intervals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RateGap {
    /// 0-based index of the first rate sample after the gap (in the rate as read).
    pub at: usize,
    /// Samples absent in the gap.
    pub missing: usize,
    /// Whether rate sample `at - 1` is a difference across the gap (angle data).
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
/// trimmed, in the trimmed run's positions: a gap needs a kept sample on each side, or for
/// a cumulative angle its spanning sample kept (the last one, maybe).
pub(super) fn trim_gaps(
    gaps: &[RateGap],
    start: usize,
    end: usize,
    samples: usize,
) -> Vec<RateGap> {
    gaps.iter()
        .filter(|g| {
            g.at > start
                && if g.spanning {
                    g.at + end <= samples
                } else {
                    g.at + end < samples
                }
        })
        .map(|g| RateGap {
            at: g.at - start,
            ..*g
        })
        .collect()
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
            // (The gap may end the run: its spanning sample is the last.)
            let a = values[g.at - 1];
            let b = values.get(g.at).copied().unwrap_or(a);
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

/// The rate (and temperature) with every gap filled, and the samples made up.
pub(super) fn fill(
    rate: &[f64],
    temperature: Option<&[f64]>,
    gaps: &[RateGap],
) -> (Vec<f64>, Option<Vec<f64>>, usize) {
    let made: usize = gaps.iter().map(|g| g.missing).sum();
    (
        filled(rate, gaps, false),
        temperature.map(|t| filled(t, gaps, true)),
        made,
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

    /// Times counted from the first sample kept (`offsets[0]` = 0).
    pub fn normalise(&mut self) {
        let origin = self.offsets[0];
        for o in &mut self.offsets {
            *o -= origin;
        }
    }

    /// Samples `lo..hi` of a run of these segments, as segments of their own (each
    /// boundary inside kept, times counted from sample `lo`).
    pub fn slice(&self, lo: usize, hi: usize) -> Self {
        let first = self.starts.partition_point(|&s| s <= lo).max(1) - 1;
        let mut out = Self {
            starts: vec![0],
            offsets: vec![self.offsets[first]],
        };
        for (s, &start) in self.starts.iter().enumerate().skip(first + 1) {
            if start >= hi {
                break;
            }
            out.starts.push(start - lo);
            out.offsets.push(self.offsets[s]);
        }
        out.normalise();
        out
    }

    /// The time of sample `i` from the first, in intervals.
    pub fn position(&self, i: usize) -> f64 {
        let s = self.starts.partition_point(|&st| st <= i).max(1) - 1;
        (i + self.offsets[s]) as f64
    }
}

/// The rate (and temperature) split at its gaps: a spanning sample is left out (its
/// difference crosses the gap). Returns them, the segments (none empty), and the samples
/// left out.
pub(super) fn split(
    rate: Vec<f64>,
    temperature: Option<Vec<f64>>,
    gaps: &[RateGap],
) -> (Vec<f64>, Option<Vec<f64>>, Segments, usize) {
    let mut segments = Segments::whole();
    let (mut removed, mut offset) = (0usize, 0usize);
    let mut drop = Vec::new();
    for g in gaps {
        offset += g.missing;
        if g.spanning {
            drop.push(g.at - 1);
            removed += 1;
            offset += 1;
        }
        let begins = g.at - removed;
        // A segment begins where a sample follows; one emptied by a spanning sample left
        // out (back-to-back gaps, a gap ending the run) is merged into the next.
        let kept = rate.len() - drop.len();
        if begins >= kept || segments.starts.last() == Some(&begins) {
            // (The first segment emptied too: its first sample is later by the gap.)
            if segments.starts.last() == Some(&begins)
                && let Some(last) = segments.offsets.last_mut()
            {
                *last = offset;
            }
            continue;
        }
        segments.starts.push(begins);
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
    (keep(rate), temperature.map(keep), segments, drop.len())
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
        // Sample 0 of the new segment is the mean over the old positions start..start+f,
        // so it lies at (start + offset) / f in new intervals.
        let at = (start + segments.offsets[s]) / factor;
        next.starts.push(out.len());
        next.offsets.push(at.saturating_sub(out.len()));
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

/// The times (in intervals from the first sample) of the samples at `positions` (sorted)
/// of a run whose `gaps` are still to be filled or split: each gap before a sample moves it
/// on by the samples missing.
pub(super) fn times(positions: &[usize], gaps: &[RateGap]) -> Vec<usize> {
    let mut missing = 0;
    let mut g = gaps.iter().peekable();
    positions
        .iter()
        .map(|&i| {
            while let Some(gap) = g.next_if(|gap| gap.at <= i) {
                missing += gap.missing;
            }
            i + missing
        })
        .collect()
}

/// The rate (and temperature) of `segments` without the samples at `times` (sorted, in
/// intervals as [`Segments::position`] gives them): a segment ends before each sample left
/// out, so no difference spans it. Returns them and the new segments, whose times count
/// from the first sample kept.
pub(super) fn remove_at_times(
    rate: Vec<f64>,
    temperature: Option<Vec<f64>>,
    segments: &Segments,
    times: &[usize],
) -> (Vec<f64>, Option<Vec<f64>>, Segments) {
    let mut keep = vec![true; rate.len()];
    let mut next = Segments {
        starts: Vec::new(),
        offsets: Vec::new(),
    };
    let (mut kept, mut previous) = (0usize, None::<usize>);
    let mut out = times.iter().copied().peekable();
    for (s, &start) in segments.starts.iter().enumerate() {
        let end = segments.starts.get(s + 1).copied().unwrap_or(rate.len());
        for (i, k) in keep.iter_mut().enumerate().take(end).skip(start) {
            let time = i + segments.offsets[s];
            while out.next_if(|&t| t < time).is_some() {}
            if out.peek() == Some(&time) {
                *k = false;
                continue;
            }
            if previous.is_none_or(|p| time != p + 1) {
                next.starts.push(kept);
                next.offsets.push(time - kept);
            }
            previous = Some(time);
            kept += 1;
        }
    }
    if next.starts.is_empty() {
        next = Segments::whole();
    }
    next.normalise();
    let filter = |values: Vec<f64>| -> Vec<f64> {
        values
            .into_iter()
            .zip(&keep)
            .filter_map(|(v, &k)| k.then_some(v))
            .collect()
    };
    (filter(rate), temperature.map(filter), next)
}
