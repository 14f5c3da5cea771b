//! The window driven through its accessibility tree (egui_kittest, no display): typed
//! numbers, the method switch, terms switched off, "not resolved", the B tangent, stable
//! colours, the bootstrap setting, a bad file, exports, every view and a session. The
//! harness also fails on any glyph the fonts lack.

mod common;

use std::path::PathBuf;

use allan_core::Term;
use allan_core::fit::FitMethod;
use allan_core::report::Verdict;
use allan_studio::app::{Command, CurveId, Model, Settings, Studio, sample_unit};
use common::{command, harness_with, settle};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

fn harness() -> Harness<'static, Studio> {
    let mut model = Model::new(Settings::default());
    model.apply(Command::Open(vec![
        sample_unit().expect("the bundled sample unit"),
    ]));
    harness_with(model)
}

/// The report entry of channel 0 for `term` and `method`.
fn entry(
    h: &Harness<'static, Studio>,
    channel: usize,
    term: Term,
    method: FitMethod,
) -> allan_core::report::Entry {
    let r = h.state().model.sources[0].report_ok().expect("a report");
    r.entries
        .iter()
        .find(|e| e.channel == channel && e.term == term && e.method == method)
        .expect("an entry")
        .clone()
}

/// Replaces the text of the number field labelled `label` and presses Enter.
fn type_into(h: &mut Harness<'static, Studio>, label: &str, text: &str) {
    h.get_by_role_and_label(Role::TextInput, label).focus();
    h.step();
    for _ in 0..12 {
        h.key_press(egui::Key::Backspace);
    }
    h.get_by_role_and_label(Role::TextInput, label)
        .type_text(text);
    h.step();
}

#[test]
fn typing_20_into_the_bound_gives_20_percent() {
    let mut h = harness();
    type_into(&mut h, "eq. (1) bound", "2");
    // Nothing is committed while typing.
    assert_eq!(h.state().model.settings.fit.max_error, 0.1);
    h.get_by_role_and_label(Role::TextInput, "eq. (1) bound")
        .type_text("0");
    h.key_press(egui::Key::Enter);
    settle(&mut h);
    assert_eq!(h.state().model.settings.fit.max_error, 0.2);
    assert_eq!(
        h.get_by_role_and_label(Role::TextInput, "eq. (1) bound")
            .value()
            .as_deref(),
        Some("20")
    );
    // The fits now use exactly the points within 20 % (counted here from the curve).
    let s = &h.state().model.sources[0];
    let fit = s.fit(0, 4, FitMethod::Mpo).unwrap();
    let within: Vec<bool> = s
        .curve(0, 4)
        .points
        .iter()
        .map(|p| p.rel_error <= 0.2)
        .collect();
    assert_eq!(fit.used, within);
    assert!(
        within.iter().filter(|u| **u).count()
            > s.curve(0, 4)
                .points
                .iter()
                .filter(|p| p.rel_error <= 0.1)
                .count()
    );
    // A value out of range or not a number is refused with a hint; the bound stays.
    type_into(&mut h, "eq. (1) bound", "5000");
    h.key_press(egui::Key::Enter);
    settle(&mut h);
    h.get_by_label_contains("must be 0.1 .. 1000 %");
    assert_eq!(h.state().model.settings.fit.max_error, 0.2);
    type_into(&mut h, "eq. (1) bound", "abc");
    h.key_press(egui::Key::Enter);
    settle(&mut h);
    h.get_by_label("'abc' is not a number");
    assert_eq!(h.state().model.settings.fit.max_error, 0.2);
}

