//! The window's state driven through its accessibility tree (egui_kittest, no display):
//! the method switch, a term unchecked, a bad file, an export. The harness also fails on
//! any glyph the fonts lack.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use allan_core::Term;
use allan_core::fit::FitMethod;
use allan_studio::app::{AppState, Command, Settings, number, sample_unit};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

fn harness() -> Harness<'static, AppState> {
    let mut state = AppState::new(Settings::default());
    state.open(vec![sample_unit().expect("the bundled sample unit")]);
    let mut h = Harness::builder()
        .with_size([1400.0, 1000.0])
        .build_ui_state(
            |ui, app: &mut AppState| {
                app.logic();
                app.ui(ui);
            },
            state,
        );
    settle(&mut h);
    h
}

/// Steps until every job is done and every command applied.
fn settle(h: &mut Harness<'static, AppState>) {
    let start = Instant::now();
    loop {
        h.step();
        if !h.state().busy() && h.state().commands.is_empty() {
            h.step();
            if !h.state().busy() {
                h.step();
                return;
            }
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "jobs did not finish"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The run-mean of `term` of the first channel by `method`, from the state's report.
fn mean(h: &Harness<'static, AppState>, term: Term, method: FitMethod) -> f64 {
    let s = &h.state().sources[0];
    let r = s.report.as_ref().unwrap().as_ref().unwrap();
    r.entries
        .iter()
        .find(|e| e.channel == 0 && e.term == term && e.method == method)
        .unwrap()
        .mean
}

#[test]
fn switching_mpo_to_ls_changes_the_table() {
    let mut h = harness();
    assert_eq!(h.state().sources.len(), 1);
    h.get_by_label("MPO mean ± u");
    assert!(h.query_by_label("LS mean ± u").is_none());
    let mpo_b = mean(&h, Term::B, FitMethod::Mpo);
    h.get_by_label("LS").click();
    settle(&mut h);
    h.get_by_label("LS mean ± u");
    h.get_by_label("MPO mean");
    let ls_b = mean(&h, Term::B, FitMethod::Ls);
    assert!(
        (ls_b - mpo_b).abs() > 1e-6 * mpo_b.abs(),
        "the two methods differ on B ({ls_b} vs {mpo_b})"
    );
    // The first channel's B row now leads with the LS mean (± its uncertainty).
    let shown = format!("{} ±", number(ls_b));
    assert!(
        h.query_by_label_contains(&shown).is_some(),
        "the table shows the LS mean {shown}"
    );
}

#[test]
fn unchecking_a_term_removes_its_coefficient() {
    let mut h = harness();
    assert_eq!(h.query_all_by_label("Q (quantization noise)").count(), 8);
    assert_eq!(
        h.query_all_by_label("N (random walk (white noise))")
            .count(),
        8
    );
    h.get_by_label("Q").click();
    settle(&mut h);
    assert_eq!(h.query_all_by_label("Q (quantization noise)").count(), 0);
    assert_eq!(
        h.query_all_by_label("N (random walk (white noise))")
            .count(),
        8
    );
    let s = &h.state().sources[0];
    let fit = s.fit(0, 0, FitMethod::Mpo).unwrap();
    assert_eq!(fit.coefficients.get(Term::Q), None);
    assert!(fit.coefficients.get(Term::N).is_some());
}

#[test]
fn a_bad_file_shows_an_error_and_the_data_stay() {
    let mut h = harness();
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bench.csv");
    std::fs::write(&bad, "gx;gy\n1;2\n3;x\n").unwrap();
    h.state_mut().commands.push(Command::Open(vec![bad]));
    settle(&mut h);
    h.get_by_label_contains("line 3, column 2 ('gy'): 'x' is not a number");
    assert_eq!(h.state().sources.len(), 1, "the sample unit is still open");
    assert_eq!(
        h.query_all_by_label("B (bias instability (flicker))")
            .count(),
        8
    );
    h.get_by_label("dismiss").click();
    h.step();
    h.step();
    assert!(h.query_by_label_contains("is not a number").is_none());
}

#[test]
fn export_writes_the_table() {
    let mut h = harness();
    let dir = tempfile::tempdir().unwrap();
    let csv: PathBuf = dir.path().join("report.csv");
    let md: PathBuf = dir.path().join("report.md");
    h.state_mut().commands.push(Command::ExportTable {
        path: csv.clone(),
        markdown: false,
    });
    h.state_mut().commands.push(Command::ExportTable {
        path: md.clone(),
        markdown: true,
    });
    settle(&mut h);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "unit,channel,kind,run,method,term,value,uncertainty,report_unit,limit,verdict"
    );
    // 8 channels x 3 terms x 2 methods x (2 runs, mean, spread).
    assert_eq!(lines.count(), 8 * 3 * 2 * 4);
    let q = mean(&h, Term::Q, FitMethod::Mpo);
    assert!(
        text.contains(&format!("{q:.4e}")),
        "the MPO mean of Q {q:.4e} is in the CSV"
    );
    let m = std::fs::read_to_string(&md).unwrap();
    assert!(m.contains("| characteristic | unit |"), "{m}");
    h.get_by_label_contains("wrote");
    // Never over an input file.
    let input = h.state().sources[0].unit.spec.runs[0].clone();
    let before = std::fs::metadata(&input).unwrap().len();
    h.state_mut().commands.push(Command::ExportTable {
        path: input.clone(),
        markdown: false,
    });
    settle(&mut h);
    h.get_by_label_contains("refusing to overwrite an input file");
    assert_eq!(std::fs::metadata(&input).unwrap().len(), before);
}

#[test]
fn every_view_draws_and_a_session_reopens() {
    let mut h = harness();
    // The other views and the sigma plot lay out (the harness fails on a missing glyph).
    let titles = |h: &Harness<'static, AppState>| h.query_all_by_label("FOG4").count();
    let before = titles(&h);
    h.get_by_label("Compare").click();
    h.run_steps(3);
    assert_eq!(titles(&h), before + 1, "the grid has a plot titled FOG4");
    h.get_by_label("Raw").click();
    h.run_steps(3);
    h.get_by_label_contains("1350000 samples every 0.004 s");
    h.get_by_label("Curves").click();
    h.get_by_label("plot σ instead of σ²").click();
    h.run_steps(3);
    assert!(h.state().settings.sigma);
    // Save the session, then open it: the same unit again, as a second source.
    let dir = tempfile::tempdir().unwrap();
    let session = dir.path().join("session.json");
    h.state_mut()
        .commands
        .push(Command::SaveSession(session.clone()));
    h.step();
    h.state_mut().commands.push(Command::Open(vec![session]));
    settle(&mut h);
    assert_eq!(h.state().sources.len(), 2);
    assert_eq!(
        h.state().sources[1].unit.spec.name,
        h.state().sources[0].unit.spec.name
    );
}
