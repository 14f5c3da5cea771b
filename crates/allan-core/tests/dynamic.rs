//! The dynamic Allan deviation and the halves check on simulated runs whose truth is
//! known: a stationary run, and the same run with a thermal warm-up at its start.

use allan_core::AnalysisOptions;
use allan_core::dynamic::{Halves, default_window, dynamic, halves, halves_of_segments};
use allan_core::preprocess::Segments;
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{SampleKind, Series, analyze_samples};

const DT: f64 = 0.01;
const LEN: usize = 1 << 18; // 44 min at 100 Hz

fn run(seed: u64, warmup: bool) -> Vec<f64> {
    let spec = NoiseSpec {
        n: 1e-3,
        b: 2e-4,
        ..NoiseSpec::default()
    };
    let rate = Series::new(simulate(&spec, DT, LEN, seed), DT, SampleKind::Increments)
        .unwrap()
        .rate();
    rate.iter()
        .enumerate()
        .map(|(i, r)| {
            r + if warmup {
                0.05 * (-(i as f64) * DT / 120.0).exp()
            } else {
                0.0
            }
        })
        .collect()
}

fn opts() -> AnalysisOptions {
    AnalysisOptions {
        confidence: None,
        ..Default::default()
    }
}

/// The sigma of window `w` at its longest tau.
fn last_adev(w: &allan_core::dynamic::Window) -> f64 {
    w.curve.points.last().unwrap().avar.sqrt()
}

#[test]
fn each_window_is_its_slice_analysed() {
    let rate = run(1, false);
    let (window, step) = (10_000, 7_000);
    let map = dynamic(&rate, DT, window, step, &opts()).unwrap();
    assert_eq!(map.len(), (LEN - window) / step + 1);
    for (k, w) in map.iter().enumerate() {
        assert!((w.start_s - (k * step) as f64 * DT).abs() < 1e-9);
        let s = k * step;
        let direct = analyze_samples(
            rate[s..s + window].to_vec(),
            DT,
            SampleKind::Rate,
            1.0,
            &opts(),
        )
        .unwrap();
        assert_eq!(w.curve, direct);
    }
    assert_eq!(default_window(LEN), (LEN / 8, LEN / 32));
    assert!(dynamic(&rate, DT, LEN + 1, 10, &opts()).is_err());
    assert!(dynamic(&rate, DT, 100, 0, &opts()).is_err());
}

#[test]
fn a_warm_up_shows_in_the_first_windows_and_the_halves() {
    let (window, step) = default_window(LEN);
    let warm = dynamic(&run(2, true), DT, window, step, &opts()).unwrap();
    let calm = dynamic(&run(2, false), DT, window, step, &opts()).unwrap();
    // The last half of the windows, long after the warm-up: their typical sigma.
    let mut late: Vec<f64> = warm[warm.len() / 2..].iter().map(last_adev).collect();
    late.sort_by(f64::total_cmp);
    let typical = late[late.len() / 2];
    let first = last_adev(&warm[0]);
    eprintln!(
        "sigma at the longest tau ({} s): first window {first:.3e}, the late windows' median {typical:.3e}, the same window without warm-up {:.3e}",
        warm[0].curve.points.last().unwrap().tau_s,
        last_adev(&calm[0])
    );
    assert!(first > 3.0 * typical, "the warm-up is not visible");
    assert!(last_adev(&calm[0]) < 2.0 * typical);
    // The halves: the warm-up run's first half is the noisier at long taus.
    let h = halves(&run(2, true), DT, &AnalysisOptions::default()).unwrap();
    let v = h.verdict();
    eprintln!("warm-up run: {v}");
    assert!(
        h.differing().count() > 0 && v.contains("first half noisier"),
        "{v}"
    );
    // Stationary runs agree: at most one of five seeds with a false alarm.
    let alarms = (10..15)
        .filter(|&seed| {
            let h = halves(&run(seed, false), DT, &AnalysisOptions::default()).unwrap();
            eprintln!("stationary run {seed}: {}", h.verdict());
            h.differing().count() > 0
        })
        .count();
    assert!(
        alarms <= 1,
        "{alarms} of 5 stationary runs said their halves differ"
    );
    assert_eq!(Halves::LIMIT, 3.0);
}

/// A run split into segments (at gaps or outliers): each half keeps the boundaries that
/// fall in it: stationary halves still agree,
/// and a second half with twice the white noise is found the noisier at every short tau.
#[test]
fn the_halves_of_a_split_run_keep_their_segments() {
    let rate = run(3, false);
    let cut = Segments {
        starts: vec![0, LEN / 4, LEN / 2 + 1000],
        offsets: vec![0, 50, 80],
    };
    let calm = halves_of_segments(&rate, &cut, DT, &AnalysisOptions::default()).unwrap();
    assert_eq!(calm.differing().count(), 0, "{}", calm.verdict());
    let louder: Vec<f64> = rate
        .iter()
        .enumerate()
        .map(|(i, r)| if i >= LEN / 2 { 2.0 * r } else { *r })
        .collect();
    let h = halves_of_segments(&louder, &cut, DT, &AnalysisOptions::default()).unwrap();
    // A level step where a segment begins in the first half: no difference spans it
    // when the boundary is kept, so the halves agree; read on over it, they would not.
    let stepped: Vec<f64> = rate
        .iter()
        .enumerate()
        .map(|(i, r)| if i >= LEN / 4 { r + 0.05 } else { *r })
        .collect();
    let kept = halves_of_segments(&stepped, &cut, DT, &AnalysisOptions::default()).unwrap();
    assert_eq!(kept.differing().count(), 0, "{}", kept.verdict());
    let over = halves(&stepped, DT, &AnalysisOptions::default()).unwrap();
    assert!(
        over.verdict().contains("first half noisier"),
        "{}",
        over.verdict()
    );
    eprintln!("split run, second half doubled: {}", h.verdict());
    assert!(h.verdict().contains("second half noisier"));
    // sigma^2 ratio 1/4 where white noise dominates (the shortest taus).
    let first = h.points[0];
    assert!((first.ratio - 0.25).abs() < 0.01, "{}", first.ratio);
    assert!(first.z < -Halves::LIMIT);
}
