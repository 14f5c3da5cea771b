//! Gaps split or filled, and the temperature column, against naive references: the
//! gap-resistant variance is the clean run's differences that do not touch a gap, pooled;
//! a filled gap holds the straight line between the means on its sides; the temperature slope is the
//! naive regression's and its compensation takes the term out.

use allan_core::load::Gap;
use allan_core::preprocess::{
    Detrend, GapMode, Prepared, Preprocess, Run, Segments, TempComp, preprocess, rate_gaps,
};
use allan_core::segments::analyze_segments;
use allan_core::{AnalysisOptions, Estimator, SampleKind, TauGrid};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

mod common;
use common::pieces::{DT, naive_oavar, rate};

/// A clean run with two stretches cut out: split at the gaps, each point is the naive
/// variance of the clean run's differences that lie wholly before, between or after them.
#[test]
fn split_runs_pool_the_clean_runs_differences_that_span_no_gap() {
    let clean = rate(30_000, 1);
    let keep = [(0, 9_000), (9_700, 21_000), (21_013, 30_000)];
    let gapped: Vec<f64> = keep
        .iter()
        .flat_map(|&(a, b)| clean[a..b].to_vec())
        .collect();
    // Rows: the gaps lie before the first sample of each later piece.
    let gaps = [
        Gap {
            row: 9_000,
            missing: 700,
        },
        Gap {
            row: 9_000 + 11_300,
            missing: 13,
        },
    ];
    let run = Run {
        rate: gapped,
        dt_s: DT,
        gaps: rate_gaps(&gaps, SampleKind::Rate),
        temperature: None,
    };
    let split = Preprocess {
        gaps: Some(GapMode::Split),
        ..Preprocess::default()
    };
    let Prepared {
        rate: r,
        segments,
        log,
        ..
    } = preprocess(run, &split).unwrap();
    let g = log.gaps.unwrap();
    assert_eq!((g.count, g.missing, g.segments), (2, 713, 3));
    assert_eq!(segments.starts, vec![0, 9_000, 20_300]);
    assert_eq!(segments.offsets, vec![0, 700, 713]);
    let options = AnalysisOptions {
        grid: TauGrid::List(vec![1, 2, 7, 64, 500, 4_000, 5_000]),
        ..AnalysisOptions::default()
    };
    let curve = analyze_segments(r, &segments, DT, &options).unwrap();
    assert_eq!(curve.intervals, 29_287);
    // m = 5000 fits only the longest piece (11 300 samples).
    assert_eq!(curve.points.len(), 7);
    for p in &curve.points {
        let want = naive_oavar(&clean, &keep, p.m).unwrap();
        assert!(
            (p.avar / want - 1.0).abs() < 1e-11,
            "m = {}: {} vs naive {want}",
            p.m,
            p.avar
        );
        // Independent pieces: the EDF and eq. (1)'s 1/error^2 add.
        assert!(p.edf.unwrap() > 0.0 && p.ci.is_some());
    }
    let p1 = &curve.points[0];
    let inv: f64 = keep.iter().map(|(a, b)| 2.0 * ((b - a) as f64 - 1.0)).sum();
    assert!((p1.rel_error - inv.powf(-0.5)).abs() < 1e-12);
    // The total and Theo estimators are refused.
    let total = AnalysisOptions {
        estimator: Estimator::Total,
        ..AnalysisOptions::default()
    };
    let whole = Segments {
        starts: vec![0, 100],
        offsets: vec![0, 5],
    };
    assert!(analyze_segments(rate(1000, 2), &whole, DT, &total).is_err());
}

