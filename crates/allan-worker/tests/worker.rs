//! The worker's contract: cancellation, errors and panics as events, superseding, and the
//! jobs' results against the engine called directly.

use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Duration;

use allan_core::fit::Fit;
use allan_core::fit::{FitMethod, FitOptions, fit_curve};
use allan_core::report::{analyze_run, load_run};
use allan_core::spectrum::{segment_for, welch};
use allan_core::unit::read_unit;
use allan_core::{AnalysisOptions, TermSet};
use allan_worker::jobs::{fit, open_spec, open_unit, spectra};
use allan_worker::{Event, LoadedUnit, OpenPart, Slot, WorkerError};

/// The tests' messages: each job's typed result.
#[derive(Debug)]
#[allow(
    clippy::large_enum_variant,
    reason = "a test's messages, a few per test"
)]
enum Msg {
    Unit(Result<LoadedUnit, WorkerError>),
    Part(OpenPart),
    Fits(Result<Vec<Fit>, WorkerError>),
    Nothing(Result<(), WorkerError>),
}

/// A unit's spectra, made after its curves, equal Welch's on the rate the channel draws.
#[test]
fn spectra_follow_the_curves() {
    let mut w = Worker::new(0, 1024);
    let _h = open(
        &mut w,
        Slot::Load(1),
        open_unit(sample_unit(), AnalysisOptions::default(), |_| {}),
    );
    let unit = loop {
        if let Event::Done {
            message: Msg::Unit(u),
            ..
        } = next(&w)
        {
            break u.unwrap();
        }
    };
    // Increments: no spectrum comes with the curves.
    assert!(unit.channels().all(|(c, _)| c.spectrum().is_none()));
    let channels: Vec<_> = unit.channels().map(|(c, dt)| (c.clone(), dt)).collect();
    let _s = w.submit(Slot::Spectra(1), spectra(channels), Msg::Nothing);
    assert!(matches!(
        next(&w),
        Event::Done {
            message: Msg::Nothing(Ok(())),
            ..
        }
    ));
    let (c, dt_s) = unit.channels().nth(9).unwrap();
    let rate: Vec<f64> = c.envelope.samples().iter().map(|&v| f64::from(v)).collect();
    let direct = welch(&rate, dt_s, segment_for(rate.len())).unwrap();
    assert_eq!(c.spectrum().unwrap().as_ref().unwrap(), &direct);
    assert!(
        unit.channels()
            .all(|(c, _)| c.spectrum().is_some_and(|p| p.is_ok()))
    );
}

type Worker = allan_worker::Worker<Msg>;

/// Submits an open job whose parts and result come back as `Msg`s.
fn open(
    w: &mut Worker,
    slot: Slot,
    job: impl FnOnce(&allan_worker::Context<OpenPart>) -> Result<LoadedUnit, WorkerError>
    + Send
    + 'static,
) -> allan_worker::JobHandle {
    w.submit_in_parts(slot, job, Msg::Part, Msg::Unit)
}

const WAIT: Duration = Duration::from_secs(60);

fn next(w: &Worker) -> Event<Msg> {
    loop {
        match w.wait(WAIT).expect("an event within a minute") {
            Event::Progress { .. } | Event::Partial { .. } => {}
            e => return e,
        }
    }
}

fn sample_unit() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../sample_data/bins/unit.toml")
}

/// A job that holds the only thread until told to go.
fn blocker(w: &mut Worker, slot: Slot) -> (mpsc::Sender<()>, allan_worker::JobHandle) {
    let (go, wait) = mpsc::channel::<()>();
    let h = w.submit(
        slot,
        move |_| {
            let _ = wait.recv_timeout(WAIT);
            Ok(())
        },
        Msg::Nothing,
    );
    (go, h)
}