#[test]
fn switching_mpo_to_ls_changes_the_table() {
    let mut h = harness();
    h.get_by_label("MPO mean ± u");
    assert!(h.query_by_label("LS mean ± u").is_none());
    let mpo_q = entry(&h, 0, Term::Q, FitMethod::Mpo).mean;
    h.get_by_label("LS").click();
    settle(&mut h);
    h.get_by_label("LS mean ± u");
    h.get_by_label("MPO mean");
    let ls = entry(&h, 0, Term::Q, FitMethod::Ls);
    assert!(
        (ls.mean - mpo_q).abs() > 1e-6 * mpo_q.abs(),
        "the two methods differ on Q"
    );
    // MA1's Q row (on screen: the table draws only the rows in view) leads with the LS
    // mean, rounded to its uncertainty, in the row's scale.
    let u = ls.uncertainty.unwrap();
    // The row's scale is that of the measured values.
    let measured = ls.mean.max(ls.per_run[0]).max(ls.per_run[1]);
    let shown = allan_studio::export::RowScale::new(measured, ls.mean, Some(u));
    h.get_by_label(&format!("{} ± {}", shown.format(ls.mean), shown.format(u)));
    // Every curve has fits by every method: the residual plot can show WLS at once.
    assert!(
        h.state().model.sources[0]
            .fit(0, 0, FitMethod::Wls)
            .is_some()
    );
}

#[test]
fn a_switched_off_term_keeps_its_row() {
    let mut h = harness();
    let rows = |h: &Harness<'static, Studio>| {
        h.query_all_by_label("N (random walk (white noise))")
            .count()
    };
    assert_eq!(rows(&h), 8);
    h.get_by_label("N").click();
    settle(&mut h);
    // The gyros have an N limit: their rows stay, marked, with no verdict.
    assert_eq!(rows(&h), 4);
    assert_eq!(h.query_all_by_label("term off: not fitted").count(), 4);
    assert_eq!(h.query_all_by_label("not checked").count(), 4);
    let fit = h.state().model.sources[0]
        .fit(0, 4, FitMethod::Mpo)
        .unwrap();
    assert_eq!(fit.coefficients.get(Term::N), None);
}

#[test]
fn a_zero_coefficient_reads_not_resolved() {
    let h = harness();
    // MA1's R: every run's MPO fit sets it to zero (the engine's own fits say so).
    let e = entry(&h, 0, Term::R, FitMethod::Mpo);
    let s = &h.state().model.sources[0];
    let zero = |run| {
        s.fit(run, 0, FitMethod::Mpo)
            .unwrap()
            .coefficients
            .get(Term::R)
            == Some(0.0)
    };
    assert!(
        zero(0) && zero(1),
        "the fixture: MA1's R is fitted to zero in both runs"
    );
    assert_eq!(e.resolved, vec![false, false]);
    assert_ne!(e.verdict(), Verdict::Pass);
    // Its row: "not resolved" for the mean and both runs, no "0".
    let row = h.get_all_by_label("R (rate ramp)").next().unwrap().rect();
    let in_row = h
        .query_all_by_label("not resolved")
        .filter(|n| (n.rect().center().y - row.center().y).abs() < 3.0)
        .count();
    assert!(in_row >= 3, "{in_row} 'not resolved' cells in MA1's R row");
    // Nothing unresolved ever passes.
    let r = h.state().model.sources[0].report_ok().unwrap();
    assert!(
        r.entries
            .iter()
            .all(|e| e.all_resolved() || e.verdict() != Verdict::Pass)
    );
}

#[test]
fn the_b_tangent_ignores_points_beyond_the_bound() {
    let mut h = harness();
    // FOG1 run1 chosen: its legend reads the B tangent off.
    command(
        &mut h,
        Command::Select(CurveId {
            source: 1,
            channel: 4,
            run: 0,
        }),
    );
    command(
        &mut h,
        Command::SetVisible(vec![(
            CurveId {
                source: 1,
                channel: 4,
                run: 0,
            },
            true,
        )]),
    );
    let s = &h.state().model.sources[0];
    let pts = &s.curve(0, 4).points;
    // Naively: the lowest sigma^2 among points within the 10 % bound, as B in deg/h.
    let floor = pts
        .iter()
        .filter(|p| p.rel_error <= 0.1)
        .map(|p| p.avar)
        .fold(f64::INFINITY, f64::min);
    let b = (floor / Term::B.weight()).sqrt() * 3600.0;
    let all = pts.iter().map(|p| p.avar).fold(f64::INFINITY, f64::min);
    assert!(
        all < floor,
        "the fixture has a lower point beyond the bound"
    );
    h.get_by_label_contains(&format!("tangent ≤ {} deg/h", allan_studio::app::number(b)));
}

