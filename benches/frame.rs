//! Frame time of the window's state: 16 curves (8 channels x 2 runs) of 200 points each
//! shown with their fits, the results table, and a load job running (its progress bar
//! drawn). One iteration = one egui frame (layout of every panel and plot) plus the
//! tessellation eframe does before handing meshes to the GPU; no display is needed
//! (egui_kittest). The GPU upload and draw are not included.

use std::hint::black_box;
use std::sync::Arc;

use allan_core::sim::{NoiseSpec, simulate};
use allan_core::unit::{ChannelSpec, UnitSpec};
use allan_core::{AnalysisOptions, SampleKind, Series, TauGrid, analyze};
use allan_studio::app::{Command, CurveId, Model, Settings, Studio};
use allan_worker::{ChannelRun, Envelope, LoadedRun, LoadedUnit, WorkerError};
use criterion::{Criterion, criterion_group, criterion_main};
use egui_kittest::Harness;

const CHANNELS: usize = 8;
const RUNS: usize = 2;
const POINTS: usize = 200;
const SAMPLES: usize = 1 << 17;

fn unit() -> LoadedUnit {
    let dt = 0.004;
    let spec = NoiseSpec {
        q: 0.1,
        n: 1.0,
        b: 0.5,
        k: 0.01,
        r: 0.0,
    };
    // 200 distinct averaging factors, log-spaced from 1 to L/4.
    let mut list: Vec<usize> = Vec::new();
    for j in 0..POINTS {
        let m = ((SAMPLES / 4) as f64)
            .powf(j as f64 / (POINTS - 1) as f64)
            .round() as usize;
        list.push(list.last().map_or(m.max(1), |&p: &usize| m.max(p + 1)));
    }
    let options = AnalysisOptions {
        grid: TauGrid::List(list),
        ..Default::default()
    };
    let runs = (0..RUNS)
        .map(|r| LoadedRun {
            dt_s: dt,
            channels: (0..CHANNELS)
                .map(|c| {
                    let x = simulate(&spec, dt, SAMPLES, (r * CHANNELS + c) as u64);
                    let curve = analyze(
                        &Series::new(x.clone(), dt, SampleKind::Rate).unwrap(),
                        &options,
                    )
                    .unwrap();
                    assert_eq!(curve.points.len(), POINTS);
                    ChannelRun {
                        stationarity: Default::default(),
                        curve: Arc::new(curve),
                        envelope: Arc::new(Envelope::new(&x, 1.0, dt)),
                        spectrum: Arc::default(),
                        temperature: None,
                    }
                })
                .collect(),
        })
        .collect();
    LoadedUnit {
        spec: UnitSpec {
            path: "bench.toml".into(),
            name: "bench".into(),
            dt_s: Some(dt),
            fallback_dt_s: None,
            input: SampleKind::Rate,
            format: Default::default(),
            text: Default::default(),
            runs: (0..RUNS).map(|r| format!("run{r}.csv").into()).collect(),
            preprocess: Default::default(),
            run_preprocess: Vec::new(),
            channels: (0..CHANNELS)
                .map(|c| ChannelSpec {
                    name: format!("G{c}"),
                    sensor: allan_core::units::SensorKind::Gyro,
                    column: format!("G{c}"),
                    scale: 1.0,
                    unit: "deg/s".parse().unwrap(),
                    limits: [None, Some(1.0), Some(30.0), None, None],
                    bias_limit: allan_core::unit::BiasLimit::Coefficient,
                })
                .collect(),
        },
        runs,
    }
}

fn bench(c: &mut Criterion) {
    let mut model = Model::new(Settings::default());
    model.add_source(
        vec!["bench.toml".into()],
        unit(),
        None,
        None,
        Default::default(),
    );
    let all = (0..CHANNELS)
        .flat_map(|channel| {
            (0..RUNS).map(move |run| {
                (
                    CurveId {
                        source: 1,
                        channel,
                        run,
                    },
                    true,
                )
            })
        })
        .collect();
    model.apply(Command::SetVisible(all));
    let mut h = Harness::builder()
        .with_size([1400.0, 900.0])
        .build_ui_state(|ui, app: &mut Studio| app.frame(ui), Studio::new(model));
    // Fits and the table in, then a job that runs until the bench ends.
    while !h.state().settled() {
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    h.state_mut()
        .model
        .run_open(vec!["running.csv".into()], |ctx| {
            while !ctx.cancelled() {
                ctx.progress("reading (bench)", 0.5);
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
            Err(WorkerError::Cancelled)
        });
    h.step();
    assert!(h.state().model.busy());
    assert_eq!(
        h.state().model.sources[0].fits.len(),
        CHANNELS * RUNS,
        "every curve fitted"
    );
    assert_eq!(
        allan_studio::app::curves_shown(&h.state().model).len(),
        CHANNELS * RUNS
    );
    c.bench_function(
        "frame: 16 curves x 200 points, fits, table, a job running",
        |b| {
            b.iter(|| {
                h.step();
                let shapes = h.output().shapes.clone();
                let ppp = h.output().pixels_per_point;
                black_box(h.ctx.tessellate(shapes, ppp).len())
            });
        },
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