#[test]
fn dropping_a_handle_cancels_its_job() {
    let mut w = Worker::new(1, 64);
    let (go, first) = blocker(&mut w, Slot::Load(1));
    // Queued behind the blocker, then dropped before it starts: it never runs.
    let queued = open(
        &mut w,
        Slot::Load(2),
        open_unit(sample_unit(), AnalysisOptions::default(), |_| {}),
    );
    let queued_id = queued.id;
    drop(queued);
    go.send(()).unwrap();
    assert!(matches!(next(&w), Event::Done { job, .. } if job == first.id));
    assert!(matches!(next(&w), Event::Cancelled { job, .. } if job == queued_id));
    // A running job that watches its flag stops when its handle goes.
    let (started, is_started) = mpsc::channel::<()>();
    let running = w.submit(
        Slot::Load(3),
        move |ctx| {
            started.send(()).unwrap();
            while !ctx.cancelled() {
                std::thread::sleep(Duration::from_millis(1));
            }
            Err(WorkerError::caller(None, "stopped"))
        },
        Msg::Nothing,
    );
    let id = running.id;
    is_started.recv_timeout(WAIT).unwrap();
    drop(running);
    assert!(matches!(next(&w), Event::Cancelled { job, .. } if job == id));
}

#[test]
fn a_real_load_is_cancelled_mid_way() {
    let mut w = Worker::new(1, 1024);
    let h = open(
        &mut w,
        Slot::Load(1),
        open_unit(sample_unit(), AnalysisOptions::default(), |_| {}),
    );
    // Cancel at the first progress report of the gzip reader.
    loop {
        match w.wait(WAIT).expect("progress") {
            Event::Progress { stage, .. } if stage.starts_with("reading run1") => break,
            Event::Progress { .. }
            | Event::Partial {
                message: Msg::Part(OpenPart::Started(_)),
                ..
            } => {}
            e => panic!("finished before it was cancelled: {e:?}"),
        }
    }
    h.cancel();
    assert!(matches!(next(&w), Event::Cancelled { .. }));
}

#[test]
fn errors_and_panics_come_back_as_events() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "gx,gy\n1,2\n3,x\n").unwrap();
    let mut w = Worker::new(2, 64);
    let spec = allan_core::unit::UnitSpec {
        path: bad.clone(),
        name: "bad".into(),
        dt_s: Some(0.01),
        fallback_dt_s: None,
        input: allan_core::SampleKind::Increments,
        format: Default::default(),
        text: Default::default(),
        runs: vec![bad.clone()],
        preprocess: Default::default(),
        run_preprocess: Vec::new(),
        channels: ["gx", "gy"]
            .map(|c| allan_core::unit::ChannelSpec {
                name: c.into(),
                sensor: allan_core::units::SensorKind::Gyro,
                column: c.into(),
                scale: 1.0,
                unit: "deg/s".parse().unwrap(),
                limits: [None; 5],
                bias_limit: allan_core::unit::BiasLimit::Coefficient,
            })
            .to_vec(),
    };
    let _h = open(
        &mut w,
        Slot::Load(1),
        open_spec(spec, AnalysisOptions::default()),
    );
    match next(&w) {
        Event::Done {
            message: Msg::Unit(Err(e @ WorkerError::Load(_))),
            ..
        } => {
            let (m, file) = (e.to_string(), e.file());
            assert!(
                m.contains("bad.csv") && m.contains("line 3, column 2 ('gy'): 'x' is not a number"),
                "{m}"
            );
            assert_eq!(file.and_then(|f| f.file_name()), Some("bad.csv".as_ref()));
        }
        e => panic!("{e:?}"),
    }
    let _h = open(
        &mut w,
        Slot::Load(2),
        open_unit(
            dir.path().join("missing.toml"),
            AnalysisOptions::default(),
            |_| {},
        ),
    );
    match next(&w) {
        Event::Done {
            message: Msg::Unit(Err(e @ WorkerError::Load(_))),
            ..
        } => {
            let (m, file) = (e.to_string(), e.file());
            assert!(m.contains("missing.toml"), "{m}");
            assert_eq!(
                file.and_then(|f| f.file_name()),
                Some("missing.toml".as_ref())
            );
        }
        e => panic!("{e:?}"),
    }
    let _h = w.submit(
        Slot::Load(3),
        |_| -> Result<(), WorkerError> { panic!("index out of range") },
        Msg::Nothing,
    );
    match next(&w) {
        Event::Done {
            message: Msg::Nothing(Err(WorkerError::Panic(m))),
            ..
        } => assert_eq!(m, "index out of range"),
        e => panic!("{e:?}"),
    }
    // The worker goes on after a panic.
    let _h = w.submit(Slot::Load(4), |_| Ok(()), Msg::Nothing);
    assert!(matches!(
        next(&w),
        Event::Done {
            message: Msg::Nothing(Ok(())),
            ..
        }
    ));
}

