//! The window driven through its accessibility tree (egui_kittest, no display): typed
//! numbers, the method switch, the B tangent, stable colours, a bad file, every view, a
//! session, re-analysis (the results table and exports are in `results.rs`). The harness
//! also fails on any glyph the fonts lack.

use crate::common::{command, entry, harness, settle, type_into};
use allan_core::Term;
use allan_core::fit::FitMethod;
use allan_studio::app::{Command, CurveId, Studio};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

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
        .analysed(0, 4)
        .unwrap()
        .points
        .iter()
        .map(|p| p.rel_error <= 0.2)
        .collect();
    assert_eq!(fit.used, within);
    assert!(
        within.iter().filter(|u| **u).count()
            > s.analysed(0, 4)
                .unwrap()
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
    h.get_by_label("MPO mean ± 68 %");
    assert!(h.query_by_label("LS mean ± 68 %").is_none());
    let mpo_q = entry(&h, 0, Term::Q, FitMethod::Mpo).mean;
    h.get_by_label("LS").click();
    settle(&mut h);
    h.get_by_label("LS mean ± 68 %");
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
    let shown = allan_report::RowScale::new(measured, ls.mean, Some(u));
    // A fit that misses its points is marked "!" (LS on MA1's quantization-dominated curve).
    let mark = if ls.misses_points() { " !" } else { "" };
    h.get_by_label(&format!(
        "{} ± {}{mark}",
        shown.format(ls.mean),
        shown.format(u)
    ));
    // Every curve has fits by every method: the residual plot can show WLS at once.
    assert!(
        h.state().model.sources[0]
            .fit(0, 0, FitMethod::Wls)
            .is_some()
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
    let pts = &s.analysed(0, 4).unwrap().points;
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
        allan_report::figure::Plotted::Deviation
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
    let octave = h.state().model.sources[0]
        .analysed(0, 0)
        .unwrap()
        .points
        .len();
    let mut a = h.state().model.settings.analysis;
    a.grid = allan_studio::app::model::settings::GridDensity::PerDecade(10);
    a.estimator = allan_core::Estimator::Modified;
    command(&mut h, Command::SetAnalysis(a));
    let s = &h.state().model.sources[0];
    assert_eq!(
        h.state().model.sources.len(),
        1,
        "re-analysed, not opened twice"
    );
    assert_eq!(s.id, 1);
    assert_eq!(
        s.analysed(0, 0).unwrap().estimator,
        allan_core::Estimator::Modified
    );
    assert!(s.analysed(0, 0).unwrap().points.len() > 2 * octave);
    assert!(s.report_ok().is_some());
}