#[test]
fn colours_stay_when_others_are_shown() {
    let mut h = harness();
    let first = CurveId {
        source: 1,
        channel: 0,
        run: 0,
    };
    let colour = |h: &Harness<'static, Studio>| {
        let c = allan_studio::app::curves_shown(&h.state().model);
        (c.iter().find(|c| c.0 == first).map(|c| c.1), c)
    };
    let (before, shown) = colour(&h);
    assert_eq!(shown.len(), 2);
    h.get_by_label("show all").click();
    settle(&mut h);
    let (after, shown) = colour(&h);
    assert_eq!(shown.len(), 16);
    assert_eq!(before, after);
    let distinct: std::collections::HashSet<_> = shown.iter().map(|c| c.1.to_array()).collect();
    assert_eq!(distinct.len(), 16, "16 curves, 16 colours");
    // Hiding the first keeps the others' colours.
    command(&mut h, Command::SetVisible(vec![(first, false)]));
    let (_, fewer) = colour(&h);
    for (id, c) in &fewer {
        assert_eq!(shown.iter().find(|s| s.0 == *id).unwrap().1, *c);
    }
}

#[test]
fn the_bootstrap_setting_reruns_the_table() {
    let mut h = harness();
    assert!(entry(&h, 4, Term::N, FitMethod::Mpo).uncertainty.is_some());
    // The shortcut of the settings window (the UICommand table's), then its field.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Comma);
    h.run_steps(3);
    type_into(&mut h, "bootstrap refits", "0");
    h.key_press(egui::Key::Enter);
    settle(&mut h);
    assert_eq!(h.state().model.settings.bootstrap, 0);
    assert_eq!(entry(&h, 4, Term::N, FitMethod::Mpo).uncertainty, None);
    assert!(
        h.query_by_label_contains(" ± ").is_none(),
        "no uncertainty shown"
    );
}

#[test]
fn a_bad_file_shows_an_error_and_the_data_stay() {
    let mut h = harness();
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bench.csv");
    std::fs::write(&bad, "gx;gy\n1;2\n3;x\n").unwrap();
    command(&mut h, Command::Open(vec![bad]));
    h.get_by_label_contains("line 3, column 2 ('gy'): 'x' is not a number");
    assert_eq!(
        h.state().model.sources.len(),
        1,
        "the sample unit is still open"
    );
    assert_eq!(
        h.query_all_by_label("B (bias instability (flicker))")
            .count(),
        8
    );
    h.get_by_label("dismiss").click();
    h.run_steps(2);
    assert!(h.query_by_label_contains("is not a number").is_none());
}

#[test]
fn export_writes_the_table() {
    let mut h = harness();
    let dir = tempfile::tempdir().unwrap();
    let csv: PathBuf = dir.path().join("report.csv");
    let md: PathBuf = dir.path().join("report.md");
    command(
        &mut h,
        Command::ExportTable {
            path: csv.clone(),
            markdown: false,
        },
    );
    command(
        &mut h,
        Command::ExportTable {
            path: md.clone(),
            markdown: true,
        },
    );
    // The CSV read back by the csv crate: header, then 8 channels x 5 terms x 2 methods x
    // (2 runs, mean, spread) rows.
    // The settings head the file as comment lines.
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("# Allan Studio "), "{text}");
    assert!(text.contains("# estimator oavar, tau grid octave, intervals at 68.27 %\n"));
    assert!(text.contains("# fits MPO and LS, terms QNBKR, eq. (1) bound 0.1, all taus\n"));
    assert!(text.contains("# bootstrap 40 refits per fit\n"));
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(&csv)
        .unwrap();
    assert_eq!(
        reader.headers().unwrap().iter().collect::<Vec<_>>(),
        [
            "unit",
            "channel",
            "kind",
            "run",
            "method",
            "term",
            "value",
            "uncertainty",
            "report_unit",
            "limit",
            "verdict"
        ]
    );
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 8 * 5 * 2 * 4);
    let q = entry(&h, 0, Term::Q, FitMethod::Mpo);
    let mean_row = rows
        .iter()
        .find(|r| &r[1] == "MA1" && &r[3] == "mean" && &r[4] == "mpo" && &r[5] == "Q")
        .unwrap();
    assert_eq!(
        mean_row[6].parse::<f64>().unwrap(),
        format!("{:.4e}", q.mean).parse::<f64>().unwrap()
    );
    assert_eq!(&mean_row[10], "FAIL");
    let r_rows = rows
        .iter()
        .filter(|r| &r[1] == "MA1" && &r[5] == "R" && &r[4] == "mpo");
    assert!(r_rows.filter(|r| &r[10] == "not resolved").count() >= 3);
    let m = std::fs::read_to_string(&md).unwrap();
    assert!(m.contains("| characteristic | unit |"), "{m}");
    h.get_by_label_contains("wrote");
    // Never over an input file.
    let input = h.state().model.sources[0].unit.spec.runs[0].clone();
    let before = std::fs::metadata(&input).unwrap().len();
    command(
        &mut h,
        Command::ExportTable {
            path: input.clone(),
            markdown: false,
        },
    );
    h.get_by_label_contains("refusing to overwrite an input file");
    assert_eq!(std::fs::metadata(&input).unwrap().len(), before);
}