/// A cumulative angle with a gap: its difference across the gap is left out when split,
/// and spread over the gap's intervals when filled.
#[test]
fn an_angles_difference_across_a_gap_is_left_out_or_spread() {
    let r = rate(5_000, 3);
    // The angle at rows 0..=5000 less rows 2001..=2010 (10 samples lost).
    let mut angle = vec![0.0];
    for x in &r {
        angle.push(angle.last().unwrap() + x * DT);
    }
    let rows: Vec<f64> = angle[..2001]
        .iter()
        .chain(&angle[2011..])
        .copied()
        .collect();
    let rate_read: Vec<f64> = rows.windows(2).map(|w| (w[1] - w[0]) / DT).collect();
    let gaps = rate_gaps(
        &[Gap {
            row: 2001,
            missing: 10,
        }],
        SampleKind::Angle,
    );
    let run = |mode| {
        preprocess(
            Run {
                rate: rate_read.clone(),
                dt_s: DT,
                gaps: gaps.clone(),
                temperature: None,
            },
            &Preprocess {
                gaps: Some(mode),
                ..Preprocess::default()
            },
        )
        .unwrap()
    };
    let split = run(GapMode::Split);
    assert_eq!(split.log.gaps.unwrap().dropped, 1);
    assert_eq!(split.rate.len(), rate_read.len() - 1);
    assert_eq!(split.segments.starts, vec![0, 2000]);
    let options = AnalysisOptions {
        grid: TauGrid::List(vec![1, 3, 100]),
        ..AnalysisOptions::default()
    };
    let curve = analyze_segments(split.rate, &split.segments, DT, &options).unwrap();
    for p in &curve.points {
        let want = naive_oavar(&r, &[(0, 2000), (2011, 5000)], p.m).unwrap();
        assert!((p.avar / want - 1.0).abs() < 1e-9, "m = {}", p.m);
    }
    let fill = run(GapMode::Fill);
    assert_eq!(fill.log.gaps.unwrap().filled, 10);
    assert_eq!(fill.rate.len(), r.len());
    // The angle across the gap becomes a straight line: 11 equal rate samples whose sum is
    // the angle's change over the gap.
    let across = (angle[2011] - angle[2000]) / DT;
    for x in &fill.rate[2000..2011] {
        assert!((x - across / 11.0).abs() < 1e-9);
    }
    // The rest as read (the angle's differences, to its rounding).
    let off = fill.rate[..2000]
        .iter()
        .zip(&r[..2000])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(off < 1e-9, "{off}");
}

/// A filled gap of a rate holds the straight line between the means of as many samples
/// on each side as it lacks.
#[test]
fn a_filled_gap_is_the_line_between_its_sides() {
    let r = rate(1_000, 4);
    let run = Run {
        rate: r.clone(),
        dt_s: DT,
        gaps: rate_gaps(
            &[Gap {
                row: 400,
                missing: 4,
            }],
            SampleKind::Rate,
        ),
        temperature: Some(("temp".into(), (0..1000).map(|i| i as f64).collect())),
    };
    let p = Preprocess {
        gaps: Some(GapMode::Fill),
        ..Preprocess::default()
    };
    let out = preprocess(run, &p).unwrap();
    assert_eq!(out.rate.len(), 1004);
    let (a, b) = (
        r[396..400].iter().sum::<f64>() / 4.0,
        r[400..404].iter().sum::<f64>() / 4.0,
    );
    for j in 1..=4 {
        let want = a + (b - a) * j as f64 / 5.0;
        assert!((out.rate[399 + j] - want).abs() < 1e-12);
    }
    assert_eq!(out.rate[404], r[400]);
    // The temperature is filled on the line between its sides: 399.2 .. 399.8 added to
    // 0 ..= 999, as its mean says.
    let t = out.log.temperature.unwrap();
    assert_eq!((t.min, t.max), (0.0, 999.0));
    let want = ((0..1000).sum::<i32>() as f64 + 399.2 + 399.4 + 399.6 + 399.8) / 1004.0;
    assert!((t.mean - want).abs() < 1e-9, "{} vs {want}", t.mean);
}

/// A white rate with a temperature term `k (T - T0)`: the slope is the naive
/// regression's, within 4 standard errors of k, and the compensation leaves the noise.
#[test]
fn the_temperature_slope_is_found_and_compensated() {
    let n = 100_000;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let noise: Vec<f64> = (0..n).map(|_| StandardNormal.sample(&mut rng)).collect();
    let k = 0.3;
    let temp: Vec<f64> = (0..n)
        .map(|i| 25.0 + 2.0 * (i as f64 * DT * std::f64::consts::TAU / 300.0).sin())
        .collect();
    let t0 = temp.iter().sum::<f64>() / n as f64;
    let with: Vec<f64> = noise
        .iter()
        .zip(&temp)
        .map(|(x, t)| x + k * (t - t0))
        .collect();
    let run = Run {
        rate: with.clone(),
        dt_s: DT,
        gaps: Vec::new(),
        temperature: Some(("T_degC".into(), temp.clone())),
    };
    let comp = Preprocess {
        temp_comp: Some(TempComp::Linear),
        ..Preprocess::default()
    };
    let out = preprocess(run, &comp).unwrap();
    let t = out.log.temperature.unwrap();
    // The naive regression, in one pass over the deviations.
    let mr = with.iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (y, x) in with.iter().zip(&temp) {
        sxy += (y - mr) * (x - t0);
        sxx += (x - t0) * (x - t0);
        syy += (y - mr) * (y - mr);
    }
    let slope = t.slope.unwrap();
    assert!((slope / (sxy / sxx) - 1.0).abs() < 1e-12);
    assert!((t.correlation.unwrap() - sxy / (sxx * syy).sqrt()).abs() < 1e-12);
    assert!((t.mean - t0).abs() < 1e-12 && t.compensated);
    // The slope's standard error: sigma / sqrt(sum (T - T0)^2), sigma = 1.
    let se = 1.0 / sxx.sqrt();
    assert!(
        (slope - k).abs() < 4.0 * se,
        "slope {slope} vs {k} (se {se})"
    );
    let left: f64 = out
        .rate
        .iter()
        .zip(&noise)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // What is left of the term: (slope - k) (T - T0), |T - T0| <= 2.
    assert!(left <= 2.0 * 4.0 * se, "what is left of the term: {left}");
    // A compensation without a temperature column is refused.
    assert!(preprocess(Run::plain(noise, DT), &comp).is_err());
}

