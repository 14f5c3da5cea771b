//! The results table and the exports through the window (egui_kittest, no display):
//! switched-off terms keep their rows, "not resolved", the bootstrap setting, the table and
//! the curve data, the figures and the HTML report written to files.

use std::path::PathBuf;

use crate::common::{command, entry, harness, settle, type_into};
use allan_core::Term;
use allan_core::fit::FitMethod;
use allan_core::report::Verdict;
use allan_studio::app::{Command, Studio};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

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
    assert!(text.contains(
        "# fits MPO and LS, terms QNBKR, eq. (1) bound <= 10 %, all taus, band-limited points left out\n"
    ));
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
            "verdict",
            "uncertainty_part",
            "fit_misfit"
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
    let (a, b) = (s.analysed(0, 0).unwrap(), s.analysed(1, 0).unwrap());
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

#[test]
fn figure_and_report_exports_draw_what_the_window_shows() {
    let mut h = harness();
    let dir = tempfile::tempdir().unwrap();
    // The curves view as SVG: the window's y axis title and its two MA1 runs, one fitted
    // line each.
    let svg = dir.path().join("curves.svg");
    command(&mut h, Command::ExportPlot(svg.clone()));
    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::trim))
        .collect();
    assert!(texts.contains(&"σ² ((m/s^2)²)"), "{texts:?}");
    assert!(texts.contains(&"τ (s)"), "{texts:?}");
    let fitted = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("opacity") == Some("1"))
        .filter(|n| ["#1F77B4", "#AEC7E8"].contains(&n.attribute("stroke").unwrap_or("")))
        .count();
    assert_eq!(fitted, 2);
    // The compare grid as PNG at the size of the figure settings.
    command(
        &mut h,
        Command::SetView(allan_studio::app::model::settings::View::Compare),
    );
    let mut figure = h.state().model.settings.figure;
    figure.width_mm = 254.0;
    figure.height_mm = 127.0;
    figure.dpi = 100.0;
    command(&mut h, Command::SetFigure(figure));
    let png = dir.path().join("grid.png");
    command(&mut h, Command::ExportPlot(png.clone()));
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (1000, 500));
    // The report of the unit.
    let html = dir.path().join("report.html");
    command(&mut h, Command::ExportReport(html.clone()));
    let text = std::fs::read_to_string(&html).unwrap();
    assert_eq!(text.matches("<svg").count(), 8);
    assert!(!text.contains("http"));
    h.get_by_label_contains("wrote");
}

#[test]
fn figure_size_is_typed_in_the_settings() {
    let mut h = harness();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Comma);
    settle(&mut h);
    type_into(&mut h, "width", "254");
    h.key_press(egui::Key::Enter);
    settle(&mut h);
    type_into(&mut h, "PNG resolution", "100");
    h.key_press(egui::Key::Enter);
    settle(&mut h);
    let f = h.state().model.settings.figure;
    assert_eq!((f.width_mm, f.dpi), (254.0, 100.0));
    // 254 mm at 100 per inch, 110 mm likewise, as the window says.
    h.get_by_label_contains("= 1000 × 433 px");
}
