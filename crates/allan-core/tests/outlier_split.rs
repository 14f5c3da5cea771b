//! A run split at its outliers (`mad:FACTOR:split`) against the naive variance of the
//! clean run's differences that touch no outlier, alone and with the gaps of a time column
//! split or filled (the outliers' times then shifted by the samples missing).

use allan_core::load::Gap;
use allan_core::preprocess::{
    GapMode, Outliers, Prepared, Preprocess, Run, Span, preprocess, rate_gaps,
};
use allan_core::segments::analyze_segments;
use allan_core::{AnalysisOptions, Estimator, SampleKind, TauGrid};

mod common;
use common::pieces::{DT, naive_oavar, rate};

fn split_outliers() -> Preprocess {
    Preprocess {
        outliers: Some(Outliers::new(6.0, 1000).unwrap().splitting()),
        ..Preprocess::default()
    }
}

fn options() -> AnalysisOptions {
    AnalysisOptions {
        grid: TauGrid::List(vec![1, 3, 10, 100, 1_000, 4_000]),
        ..AnalysisOptions::default()
    }
}

/// Each point against the naive variance of `clean` over the `keep` ranges.
fn assert_pooled(p: Prepared, clean: &[f64], keep: &[(usize, usize)]) {
    let curve = analyze_segments(p.rate, &p.segments, DT, &options()).unwrap();
    assert_eq!(curve.points.len(), 6);
    for pt in &curve.points {
        let want = naive_oavar(clean, keep, pt.m).unwrap();
        assert!(
            (pt.avar / want - 1.0).abs() < 1e-11,
            "m = {}: {} vs naive {want}",
            pt.m,
            pt.avar
        );
    }
}

#[test]
fn a_run_split_at_its_spikes_pools_the_differences_that_touch_none() {
    let clean = rate(30_000, 11);
    let spikes = [5_000, 5_001, 12_000, 29_999];
    let mut spiked = clean.clone();
    for &i in &spikes {
        spiked[i] += 80.0;
    }
    let p = preprocess(Run::plain(spiked.clone(), DT), &split_outliers()).unwrap();
    let o = p.log.outliers.clone().unwrap();
    assert_eq!(o.positions, spikes.to_vec());
    // Two back-to-back spikes make one cut; the last sample only shortens the run.
    assert_eq!(o.segments, Some(3));
    assert_eq!(p.segments.starts, vec![0, 5_000, 11_998]);
    assert_eq!(p.segments.offsets, vec![0, 2, 3]);
    assert_eq!(p.rate.len(), 30_000 - 4);
    assert_eq!(p.log.samples_out, 30_000 - 4);
    assert_pooled(p, &clean, &[(0, 5_000), (5_002, 12_000), (12_001, 29_999)]);
    // Replaced instead, the run stays whole and as long.
    let replaced = Preprocess {
        outliers: Some(Outliers::new(6.0, 1000).unwrap()),
        ..Preprocess::default()
    };
    let r = preprocess(Run::plain(spiked, DT), &replaced).unwrap();
    assert_eq!((r.rate.len(), r.segments.starts.len()), (30_000, 1));
    assert_eq!(r.log.outliers.unwrap().segments, None);
}

#[test]
fn spikes_after_a_trim_and_a_gap_are_cut_at_their_times() {
    let clean = rate(30_000, 12);
    // The file lacks clean samples 9_000..9_700; spikes at clean 4_000 and 20_000.
    let mut spiked = clean.clone();
    spiked[4_000] -= 90.0;
    spiked[20_000] += 90.0;
    let read: Vec<f64> = spiked[..9_000]
        .iter()
        .chain(&spiked[9_700..])
        .copied()
        .collect();
    let gaps = [Gap {
        row: 9_000,
        missing: 700,
    }];
    let steps = Preprocess {
        trim_start: Some(Span::Samples(1_000)),
        gaps: Some(GapMode::Split),
        ..split_outliers()
    };
    let run = |values: Vec<f64>| Run {
        rate: values,
        dt_s: DT,
        gaps: rate_gaps(&gaps, SampleKind::Rate),
        temperature: None,
    };
    let p = preprocess(run(read.clone()), &steps).unwrap();
    let o = p.log.outliers.clone().unwrap();
    // Positions are the run's as read: the second spike is row 20_000 - 700.
    assert_eq!(o.positions, vec![4_000, 19_300]);
    assert_eq!(o.segments, Some(4));
    assert_eq!(p.log.gaps.unwrap().segments, 2);
    assert_pooled(
        p,
        &clean,
        &[
            (1_000, 4_000),
            (4_001, 9_000),
            (9_700, 20_000),
            (20_001, 30_000),
        ],
    );
    // Filled, the gap's samples are made up and only the spikes cut the run: the second
    // spike is cut at its time (20_000 - 1_000 trimmed), not at its row.
    let filled = Preprocess {
        gaps: Some(GapMode::Fill),
        ..steps
    };
    let f = preprocess(run(read), &filled).unwrap();
    assert_eq!(f.segments.starts, vec![0, 3_000, 18_999]);
    assert_eq!(f.segments.offsets, vec![0, 1, 2]);
    assert_eq!(f.rate.len(), 29_000 - 2);
    assert_eq!(f.log.gaps.unwrap().filled, 700);
    // Beside the spikes, the samples are the clean run's.
    assert_eq!(f.rate[..3_000], clean[1_000..4_000]);
    assert_eq!(f.rate[18_999..], clean[20_001..]);
    // The curve: the naive variance of the filled run (in time) over what touches no
    // spike.
    let mut in_time = vec![0.0; 29_000];
    for (s, &a) in f.segments.starts.iter().enumerate() {
        let b = f
            .segments
            .starts
            .get(s + 1)
            .copied()
            .unwrap_or(f.rate.len());
        for i in a..b {
            in_time[i + f.segments.offsets[s]] = f.rate[i];
        }
    }
    assert_pooled(
        f,
        &in_time,
        &[(0, 3_000), (3_001, 19_000), (19_001, 29_000)],
    );
}

