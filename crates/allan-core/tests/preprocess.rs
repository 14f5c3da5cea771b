//! The preprocessing chain against a simulation's known truth: a clean run, and the same
//! run (same seed) with what real recordings carry: a warm-up transient, spikes and a
//! linear rate drift. After trimming, the outlier test and the drift removal, the fitted
//! Q N B K are those of the clean run (trimmed alike); without them, they are not.

use allan_core::load::Gap;
use allan_core::preprocess::{
    Detrend, GapMode, Outliers, Prepared, Preprocess, Run, Segments, Span, TempComp, preprocess,
    rate_gaps,
};
use allan_core::segments::analyze_segments;
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{AnalysisOptions, FitOptions, SampleKind, Series, Term, analyze, fit_curve};

const DT: f64 = 0.01;
const LEN: usize = 1 << 19; // 1.46 h at 100 Hz
const SPEC: NoiseSpec = NoiseSpec {
    q: 2e-5,
    n: 1e-3,
    b: 2e-4,
    k: 2e-6,
    r: 0.0,
};
const WARMUP_S: f64 = 120.0;
const SPIKES: [usize; 8] = [
    90_000, 150_001, 222_222, 300_000, 333_333, 400_004, 450_000, 500_000,
];

/// The fitted Q N B K of a rate series (u/s at `dt`).
fn fitted(rate: Vec<f64>, dt: f64) -> [f64; 4] {
    fitted_segments(rate, &Segments::whole(), dt)
}

/// The fitted Q N B K of a rate series in segments (pooled, [`analyze_segments`]).
fn fitted_segments(rate: Vec<f64>, segments: &Segments, dt: f64) -> [f64; 4] {
    let opts = AnalysisOptions {
        confidence: None,
        ..Default::default()
    };
    let curve = analyze_segments(rate, segments, dt, &opts).unwrap();
    let fit = fit_curve(&curve, &FitOptions::default()).unwrap();
    [Term::Q, Term::N, Term::B, Term::K].map(|t| fit.coefficients.get(t).unwrap_or(0.0))
}

/// `got` against `want` term by term, printed; the largest relative error.
fn compare(label: &str, got: &[f64; 4], want: &[f64; 4], tolerance: &[f64; 4]) -> f64 {
    let mut worst = 0.0f64;
    for (i, name) in ["Q", "N", "B", "K"].iter().enumerate() {
        let e = got[i] / want[i] - 1.0;
        eprintln!(
            "{label}: {name} {:.4e} vs clean {:.4e} ({:+.2} %)",
            got[i],
            want[i],
            100.0 * e
        );
        if e.abs() >= tolerance[i] {
            worst = worst.max(e.abs());
        }
    }
    worst
}

fn clean_rate() -> Vec<f64> {
    let inc = simulate(&SPEC, DT, LEN, 2026);
    Series::new(inc, DT, SampleKind::Increments).unwrap().rate()
}

/// The clean run with a warm-up (an exponential of 0.05 u/s decaying in 120 s), spikes of
/// 2 u/s (about 200 times the white noise's standard deviation) and a drift of
/// 1e-6 u/s per s.
fn corrupted(clean: &[f64]) -> Vec<f64> {
    let mut r: Vec<f64> = clean
        .iter()
        .enumerate()
        .map(|(i, x)| {
            let t = i as f64 * DT;
            x + 0.05 * (-t / WARMUP_S).exp() + 1e-6 * t
        })
        .collect();
    for &i in &SPIKES {
        r[i] += 2.0;
    }
    r
}