#[test]
fn a_newer_job_supersedes_an_older_one_in_its_slot() {
    let mut w = Worker::new(1, 64);
    let slot = Slot::Fit(1, 0, 0);
    let (go, older) = blocker(&mut w, slot.clone());
    let (seen_tx, seen) = mpsc::channel::<bool>();
    let older_id = older.id;
    // The newer job runs after the older one (one thread) and reports; the older one
    // finishes first but its result is dropped.
    let newer = w.submit(
        slot.clone(),
        move |ctx| {
            seen_tx.send(ctx.cancelled()).unwrap();
            Ok(())
        },
        Msg::Nothing,
    );
    go.send(()).unwrap();
    match next(&w) {
        Event::Done { job, slot: s, .. } => {
            assert_eq!(job, newer.id);
            assert_eq!(s, slot);
        }
        e => panic!("{e:?}"),
    }
    assert!(!seen.recv().unwrap(), "the newer job is not cancelled");
    assert!(
        w.wait(Duration::from_millis(200)).is_none(),
        "nothing from job {older_id}"
    );
    drop(older);
}

/// The unit job's curves and a re-fit equal the engine called directly on the same files.
#[test]
fn jobs_give_the_engines_numbers() {
    let mut w = Worker::new(0, 1024);
    let _h = open(
        &mut w,
        Slot::Load(1),
        open_unit(sample_unit(), AnalysisOptions::default(), |_| {}),
    );
    // The unit's description first, then each channel of each run once, as it is done.
    let mut started = None;
    let mut arrived = Vec::new();
    let unit = loop {
        match w.wait(WAIT).expect("an event within a minute") {
            Event::Progress { .. } => {}
            Event::Partial {
                message: Msg::Part(OpenPart::Started(spec)),
                ..
            } => {
                assert!(started.is_none() && arrived.is_empty());
                started = Some(spec);
            }
            Event::Partial {
                message: Msg::Part(OpenPart::Channel { run, channel, data }),
                ..
            } => {
                assert!(started.is_some());
                arrived.push((run, channel, data));
            }
            Event::Done {
                message: Msg::Unit(u),
                ..
            } => break u.unwrap(),
            e => panic!("{e:?}"),
        }
    };
    assert_eq!(unit.runs.len(), 2);
    assert_eq!(unit.runs[0].channels.len(), 8);
    assert_eq!(started.unwrap().channels, unit.spec.channels);
    arrived.sort_by_key(|a| (a.0, a.1));
    let order: Vec<(usize, usize)> = arrived.iter().map(|a| (a.0, a.1)).collect();
    let all: Vec<(usize, usize)> = (0..2).flat_map(|r| (0..8).map(move |c| (r, c))).collect();
    assert_eq!(order, all);
    for (run, channel, data) in &arrived {
        // The very curve of the finished unit (shared, not recomputed).
        let done = &unit.runs[*run].channels[*channel];
        assert!(std::sync::Arc::ptr_eq(&data.curve, &done.curve));
    }
    let spec = read_unit(&sample_unit()).unwrap();
    let samples = load_run(&spec, 1, None).unwrap();
    assert_eq!(
        unit.runs[1].channels[5].envelope.len(),
        samples.columns[5].len()
    );
    let direct = analyze_run(&spec, 1, samples, &AnalysisOptions::default()).unwrap();
    for (c, d) in unit.runs[1].channels.iter().zip(&direct) {
        assert_eq!(*c.curve, *d);
    }
    let options = FitOptions {
        terms: "QNB".parse::<TermSet>().unwrap(),
        ..FitOptions::default()
    };
    let curve = unit.runs[1].channels[5].curve.clone();
    let _f = w.submit(
        Slot::Fit(1, 1, 5),
        fit(curve.clone(), options, vec![FitMethod::Mpo, FitMethod::Ls]),
        Msg::Fits,
    );
    let fits = match next(&w) {
        Event::Done {
            message: Msg::Fits(f),
            ..
        } => f.unwrap(),
        e => panic!("{e:?}"),
    };
    let ls = fit_curve(
        &curve,
        &FitOptions {
            method: FitMethod::Ls,
            ..options
        },
    )
    .unwrap();
    assert_eq!(fits.len(), 2);
    assert_eq!(fits[1], ls);
    assert_eq!(fits[0].method, FitMethod::Mpo);
}
