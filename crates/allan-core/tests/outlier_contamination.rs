//! The outlier step's log says when it replaced too much: a simulated white-noise run with
//! a known share of its samples disturbed (spikes of 20 standard deviations at seeded
//! distinct positions) reports that share, calls more than 1 % contamination, and lists
//! every position, however many, in the run as read.

use allan_core::preprocess::{OutlierLog, Outliers, Preprocess, Run, Span, preprocess};
use allan_core::sim::{NoiseSpec, simulate};
use rand::SeedableRng;
use rand::seq::index::sample;

const DT: f64 = 0.01;
const LEN: usize = 200_000;
const TRIM: usize = 5_000;

/// White rate noise (N = 1e-3 u/sqrt(s)) with `spikes` of its samples after the first
/// `TRIM` disturbed; returns the rate and the disturbed positions, sorted.
fn contaminated(spikes: usize, seed: u64) -> (Vec<f64>, Vec<usize>) {
    let n = 1e-3;
    let spec = NoiseSpec {
        n,
        ..NoiseSpec::default()
    };
    let mut rate: Vec<f64> = simulate(&spec, DT, LEN, seed)
        .iter()
        .map(|x| x / DT)
        .collect();
    let sd = n / DT.sqrt();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut at: Vec<usize> = sample(&mut rng, LEN - TRIM, spikes)
        .into_iter()
        .map(|i| i + TRIM)
        .collect();
    at.sort_unstable();
    for (k, &i) in at.iter().enumerate() {
        rate[i] += if k % 2 == 0 { 20.0 } else { -20.0 } * sd;
    }
    (rate, at)
}

fn outlier_log(rate: Vec<f64>) -> OutlierLog {
    let steps = Preprocess {
        trim_start: Some(Span::Samples(TRIM)),
        outliers: Some(Outliers::new(6.0, 1000).unwrap()),
        ..Preprocess::default()
    };
    preprocess(Run::plain(rate, DT), &steps)
        .unwrap()
        .log
        .outliers
        .unwrap()
}

#[test]
fn three_percent_replaced_is_contamination() {
    let tested = LEN - TRIM;
    // 3 % of the samples tested.
    let spikes = 3 * tested / 100;
    let (rate, at) = contaminated(spikes, 7);
    let log = outlier_log(rate);
    assert_eq!(log.count, spikes);
    assert_eq!(log.tested, tested);
    assert!((log.fraction() - 0.03).abs() < 1e-15, "{}", log.fraction());
    assert!(log.is_contamination());
    // Every position, in the run as read (the trim counted), not only the first 100.
    assert_eq!(log.all_positions, at);
    assert_eq!(log.positions, at[..OutlierLog::LISTED].to_vec());
    let c = log.contamination().unwrap();
    assert_eq!((c.count, c.tested, c.split), (spikes, tested, false));
    let text = log.warning().unwrap();
    assert!(
        text.starts_with(&format!("{spikes} of {tested} samples (3.0 %) replaced")),
        "{text}"
    );
    assert!(text.contains("contamination, not outliers"), "{text}");
}

#[test]
fn half_a_percent_replaced_is_outliers() {
    let tested = LEN - TRIM;
    let spikes = tested / 200;
    let (rate, at) = contaminated(spikes, 8);
    let log = outlier_log(rate);
    assert_eq!(log.count, spikes);
    assert!((log.fraction() - 0.005).abs() < 1e-15);
    assert!(!log.is_contamination());
    assert_eq!(log.contamination(), None);
    assert_eq!(log.warning(), None);
    assert_eq!(log.all_positions, at);
    // Just over the limit: one sample more than 1 % is contamination, exactly 1 % is not.
    let one = tested / 100;
    for (extra, want) in [(0, false), (1, true)] {
        let (rate, _) = contaminated(one + extra, 9);
        let log = outlier_log(rate);
        assert_eq!(log.count, one + extra);
        assert_eq!(log.is_contamination(), want, "{} outliers", one + extra);
    }
}
