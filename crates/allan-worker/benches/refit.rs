//! A live re-fit as the GUI asks for it: submit the fit of one computed curve (MPO, LS and
//! WLS) and wait for its event. The curve is the FOG1 channel of the bundled sample unit
//! (octave grid), computed once.

use std::path::PathBuf;
use std::time::Duration;

use allan_core::fit::{Fit, FitMethod, FitOptions};
use allan_core::{AnalysisOptions, TermSet};
use allan_worker::jobs::{fit, open_unit};
use allan_worker::{Event, LoadedUnit, Slot, WorkerError};
use criterion::{Criterion, criterion_group, criterion_main};

/// The bench's messages: the unit opened, the fits of a curve.
#[derive(Debug)]
#[allow(clippy::large_enum_variant, reason = "a benchmark's few messages")]
enum Msg {
    Unit(Result<LoadedUnit, WorkerError>),
    Fits(Result<Vec<Fit>, WorkerError>),
    Part,
}

type Worker = allan_worker::Worker<Msg>;

fn wait_done(w: &Worker) -> Msg {
    loop {
        match w.wait(Duration::from_secs(120)).expect("an event") {
            Event::Done { message, .. } => return message,
            Event::Progress { .. } | Event::Partial { .. } => {}
            e @ Event::Cancelled { .. } => panic!("{e:?}"),
        }
    }
}

fn bench(c: &mut Criterion) {
    let unit = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../sample_data/bins/unit.toml");
    let mut w = Worker::new(0, 1024);
    let open = open_unit(unit, AnalysisOptions::default(), |_| {});
    let _h = w.submit_in_parts(Slot::Load(1), open, |_| Msg::Part, Msg::Unit);
    let Msg::Unit(Ok(u)) = wait_done(&w) else {
        panic!("the sample unit did not open")
    };
    let curve = u.runs[0].channels[4].curve.clone();
    let options = FitOptions {
        terms: TermSet::ALL,
        ..FitOptions::default()
    };
    c.bench_function(
        "re-fit one curve (MPO + LS + WLS) through the worker",
        |b| {
            b.iter(|| {
                let _h = w.submit(
                    Slot::Fit(1, 0, 4),
                    fit(curve.clone(), options, FitMethod::ALL.to_vec()),
                    Msg::Fits,
                );
                match wait_done(&w) {
                    Msg::Fits(Ok(fits)) => fits,
                    m => panic!("{m:?}"),
                }
            });
        },
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