#[test]
fn every_view_draws_and_a_session_reopens() {
    let mut h = harness();
    let titles = |h: &Harness<'static, Studio>| h.query_all_by_label("FOG4").count();
    let before = titles(&h);
    h.get_by_label("Compare").click();
    h.run_steps(3);
    assert_eq!(titles(&h), before + 1, "the grid has a plot titled FOG4");
    h.get_by_label("Raw").click();
    h.run_steps(3);
    h.get_by_label_contains("1350000 samples every 0.004 s");
    h.get_by_label("Curves").click();
    h.get_by_label("σ").click();
    h.run_steps(3);
    assert_eq!(
        h.state().model.settings.plot.quantity,
        allan_studio::app::settings::Quantity::Deviation
    );
    let dir = tempfile::tempdir().unwrap();
    let session = dir.path().join("session.json");
    command(&mut h, Command::SaveSession(session.clone()));
    command(&mut h, Command::Open(vec![session]));
    // The same unit again: re-analysed in its place, not opened twice.
    assert_eq!(h.state().model.sources.len(), 1);
    assert!(h.state().model.sources[0].report_ok().is_some());
}

#[test]
fn analysis_settings_reanalyse_in_place() {
    let mut h = harness();
    let octave = h.state().model.sources[0].curve(0, 0).points.len();
    let mut a = h.state().model.settings.analysis;
    a.grid = allan_studio::app::settings::GridDensity::PerDecade(10);
    a.estimator = allan_core::Estimator::Modified;
    command(&mut h, Command::SetAnalysis(a));
    let s = &h.state().model.sources[0];
    assert_eq!(
        h.state().model.sources.len(),
        1,
        "re-analysed, not opened twice"
    );
    assert_eq!(s.id, 1);
    assert_eq!(s.curve(0, 0).estimator, allan_core::Estimator::Modified);
    assert!(s.curve(0, 0).points.len() > 2 * octave);
    assert!(s.report_ok().is_some());
}

#[test]
fn curve_data_export_holds_every_shown_point() {
    let mut h = harness();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("curves.csv");
    command(&mut h, Command::ExportCurves(path.clone()));
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(&path)
        .unwrap();
    let head: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let col = |name: &str| head.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    // MA1's two runs are shown: every point of both, in order, read back exactly.
    let s = &h.state().model.sources[0];
    let (a, b) = (s.curve(0, 0), s.curve(1, 0));
    assert_eq!(rows.len(), a.points.len() + b.points.len());
    let fit = s.fit(0, 0, FitMethod::Ls).unwrap();
    for (i, (row, p)) in rows.iter().zip(&a.points).enumerate() {
        assert_eq!(&row[col("channel")], "MA1");
        assert_eq!(row[col("tau_s")].parse::<f64>().unwrap(), p.tau_s);
        assert_eq!(row[col("sigma2")].parse::<f64>().unwrap(), p.avar);
        assert_eq!(row[col("rel_error")].parse::<f64>().unwrap(), p.rel_error);
        assert_eq!(row[col("used")].parse::<bool>().unwrap(), fit.used[i]);
        let r = &row[col("residual_ls")];
        assert_eq!(r.parse::<f64>().ok(), fit.residuals[i]);
    }
}
