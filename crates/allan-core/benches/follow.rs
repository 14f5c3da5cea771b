//! The cost of following a recording: a 3-hour run at 250 Hz of 8 channels (2.7 M samples
//! each, rates with a bias) grown by one second (250 rows) per update, against analysing
//! the whole run again.
//!
//! * `append_1s_curves`: the 8 curves brought up to date and read out (noise types
//!   refreshed as they fall due);
//! * `append_1s_update`: the same, each curve fitted (MPO) and its B and K targets
//!   predicted: what one update of `analyze --follow` computes;
//! * `append_1s_file`: `append_1s_update` with the rows written to a text file and read
//!   back through the follower (poll, parse, check);
//! * `whole_run`: the batch analysis and fit of the 8 channels, what an update costs
//!   without the incremental sums.

use std::hint::black_box;
use std::io::Write;

use allan_core::follow::{FollowSpec, FollowedFit, Growing, GrowingCurve};
use allan_core::load::{Format, TextOptions};
use allan_core::plan::{PlanOptions, target_status};
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{
    AllanVariance, AnalysisOptions, Estimator, FitOptions, SampleKind, Term, analyze_samples,
    fit_curve,
};
use criterion::{Criterion, criterion_group, criterion_main};

const RATE_HZ: usize = 250;
const DT: f64 = 1.0 / RATE_HZ as f64;
const SAMPLES: usize = 3 * 3600 * RATE_HZ;
const CHANNELS: usize = 8;
/// Rows appended while the benchmark runs (beyond the 3 hours): 2 hours' worth.
const SPARE: usize = 2 * 3600 * RATE_HZ;

fn channel(seed: u64, len: usize) -> Vec<f64> {
    let spec = NoiseSpec {
        n: 2e-3,
        b: 4e-4,
        k: 2e-5,
        ..NoiseSpec::default()
    };
    simulate(&spec, DT, len, seed)
        .iter()
        .map(|x| x / DT + 7.3e-3)
        .collect()
}

const PLAN: PlanOptions = PlanOptions {
    dt_s: DT,
    estimator: Estimator::Overlapping,
    max_error: 0.1,
    method: allan_core::FitMethod::Mpo,
};
const TARGETS: [(Term, f64); 2] = [(Term::B, 0.1), (Term::K, 0.2)];

/// The fit made from scratch and the targets: what a batch analysis computes.
fn fit_and_targets(curve: &AllanVariance, samples: usize) -> usize {
    let fit = fit_curve(curve, &FitOptions::default()).unwrap();
    target_status(&fit.coefficients, samples, &TARGETS, &PLAN).len()
}

/// The followed fit (made again when it could have changed) and the targets.
fn followed(fit: &mut FollowedFit, curve: &AllanVariance, samples: usize) -> usize {
    fit.fit(curve, &FitOptions::default(), samples).unwrap();
    fit.targets(&TARGETS, samples, &PLAN).len()
}

fn bench(c: &mut Criterion) {
    let data: Vec<Vec<f64>> = (0..CHANNELS as u64)
        .map(|s| channel(100 + s, SAMPLES + SPARE))
        .collect();
    let options = AnalysisOptions::default();
    let grown = |upto: usize| -> Vec<GrowingCurve> {
        data.iter()
            .map(|d| {
                let mut g = GrowingCurve::new(SampleKind::Rate, DT, 1.0, &options).unwrap();
                g.extend(&d[..upto]);
                g
            })
            .collect()
    };

    let mut g = c.benchmark_group("follow_3h_250Hz_8ch");
    g.sample_size(30);
    for with_fit in [false, true] {
        let mut curves = grown(SAMPLES);
        let mut fits = vec![FollowedFit::default(); CHANNELS];
        let mut at = SAMPLES;
        let name = if with_fit {
            "append_1s_update"
        } else {
            "append_1s_curves"
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                if at + RATE_HZ > SAMPLES + SPARE {
                    curves = grown(SAMPLES);
                    at = SAMPLES;
                }
                let mut n = 0;
                for ((curve, d), fit) in curves.iter_mut().zip(&data).zip(&mut fits) {
                    curve.extend(black_box(&d[at..at + RATE_HZ]));
                    let v = curve.curve().unwrap();
                    n += if with_fit {
                        followed(fit, &v, curve.samples())
                    } else {
                        v.points.len()
                    };
                }
                at += RATE_HZ;
                n
            });
        });
    }

    // The parts of an update for one channel: its fit, and its targets.
    let mut one = grown(SAMPLES).swap_remove(0);
    let v = one.curve().unwrap();
    let fit = fit_curve(&v, &FitOptions::default()).unwrap();
    g.bench_function("fit_one_channel", |b| {
        b.iter(|| fit_curve(black_box(&v), &FitOptions::default()).unwrap());
    });
    g.bench_function("targets_one_channel", |b| {
        b.iter(|| target_status(black_box(&fit.coefficients), SAMPLES, &TARGETS, &PLAN));
    });

    // Through a file: rows written, polled, parsed and checked.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("growing.csv");
    let rows = |from: usize, to: usize| -> String {
        let mut s = String::with_capacity((to - from) * 16 * (CHANNELS + 1));
        for i in from..to {
            s.push_str(&format!("{:.3}", i as f64 * DT));
            for d in &data {
                s.push_str(&format!(",{:.8e}", d[i % (SAMPLES + SPARE)]));
            }
            s.push('\n');
        }
        s
    };
    let header: String = std::iter::once("time".to_owned())
        .chain((1..=CHANNELS).map(|k| format!("g{k}")))
        .collect::<Vec<_>>()
        .join(",");
    let mut file = std::fs::File::create(&path).unwrap();
    writeln!(file, "{header}").unwrap();
    for start in (0..SAMPLES).step_by(1 << 18) {
        file.write_all(rows(start, (start + (1 << 18)).min(SAMPLES)).as_bytes())
            .unwrap();
    }
    file.flush().unwrap();
    let spec = FollowSpec {
        format: Format::Text,
        text: TextOptions::default(),
        columns: Vec::new(),
        kind: SampleKind::Rate,
        scales: Vec::new(),
        dt_s: None,
        fallback_dt_s: None,
        analysis: options.clone(),
    };
    let mut growing = Growing::open(&path, spec).unwrap();
    growing.poll(false).unwrap();
    assert_eq!(growing.samples(), SAMPLES);
    let mut at = SAMPLES;
    let mut fits = vec![FollowedFit::default(); CHANNELS];
    g.bench_function("append_1s_file", |b| {
        b.iter_batched(
            || {
                let s = rows(at, at + RATE_HZ);
                at += RATE_HZ;
                s
            },
            |text| {
                file.write_all(text.as_bytes()).unwrap();
                file.flush().unwrap();
                let u = growing.poll(false).unwrap();
                assert_eq!(u.added, RATE_HZ);
                let samples = growing.samples();
                growing
                    .curves()
                    .iter()
                    .zip(&mut fits)
                    .map(|(v, fit)| followed(fit, v.as_ref().unwrap(), samples))
                    .sum::<usize>()
            },
            criterion::BatchSize::PerIteration,
        );
    });
    g.sample_size(10);
    g.bench_function("whole_run", |b| {
        b.iter(|| {
            data.iter()
                .map(|d| {
                    let v =
                        analyze_samples(d[..SAMPLES].to_vec(), DT, SampleKind::Rate, 1.0, &options)
                            .unwrap();
                    fit_and_targets(&v, SAMPLES)
                })
                .sum::<usize>()
        });
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
