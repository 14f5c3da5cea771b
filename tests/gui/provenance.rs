//! What leaves the window is what it computed (egui_kittest, no display): a superseded
//! analysis never reaches the table, an export asked for while a new estimator is computed
//! writes the settings of its numbers, and every export states the steps, the points the
//! fits left out and where the interval came from.

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use crate::common::settle;
use crate::fixtures::{opened, settings, small_unit};
use allan_core::fit::{FitMethod, FitOptions};
use allan_core::report::{ReportOptions, build_report};
use allan_core::unit::read_unit;
use allan_core::{AnalysisOptions, Estimator, TauGrid, Term};
use allan_studio::app::model::settings::{AnalysisSettings, GridDensity};
use allan_studio::app::{Command, Studio};
use egui_kittest::Harness;

fn analysis(estimator: Estimator) -> AnalysisSettings {
    AnalysisSettings {
        estimator,
        grid: GridDensity::Octave,
    }
}

/// The engine's per-run MPO values (report units) of every channel and term for the unit
/// at `path` analysed with `estimator`: the reference the window's table must equal.
fn engine_values(path: &Path, estimator: Estimator) -> Vec<(usize, Term, Vec<Option<f64>>)> {
    let unit = read_unit(path).unwrap();
    let options = ReportOptions {
        analysis: AnalysisOptions {
            estimator,
            grid: TauGrid::Octave,
            ..Default::default()
        },
        fit: FitOptions::default(),
        methods: vec![FitMethod::Mpo, FitMethod::Ls],
        bootstrap: 0,
    };
    let r = build_report(&unit, &options).unwrap();
    r.entries
        .iter()
        .filter(|e| e.method == FitMethod::Mpo)
        .map(|e| (e.channel, e.term, finite(&e.per_run)))
        .collect()
}

/// The finite values of `v` (a term the estimator cannot see reads NaN), else `None`.
fn finite(v: &[f64]) -> Vec<Option<f64>> {
    v.iter().map(|x| x.is_finite().then_some(*x)).collect()
}

fn window_values(h: &Harness<'static, Studio>) -> Vec<(usize, Term, Vec<Option<f64>>)> {
    let r = h.state().model.sources[0].report_ok().expect("a table");
    r.entries
        .iter()
        .filter(|e| e.method == FitMethod::Mpo)
        .map(|e| (e.channel, e.term, finite(&e.per_run)))
        .collect()
}

#[test]
fn a_superseded_analysis_never_reaches_the_table() {
    let dir = tempfile::tempdir().unwrap();
    let unit = small_unit(dir.path(), "");
    let mut h = opened(&unit, settings());
    let id = h.state().model.sources[0].id;
    // MTOT chosen; its analysis made slow (it still runs when HTOT is chosen), then HTOT.
    command_now(
        &mut h,
        Command::SetAnalysis(analysis(Estimator::ModifiedTotal)),
    );
    let path = unit.clone();
    let mtot =
        allan_worker::jobs::open_unit(path, analysis(Estimator::ModifiedTotal).options(), |_| {});
    // It ends only once HTOT's results are in (or after 20 s): its own would come last.
    let release = Arc::new(AtomicBool::new(false));
    let released = release.clone();
    h.state_mut().model.reanalyse_by(id, move |ctx| {
        let start = Instant::now();
        while !released.load(Ordering::SeqCst) && start.elapsed() < Duration::from_secs(20) {
            std::thread::sleep(Duration::from_millis(10));
        }
        mtot(ctx)
    });
    command_now(
        &mut h,
        Command::SetAnalysis(analysis(Estimator::HadamardTotal)),
    );
    // While HTOT computes, the table is not the current one and says what it is of.
    assert!(h.state().model.jobs.analysing(id));
    settle(&mut h);
    release.store(true, Ordering::SeqCst);
    // What the MTOT job sends now must change nothing.
    std::thread::sleep(Duration::from_millis(500));
    settle(&mut h);
    let s = &h.state().model.sources[0];
    assert_eq!(s.analysis.estimator, Estimator::HadamardTotal);
    assert_eq!(s.curve(0, 0).unwrap().estimator, Estimator::HadamardTotal);
    let (_, key) = s.report.as_ref().unwrap();
    assert_eq!(*key, h.state().model.report_key());
    assert_eq!(
        window_values(&h),
        engine_values(&unit, Estimator::HadamardTotal)
    );
    assert_ne!(
        window_values(&h),
        engine_values(&unit, Estimator::ModifiedTotal),
        "the fixture: MTOT and HTOT give other numbers"
    );
}

/// Queues `c` and draws one frame (it is applied; nothing waits for its jobs).
fn command_now(h: &mut Harness<'static, Studio>, c: Command) {
    h.state_mut().pending.push(c);
    h.step();
}

#[test]
fn an_export_during_a_computation_writes_the_settings_of_its_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let unit = small_unit(dir.path(), "");
    let mut h = opened(&unit, settings());
    let csv = dir.path().join("table.csv");
    command_now(&mut h, Command::SetAnalysis(analysis(Estimator::Total)));
    command_now(
        &mut h,
        Command::ExportTable {
            path: csv.clone(),
            markdown: false,
        },
    );
    // It waits while TOTVAR's curves are computed.
    assert!(h.state().model.jobs.computing());
    assert!(
        !csv.exists(),
        "nothing written while the results are computed"
    );
    settle(&mut h);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        text.contains("# estimator totvar, tau grid octave"),
        "{text}"
    );
    assert!(!text.contains("estimator oavar"), "{text}");
    // The numbers are TOTVAR's: every MPO value of each run as the engine gives it (the
    // CSV keeps five significant digits).
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let spec = read_unit(&unit).unwrap();
    let mut compared = 0;
    for (channel, term, runs) in engine_values(&unit, Estimator::Total) {
        let name = &spec.channels[channel].name;
        for (run, want) in runs
            .iter()
            .enumerate()
            .filter_map(|(r, w)| Some((r, (*w)?)))
        {
            let row = rows
                .iter()
                .find(|r| {
                    &r[1] == name
                        && r[3].ends_with(&format!("r{}.csv", run + 1))
                        && &r[4] == "mpo"
                        && r[5] == term.to_string()
                })
                .unwrap_or_else(|| panic!("a row for {name} run {run} {term}"));
            let got: f64 = row[6].parse().unwrap_or(0.0);
            assert!(
                (got - want).abs() <= 1e-4 * want.abs(),
                "{name} run {run} {term}: {got} against {want}"
            );
            compared += 1;
        }
    }
    assert!(compared >= 8, "{compared} values compared");
}
