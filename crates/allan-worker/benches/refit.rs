//! A live re-fit as the GUI asks for it: submit the fit of one computed curve (MPO, LS and
//! WLS) and wait for its event. The curve is the FOG1 channel of the bundled sample unit
//! (octave grid), computed once.

use std::path::PathBuf;
use std::time::Duration;

use allan_core::fit::{FitMethod, FitOptions};
use allan_core::{AnalysisOptions, TermSet};
use allan_worker::jobs::{fit, open_unit};
use allan_worker::{Event, Output, Slot, Worker};
use criterion::{Criterion, criterion_group, criterion_main};

fn wait_done(w: &Worker) -> Output {
    loop {
        match w.wait(Duration::from_secs(120)).expect("an event") {
            Event::Done { output, .. } => return output,
            Event::Progress { .. } => {}
            e => panic!("{e:?}"),
        }
    }
}

fn bench(c: &mut Criterion) {
    let unit = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../sample_data/bins/unit.toml");
    let mut w = Worker::new(0, 1024);
    let _h = w.submit(Slot::Load(1), open_unit(unit, AnalysisOptions::default()));
    let Output::Unit(u) = wait_done(&w) else {
        panic!("not a unit")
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
                );
                wait_done(&w)
            });
        },
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