/// A temperature that ramps with time while the rate drifts: fitted one after the other
/// the slope would take the drift (or the drift the slope); fitted together both come
/// back within 4 standard errors of the values put in.
#[test]
fn a_ramping_temperature_and_a_drift_are_told_apart() {
    let n = 200_000;
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let (k, c1) = (0.02, 1e-4);
    let temp: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * DT;
            25.0 + 2e-3 * t + 0.5 * (t * std::f64::consts::TAU / 250.0).sin()
        })
        .collect();
    let t0 = temp.iter().sum::<f64>() / n as f64;
    let rate: Vec<f64> = (0..n)
        .map(|i| {
            let w: f64 = StandardNormal.sample(&mut rng);
            0.1 * w + c1 * i as f64 * DT + k * (temp[i] - t0)
        })
        .collect();
    let run = Run {
        rate,
        dt_s: DT,
        gaps: Vec::new(),
        temperature: Some(("T_degC".into(), temp)),
    };
    let both = Preprocess {
        temp_comp: Some(TempComp::Linear),
        detrend: Some(Detrend::Linear),
        ..Preprocess::default()
    };
    let out = preprocess(run, &both).unwrap();
    let t = out.log.temperature.unwrap();
    assert!(t.joint && t.compensated);
    let slope = t.slope.unwrap();
    let drift = out.log.detrend.unwrap().coefficients[1];
    // Standard errors of a joint fit, bounded by the sine's share of T: 0.1 / sqrt(n
    // 0.125) for k; the time span's for c1, inflated alike.
    let se_k = 0.1 / (n as f64 * 0.125).sqrt();
    assert!(
        (slope - k).abs() < 4.0 * se_k,
        "slope {slope} vs {k} (se {se_k})"
    );
    assert!((drift / c1 - 1.0).abs() < 0.02, "drift {drift} vs {c1}");
    // What is left is the white noise: its mean and trend gone.
    let m = out.rate.iter().sum::<f64>() / n as f64;
    assert!(m.abs() < 1e-9);
}

/// An angle's gaps at the very end and back to back: no panic, the differences across
/// them left out, no empty segment counted.
#[test]
fn angle_gaps_at_the_end_and_back_to_back_leave_no_empty_segment() {
    let rate = rate(1_000, 9);
    let gaps = rate_gaps(
        &[
            Gap {
                row: 500,
                missing: 3,
            },
            Gap {
                row: 501,
                missing: 2,
            },
            // Before the last row: its spanning difference is the run's last sample.
            Gap {
                row: 1_000,
                missing: 7,
            },
        ],
        SampleKind::Angle,
    );
    for mode in [GapMode::Split, GapMode::Fill] {
        let out = preprocess(
            Run {
                rate: rate.clone(),
                dt_s: DT,
                gaps: gaps.clone(),
                temperature: None,
            },
            &Preprocess {
                gaps: Some(mode),
                ..Preprocess::default()
            },
        )
        .unwrap();
        let g = out.log.gaps.unwrap();
        assert_eq!(g.count, 3, "{mode}");
        match mode {
            GapMode::Split => {
                // Samples 499, 500 and 999 span gaps: 997 kept, segments 0..499 and 499..
                assert_eq!((g.dropped, out.rate.len()), (3, 997));
                assert_eq!(out.segments.starts, vec![0, 499]);
                assert_eq!(g.segments, 2);
            }
            GapMode::Fill => assert_eq!(out.rate.len(), 1_000 + 12),
        }
    }
}
