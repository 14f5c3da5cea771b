//! Each step against a naive reference or a series whose answer is known.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::*;

fn white(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| StandardNormal.sample(&mut rng)).collect()
}

#[test]
fn spans_read_with_their_unit() {
    assert_eq!("600s".parse::<Span>(), Ok(Span::Seconds(600.0)));
    assert_eq!("10min".parse::<Span>(), Ok(Span::Seconds(600.0)));
    assert_eq!("1.5h".parse::<Span>(), Ok(Span::Seconds(5400.0)));
    assert_eq!("5000samples".parse::<Span>(), Ok(Span::Samples(5000)));
    for bad in ["600", "-5s", "10 parsecs", "s", ""] {
        assert!(bad.parse::<Span>().is_err(), "{bad}");
    }
    assert_eq!(Span::Seconds(600.0).samples(0.004), 150_000);
    assert_eq!(
        "mad:6".parse::<Outliers>().unwrap().window,
        Outliers::WINDOW
    );
    assert_eq!(
        "mad:4.5:200".parse::<Outliers>(),
        Ok(Outliers {
            factor: 4.5,
            window: 200,
            split: false,
        })
    );
    let split: Outliers = "mad:6:split".parse().unwrap();
    assert!(split.split && split.window == Outliers::WINDOW);
    assert_eq!(split.to_string().parse::<Outliers>(), Ok(split));
    assert_eq!(
        "mad:6:500:split".parse::<Outliers>(),
        Ok(Outliers::new(6.0, 500).unwrap().splitting())
    );
    for bad in [
        "mad:0",
        "mad:-1",
        "mad:6:2",
        "sigma:6",
        "mad:6:100:1",
        "mad:split",
        "mad:6:split:100",
    ] {
        assert!(bad.parse::<Outliers>().is_err(), "{bad}");
    }
}

#[test]
fn trim_cuts_exactly_and_refuses_too_much() {
    let v: Vec<f64> = (0..10).map(f64::from).collect();
    assert_eq!(
        trim(v.clone(), 3, 2).unwrap(),
        vec![3.0, 4.0, 5.0, 6.0, 7.0]
    );
    assert_eq!(
        trim(v, 5, 4),
        Err(PreprocessError::TrimTooLong {
            trimmed: 9,
            samples: 10
        })
    );
}

#[test]
fn outliers_are_the_spikes_put_in_and_take_their_windows_median() {
    let mut rate = white(20_000, 7);
    let spikes = [17, 4_000, 4_001, 12_345, 19_999];
    for &i in &spikes {
        rate[i] += 50.0;
    }
    let before = rate.clone();
    let o = Outliers::new(6.0, 1000).unwrap();
    assert_eq!(outliers(&mut rate, o), spikes.to_vec());
    // Each replaced by the naive median of its window (windows of 1000 side by side).
    for &i in &spikes {
        let w = i / 1000;
        let mut block = before[w * 1000..(w + 1) * 1000].to_vec();
        block.sort_by(f64::total_cmp);
        assert_eq!(rate[i], block[500]);
    }
    let changed = rate.iter().zip(&before).filter(|(a, b)| a != b).count();
    assert_eq!(changed, spikes.len());
}

#[test]
fn a_quantised_rate_keeps_its_codes_and_loses_a_burst_of_spikes() {
    // Mostly one code, one step off in 1 % of the samples (MAD 0), and a burst of 30
    // spikes of 100 codes in one window: every spike found, no ordinary code.
    let mut rate: Vec<f64> = (0..5000)
        .map(|i| if i % 100 == 37 { 1.0 } else { 0.0 })
        .collect();
    let burst: Vec<usize> = (2000..2030).collect();
    for &i in &burst {
        rate[i] = 100.0;
    }
    let found = outliers(&mut rate, Outliers::new(6.0, 1000).unwrap());
    assert_eq!(found, burst);
    assert_eq!(rate.iter().filter(|&&v| v == 1.0).count(), 50);
    // A single spike in a window of 20 (fewer samples than 36 = 6^2).
    let mut short = vec![0.0; 20];
    short[7] = 1.0;
    short[11] = 50.0;
    assert_eq!(
        outliers(&mut short, Outliers::new(6.0, 20).unwrap()),
        vec![11]
    );
}

#[test]
fn a_quantised_rate_keeps_its_codes_and_loses_its_spike() {
    // Mostly one code (MAD 0), a fifth of the samples one step off.
    let mut rate: Vec<f64> = (0..5000)
        .map(|i| match i % 10 {
            3 => 1.0,
            7 => -1.0,
            _ => 0.0,
        })
        .collect();
    rate[2500] = 100.0;
    let found = outliers(&mut rate, Outliers::new(6.0, 1000).unwrap());
    assert_eq!(found, vec![2500]);
    assert_eq!(rate[2500], 0.0);
}