/// A spike just before a short gap that is filled: the gap's line is drawn from the
/// replaced value, not the spike's, though the spike is then left out.
#[test]
fn a_gap_beside_a_spike_is_filled_from_clean_values() {
    let mut read = rate(10_000, 14);
    read[4_999] += 80.0;
    let gaps = [Gap {
        row: 5_000,
        missing: 1,
    }];
    let run = Run {
        rate: read,
        dt_s: DT,
        gaps: rate_gaps(&gaps, SampleKind::Rate),
        temperature: None,
    };
    let steps = Preprocess {
        gaps: Some(GapMode::Fill),
        ..split_outliers()
    };
    let p = preprocess(run, &steps).unwrap();
    assert_eq!(p.log.outliers.unwrap().positions, vec![4_999]);
    // The spike out, the filled sample now at 4_999: of the noise's size (sigma ~ 1),
    // not half the spike's.
    assert_eq!(p.segments.starts, vec![0, 4_999]);
    assert!(p.rate[4_999].abs() < 6.0, "{}", p.rate[4_999]);
}

/// Angle data: a difference across a gap spans its intervals, so it is tested as their
/// mean rate (a rate with a bias would otherwise flag every gap); a spike after a gap
/// that empties the first segment is the sample left out.
#[test]
fn an_angles_difference_across_a_gap_is_no_outlier() {
    let bias = 10.0;
    let white = rate(20_000, 15);
    // The rate of the rows' differences: the first spans 6 intervals (5 rows missing).
    let mut read: Vec<f64> = white.iter().map(|w| bias + 0.01 * w).collect();
    read[0] = 6.0 * bias;
    read[10] += 5.0;
    let gaps = [Gap { row: 1, missing: 5 }];
    let run = |values: Vec<f64>| Run {
        rate: values,
        dt_s: DT,
        gaps: rate_gaps(&gaps, SampleKind::Angle),
        temperature: None,
    };
    let steps = |mode| Preprocess {
        gaps: Some(mode),
        ..split_outliers()
    };
    for mode in [GapMode::Fill, GapMode::Split] {
        let p = preprocess(run(read.clone()), &steps(mode)).unwrap();
        let o = p.log.outliers.clone().unwrap();
        assert_eq!(o.positions, vec![10], "{mode:?}");
        // No sample of the spike's size is left, and none of the run's is lost besides.
        assert!(p.rate.iter().all(|r| (r - bias).abs() < 1.0), "{mode:?}");
        let lost = if mode == GapMode::Fill { 1 } else { 2 };
        let made = if mode == GapMode::Fill { 5 } else { 0 };
        assert_eq!(p.rate.len(), 20_000 + made - lost, "{mode:?}");
    }
}

#[test]
fn a_run_split_at_outliers_refuses_the_total_estimator_with_the_reason() {
    let mut spiked = rate(5_000, 13);
    spiked[2_500] += 80.0;
    let p = preprocess(Run::plain(spiked, DT), &split_outliers()).unwrap();
    let total = AnalysisOptions {
        estimator: Estimator::Total,
        ..AnalysisOptions::default()
    };
    let e = analyze_segments(p.rate, &p.segments, DT, &total).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("the totvar estimator cannot be pooled over a run split"),
        "{e}"
    );
}
