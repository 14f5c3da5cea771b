//! The spectrum view and its CSV, and the recording planner, in the window (egui_kittest, no
//! display) on the bundled sample unit: the exported PSD is Welch's of the run's own
//! samples read again, the white level is the fit's N, and the planner shows the core's plan.

use crate::common::{command, harness};
use allan_core::plan::{PlanOptions, required_samples};
use allan_core::report::load_run;
use allan_core::spectrum::{segment_for, welch};
use allan_core::{SampleKind, Term};
use allan_studio::app::model::settings::View;
use allan_studio::app::{Command, CurveId};
use egui_kittest::kittest::Queryable;

const FOG1: usize = 4;

/// The sample unit with FOG1's first run chosen.
fn on_fog1() -> egui_kittest::Harness<'static, allan_studio::app::Studio> {
    let mut h = harness();
    let source = h.state().model.sources[0].id;
    let id = CurveId {
        source,
        channel: FOG1,
        run: 0,
    };
    command(&mut h, Command::Select(id));
    h
}

#[test]
fn spectrum_csv_is_the_runs_own_psd() {
    let mut h = on_fog1();
    command(&mut h, Command::SetView(View::Spectrum));
    h.run_steps(2);
    h.get_by_label_contains("White level over");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fog1.csv");
    command(&mut h, Command::ExportSpectrum(path.clone()));
    let text = std::fs::read_to_string(&path).unwrap();
    let notes: Vec<&str> = text.lines().filter(|l| l.starts_with('#')).collect();
    // What produced it first (the provenance of every export), then the view's own notes.
    assert!(notes[0].starts_with("# Allan Studio "), "{}", notes[0]);
    assert!(
        notes.iter().any(|n| n.starts_with("# estimator oavar")),
        "{notes:?}"
    );
    assert!(notes.iter().any(|n| n.contains("FOG1")), "{notes:?}");
    // The reference: the run read again, as rate in deg/s, its Welch PSD shown in deg/h.
    let s = &h.state().model.sources[0];
    let spec = &s.unit.spec;
    assert_eq!(spec.input, SampleKind::Increments);
    let run = load_run(spec, 0, None).unwrap();
    let (columns, dt) = (run.columns, run.dt_s);
    let scale = spec.channels[FOG1].scale;
    let rate: Vec<f64> = columns[FOG1].iter().map(|v| v * scale / dt).collect();
    let want = welch(&rate, dt, segment_for(rate.len())).unwrap();
    let k2 = 3600.0f64 * 3600.0; // deg/s -> deg/h, the default gyro unit of the plots
    let body: String = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .collect::<Vec<_>>()
        .join("\n");
    let mut r = csv::Reader::from_reader(body.as_bytes());
    assert_eq!(&r.headers().unwrap()[1], "psd_one_sided_(deg/h)^2/Hz");
    let mut rows = 0;
    for (rec, (f, p)) in r.records().zip(want.freq_hz.iter().zip(&want.psd)) {
        let rec = rec.unwrap();
        let got: Vec<f64> = rec.iter().map(|x| x.parse().unwrap()).collect();
        assert!((got[0] - f).abs() < 1e-9 * f.max(1.0));
        // The window's copy of the samples is f32: agreement to its precision.
        assert!(
            (got[1] / (p * k2) - 1.0).abs() < 1e-4,
            "{f} Hz: {} vs {}",
            got[1],
            p * k2
        );
        rows += 1;
    }
    assert_eq!(rows, want.psd.len());
    // The level's N against the fit's N (the fit sees the same white noise).
    let fit_n = s
        .fit(0, FOG1, h.state().model.settings.fit.method)
        .unwrap()
        .coefficients
        .get(Term::N)
        .unwrap()
        * 3600.0;
    let line = notes.iter().find(|l| l.contains("N = √(S/2) = ")).unwrap();
    let n: f64 = line
        .split("N = √(S/2) = ")
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (n / fit_n - 1.0).abs() < 0.05,
        "spectrum N {n} vs fit {fit_n}"
    );
}

#[test]
fn planner_shows_the_plan_of_the_selected_run() {
    let mut h = on_fog1();
    h.get_by_role_and_label(egui::accesskit::Role::Button, "Fit")
        .click();
    h.run_steps(2);
    h.get_by_label("Recording planner…").click();
    h.run_steps(3);
    let m = &h.state().model;
    let s = &m.sources[0];
    let curve = s.curve(0, FOG1).unwrap();
    let fit = s.fit(0, FOG1, m.settings.fit.method).unwrap();
    // The default targets are B 10 % and K 20 %; this run's fit resolves no K.
    assert!(fit.coefficients.get(Term::K).is_none_or(|k| k == 0.0));
    h.get_by_label_contains("K not resolved by this fit");
    let opts = PlanOptions {
        dt_s: curve.dt_s,
        estimator: curve.estimator,
        max_error: m.settings.fit.max_error,
        method: m.settings.fit.method,
    };
    let n = required_samples(&fit.coefficients, &[(Term::B, 0.1)], &opts).unwrap();
    h.get_by_label_contains(&format!("Record at least {n} samples"));
}

/// A unit re-analysed (another tau grid) gets the spectra of its new curves: every channel
/// of every run has one once the jobs are done, none is still asked for, and each is the
/// very Welch PSD the first analysis gave (the samples did not change).
#[test]
fn a_reanalysed_unit_has_every_spectrum() {
    use allan_studio::app::model::settings::{AnalysisSettings, GridDensity};
    let mut h = harness();
    let octave_points = h.state().model.sources[0].curve(0, 0).unwrap().points.len();
    let first: Vec<allan_core::spectrum::Psd> = h.state().model.sources[0]
        .unit
        .channels()
        .map(|(c, _)| c.spectrum().unwrap().clone().unwrap())
        .collect();
    let analysis = AnalysisSettings {
        grid: GridDensity::Decade,
        ..AnalysisSettings::default()
    };
    command(&mut h, Command::SetAnalysis(analysis));
    let s = &h.state().model.sources[0];
    // The decade grid: fewer points than the octave one.
    assert!(s.curve(0, 0).unwrap().points.len() < octave_points);
    let again: Vec<allan_core::spectrum::Psd> = s
        .unit
        .channels()
        .map(|(c, _)| {
            c.spectrum()
                .expect("a spectrum after re-analysis")
                .clone()
                .unwrap()
        })
        .collect();
    assert_eq!(again.len(), 16);
    assert_eq!(again, first);
    assert!(!h.state().model.busy());
}