#[test]
fn detrend_recovers_a_known_polynomial() {
    let dt = 0.01;
    let (c0, c1, c2) = (3.0, 2e-2, -1e-4);
    let poly: Vec<f64> = (0..100_000)
        .map(|i| {
            let t = i as f64 * dt;
            c0 + c1 * t + c2 * t * t
        })
        .collect();
    let mut q = poly.clone();
    let c = detrend(&mut q, dt, Detrend::Quadratic).unwrap();
    for (got, want) in c.iter().zip([c0, c1, c2]) {
        assert!((got - want).abs() <= 1e-9 * want.abs(), "{got} vs {want}");
    }
    assert!(
        q.iter().all(|r| r.abs() < 1e-9),
        "what is left of the drift"
    );
    // A line plus white noise: the line's coefficients within their standard errors.
    let noise = white(100_000, 3);
    let mut l: Vec<f64> = noise
        .iter()
        .enumerate()
        .map(|(i, e)| c0 + c1 * i as f64 * dt + e)
        .collect();
    let c = detrend(&mut l, dt, Detrend::Linear).unwrap();
    let span_s = 100_000.0 * dt;
    // Standard error of the slope: sigma / sqrt(n T^2 / 12).
    let se1 = 1.0 / (100_000.0 * span_s * span_s / 12.0).sqrt();
    assert!((c[1] - c1).abs() < 4.0 * se1, "{} vs {c1} (se {se1})", c[1]);
    assert!((c[0] - c0).abs() < 4.0 * 2.0 / 100_000f64.sqrt());
    assert!(detrend(&mut [1.0, 2.0, 3.0], dt, Detrend::Quadratic).is_err());
}

#[test]
fn average_is_the_naive_mean_of_each_group() {
    let v = white(1003, 11);
    let a = average(&v, 10).unwrap();
    assert_eq!(a.len(), 100);
    for (k, m) in a.iter().enumerate() {
        let naive: f64 = v[10 * k..10 * k + 10].iter().sum::<f64>() / 10.0;
        assert!((m - naive).abs() < 1e-15);
    }
    assert_eq!(average(&v, 0), Err(PreprocessError::AverageZero));
    assert!(average(&v, 600).is_err());
}

#[test]
fn the_chain_logs_what_it_did_in_the_runs_own_positions() {
    let dt = 0.01;
    let mut rate = white(50_000, 5);
    rate[30_000] = 80.0;
    let p = Preprocess {
        trim_start: Some(Span::Seconds(100.0)),
        trim_end: Some(Span::Samples(1000)),
        outliers: Some(Outliers::new(6.0, 1000).unwrap()),
        detrend: Some(Detrend::Linear),
        average: Some(4),
        ..Preprocess::default()
    };
    let Prepared {
        rate: out,
        dt_s: dt_out,
        log,
        ..
    } = preprocess(Run::plain(rate, dt), &p).unwrap();
    assert_eq!(log.samples_in, 50_000);
    assert_eq!(log.trim_start_s, Some(100.0));
    assert_eq!(log.trim_end_s, Some(10.0));
    let o = log.outliers.unwrap();
    assert_eq!((o.count, o.positions), (1, vec![30_000]));
    assert_eq!(log.detrend.unwrap().coefficients.len(), 2);
    // 50 000 - 10 000 - 1000 = 39 000 samples, averaged by 4: 9750 groups, none left.
    assert_eq!(out.len(), 9750);
    assert_eq!(log.samples_out, 9750);
    assert_eq!(log.average.unwrap().dropped, 0);
    assert!((dt_out - 0.04).abs() < 1e-15);
    assert!(Preprocess::default().is_empty() && !p.is_empty());
}

#[test]
fn a_step_is_taken_out_alone() {
    let all = Preprocess {
        trim_start: Some(Span::Seconds(60.0)),
        trim_end: Some(Span::Samples(10)),
        outliers: Some(Outliers::new(6.0, 1000).unwrap()),
        detrend: Some(Detrend::Linear),
        average: Some(2),
        gaps: Some(GapMode::Split),
        temp_comp: Some(TempComp::Linear),
    };
    for s in Step::ALL {
        let less = all.without(s);
        assert!(all.has(s) && !less.has(s), "{s:?}");
        for other in Step::ALL.into_iter().filter(|&o| o != s) {
            assert!(less.has(other), "{s:?} took {other:?} out too");
        }
    }
    assert!(Step::ALL.iter().all(|&s| !Preprocess::default().has(s)));
}

#[test]
fn steps_text_reads_in_the_order_they_apply() {
    let t = StepsText {
        average: Some(2),
        outliers: Some("mad:6".into()),
        trim_start: Some("10min".into()),
        ..StepsText::default()
    };
    assert_eq!(
        t.to_string(),
        "trim_start = 10min, outliers = mad:6, average = 2"
    );
    assert_eq!(StepsText::default().to_string(), "none");
}