#[test]
fn the_chain_gives_back_the_clean_runs_coefficients() {
    let clean = clean_rate();
    let dirty = corrupted(&clean);
    let chain = Preprocess {
        trim_start: Some(Span::Seconds(10.0 * WARMUP_S)),
        outliers: Some(Outliers::new(6.0, 1000).unwrap()),
        detrend: Some(Detrend::Linear),
        ..Preprocess::default()
    };
    let trim_only = Preprocess {
        trim_start: chain.trim_start,
        ..Preprocess::default()
    };
    let Prepared {
        rate: reference, ..
    } = preprocess(Run::plain(clean.clone(), DT), &trim_only).unwrap();
    let want = fitted(reference, DT);
    let Prepared {
        rate: fixed,
        dt_s: dt,
        log,
        ..
    } = preprocess(Run::plain(dirty.clone(), DT), &chain).unwrap();
    let got = fitted(fixed, dt);
    let raw = fitted(dirty, DT);
    let truth = [SPEC.q, SPEC.n, SPEC.b, SPEC.k];
    let names = ["Q", "N", "B", "K"];
    for i in 0..4 {
        eprintln!(
            "{}: truth {:.4e}, clean run {:.4e}, after the chain {:.4e} ({:+.2} %), without it {:.4e} ({:+.1} %)",
            names[i],
            truth[i],
            want[i],
            got[i],
            100.0 * (got[i] / want[i] - 1.0),
            raw[i],
            100.0 * (raw[i] / want[i] - 1.0)
        );
    }
    // The spikes after the trimmed warm-up (the first lies in it) are found, every one,
    // at their positions in the run as read.
    let kept = (10.0 * WARMUP_S / DT) as usize;
    let after: Vec<usize> = SPIKES.into_iter().filter(|&i| i >= kept).collect();
    let o = log.outliers.unwrap();
    assert_eq!(after.len(), SPIKES.len() - 1);
    assert_eq!(o.positions, after, "{o:?}");
    let c = log.detrend.unwrap().coefficients;
    assert!(
        (c[1] / 1e-6 - 1.0).abs() < 0.2,
        "drift {:.3e} u/s per s",
        c[1]
    );
    // Tolerances: the white terms to 1 %, B to 5 %, K to 30 % of the clean run's fit.
    let tolerance = [0.01, 0.01, 0.05, 0.3];
    for i in 0..4 {
        let e = (got[i] / want[i] - 1.0).abs();
        assert!(e < tolerance[i], "{} off by {:.2} %", names[i], 100.0 * e);
    }
    // Without the chain the drift and the spikes are read as noise.
    let worst = (0..4)
        .map(|i| (raw[i] / want[i] - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(worst > 0.5, "without the chain the fit is off by {worst}");
}

/// Averaging rate samples by k is the same curve as the raw run's at the taus it keeps:
/// the overlapping Allan variance at m = k j of the raw run against m = j of the averaged.
#[test]
fn averaging_keeps_the_curve_at_its_taus() {
    let clean = clean_rate();
    let k = 4;
    let p = Preprocess {
        average: Some(k),
        ..Preprocess::default()
    };
    let Prepared {
        rate: avg,
        dt_s: dt,
        ..
    } = preprocess(Run::plain(clean.clone(), DT), &p).unwrap();
    let opts = AnalysisOptions {
        confidence: None,
        ..Default::default()
    };
    let a = analyze(&Series::new(clean, DT, SampleKind::Rate).unwrap(), &opts).unwrap();
    let b = analyze(&Series::new(avg, dt, SampleKind::Rate).unwrap(), &opts).unwrap();
    // The points within the fit's reliability bound (eq. (1) error <= 0.1).
    for pb in b.points.iter().filter(|p| p.rel_error <= 0.1) {
        let pa = a.points.iter().find(|p| p.m == pb.m * k).unwrap();
        assert!((pa.tau_s - pb.tau_s).abs() < 1e-9 * pa.tau_s);
        // Non-overlapping starts at multiples of k only: the averaged estimate uses a
        // k-th of the raw overlaps, so agreement is statistical, within eq. (1) errors.
        let e = (pb.avar / pa.avar - 1.0).abs();
        assert!(e < 3.0 * pb.rel_error, "m {}: {e}", pb.m);
    }
}

/// The same run with a temperature term (25 degC +- 1.5 degC over a 20-minute cycle, the
/// rate 2e-3 u/s per degC) and a gap of 30 s lost at 66.7 min, besides the warm-up, spikes
/// and drift: trimmed, split at the gap (or filled), cleared of spikes, compensated for
/// temperature and detrended, Q N B K are the clean run's (trimmed alike, no gap); without
/// the chain (the gap read on over) they are not. (A gap halfway through leaves no segment
/// long enough for the longest tau: K then rests on shorter ones; README gives the figure.)
#[test]
fn the_chain_with_a_temperature_term_and_a_gap() {
    for (mode, split_outliers) in [
        (GapMode::Split, false),
        (GapMode::Fill, false),
        (GapMode::Split, true),
    ] {
        chain_with_a_temperature_term_and_a_gap(mode, split_outliers);
    }
}

/// (`split_outliers`: the run also split at each spike, `mad:6:split`.)
fn chain_with_a_temperature_term_and_a_gap(mode: GapMode, split_outliers: bool) {
    let clean = clean_rate();
    let temp: Vec<f64> = (0..LEN)
        .map(|i| 25.0 + 1.5 * (i as f64 * DT * std::f64::consts::TAU / 1200.0).sin())
        .collect();
    let mut dirty = corrupted(&clean);
    for (r, t) in dirty.iter_mut().zip(&temp) {
        *r += 2e-3 * (t - 25.0);
    }
    let (gap_at, lost) = (400_000, 3_000);
    let cut = |v: &[f64]| -> Vec<f64> { [&v[..gap_at], &v[gap_at + lost..]].concat() };
    let run = Run {
        rate: cut(&dirty),
        dt_s: DT,
        gaps: rate_gaps(
            &[Gap {
                row: gap_at,
                missing: lost,
            }],
            SampleKind::Rate,
        ),
        temperature: Some(("T_degC".into(), cut(&temp))),
    };
    let chain = Preprocess {
        trim_start: Some(Span::Seconds(10.0 * WARMUP_S)),
        gaps: Some(mode),
        outliers: Some(if split_outliers {
            Outliers::new(6.0, 1000).unwrap().splitting()
        } else {
            Outliers::new(6.0, 1000).unwrap()
        }),
        temp_comp: Some(TempComp::Linear),
        detrend: Some(Detrend::Linear),
        ..Preprocess::default()
    };
    let raw_rate = run.rate.clone();
    let out = preprocess(run, &chain).unwrap();
    let t = out.log.temperature.clone().unwrap();
    let g = out.log.gaps.unwrap();
    let segments = if mode == GapMode::Split { 2 } else { 1 };
    assert_eq!((g.count, g.missing, g.segments), (1, lost, segments));
    assert!(
        (t.slope.unwrap() / 2e-3 - 1.0).abs() < 0.02,
        "slope {:?}",
        t.slope
    );
    let Prepared {
        rate: reference, ..
    } = preprocess(
        Run::plain(clean, DT),
        &Preprocess {
            trim_start: chain.trim_start,
            ..Preprocess::default()
        },
    )
    .unwrap();
    let want = fitted(reference, DT);
    let got = fitted_segments(out.rate, &out.segments, out.dt_s);
    let raw = fitted(raw_rate, DT);
    let tolerance = [0.01, 0.01, 0.05, 0.3];
    let worst = compare(
        &format!(
            "after the chain ({mode}{})",
            if split_outliers {
                ", outliers split"
            } else {
                ""
            }
        ),
        &got,
        &want,
        &tolerance,
    );
    assert_eq!(worst, 0.0, "a term beyond its tolerance by {worst}");
    let without = compare("without it", &raw, &want, &[0.0; 4]);
    assert!(
        without > 0.5,
        "without the chain the fit is off by {without}"
    );
}

#[test]
fn a_length_is_finite_in_seconds() {
    // (seen while writing the steps fuzz target's round trip) `1e308h` is a finite number of hours
    // but not of seconds: it read as an infinite length, written back as `infs`, which does
    // not read. It is refused as any length that is not one.
    for s in ["1e308h", "1e307min", "3e306h"] {
        assert!(s.parse::<Span>().is_err(), "{s}");
    }
    let long: Span = "1e300h".parse().unwrap();
    assert_eq!(long, Span::Seconds(1e300 * 3600.0));
    assert_eq!(long.to_string().parse::<Span>().unwrap(), long);
    assert_eq!("10min".parse::<Span>().unwrap(), Span::Seconds(600.0));
}
