//! Preprocessing in the window (egui_kittest, no display) on the bundled sample unit: steps
//! typed in the panel analyse the unit again, each curve the engine's on the same steps,
//! the typed text stays, a session keeps the steps; the stationarity view's map is the
//! engine's dynamic deviation of the run's rate.

use crate::common::{assert_engine_curves, command, harness, settle, type_into};
use allan_core::AnalysisOptions;
use allan_core::report::load_run;
use allan_studio::app::model::settings::View;
use allan_studio::app::{Command, CurveId};
use egui_kittest::kittest::Queryable;

#[test]
fn typed_steps_reanalyse_the_unit_as_the_engine_does() {
    let mut h = harness();
    let source = h.state().model.sources[0].id;
    let as_read: Vec<allan_core::AllanVariance> = (0..8)
        .map(|c| (**h.state().model.sources[0].curve(0, c).unwrap()).clone())
        .collect();
    command(
        &mut h,
        Command::Select(CurveId {
            source,
            channel: 0,
            run: 0,
        }),
    );
    type_into(&mut h, "trim start", "100s");
    type_into(&mut h, "outliers", "mad:6");
    assert!(h.get_all_by_value("mad:6").next().is_some());
    // (Focused and pressed: the panel may lie below the side panel's fold.)
    h.get_by_label("apply").focus();
    h.step();
    h.key_press(egui::Key::Enter);
    h.run_steps(2);
    settle(&mut h);
    let s = &h.state().model.sources[0];
    assert_eq!(s.steps.typed.trim_start.as_deref(), Some("100s"));
    assert_eq!(s.unit.spec.preprocess.trim_start, "100s".parse().ok());
    // Each run's curves are the engine's on the unit with the steps.
    assert_engine_curves(&h);
    for run in 0..s.runs() {
        for c in 0..8 {
            let log = s.curve(run, c).unwrap().preprocess.clone().unwrap();
            assert_eq!(log.trim_start_s, Some(100.0));
        }
    }
    // The log in the panel, and the typed text kept.
    h.get_by_label_contains("first 100 s trimmed");
    // (Not replaced by the unit's normalised text, "mad:6:1000", once in force.)
    h.run_steps(3);
    assert!(h.get_all_by_value("100s").next().is_some());
    assert!(h.get_all_by_value("mad:6").next().is_some());
    // A session keeps the steps.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.json");
    let text = allan_studio::app::model::session::session_text(
        &h.state().model.sources,
        &h.state().model.settings,
        &path,
    )
    .unwrap();
    std::fs::write(&path, &text).unwrap();
    let back = allan_studio::app::model::session::read_session(&path).unwrap();
    assert_eq!(
        back.sources[0].steps,
        h.state().model.sources[0].steps,
        "{text}"
    );
    // Overlaid as read: the same runs beside, none of the steps, the first analysis's curves.
    command(&mut h, Command::OverlayAsRead(source));
    let m = &h.state().model;
    assert_eq!(m.sources.len(), 2);
    let beside = &m.sources[1];
    assert!(beside.name().ends_with("(as read)"), "{}", beside.name());
    assert!(beside.steps.as_read);
    for (c, want) in as_read.iter().enumerate() {
        assert_eq!(**beside.curve(0, c).unwrap(), *want);
    }
    // The preprocessed unit is still there, with its steps.
    assert_eq!(
        m.sources[0].unit.spec.preprocess.trim_start,
        "100s".parse().ok()
    );
}

#[test]
fn the_stationarity_map_is_the_engines_dynamic_deviation() {
    let mut h = harness();
    let source = h.state().model.sources[0].id;
    let id = CurveId {
        source,
        channel: 4,
        run: 1,
    };
    // The first 100 s trimmed: the map is of the whole run as read, its halves of the part
    // kept.
    command(
        &mut h,
        Command::SetSteps {
            source,
            typed: allan_core::preprocess::StepsText {
                trim_start: Some("100s".into()),
                ..Default::default()
            },
            off: Vec::new(),
        },
    );
    command(&mut h, Command::Select(id));
    command(&mut h, Command::SetView(View::Stationarity));
    h.run_steps(3);
    settle(&mut h);
    let s = &h.state().model.sources[0];
    let st = s
        .channel_run(1, 4)
        .unwrap()
        .stationarity
        .get()
        .expect("computed when shown")
        .as_ref()
        .unwrap();
    let spec = &s.unit.spec;
    let run = load_run(spec, 1, None).unwrap();
    let scale = spec.channels[4].scale;
    let rate: Vec<f64> = run.columns[4]
        .iter()
        .map(|v| v * scale / run.dt_s)
        .collect();
    let (window, step) = allan_core::dynamic::default_window(rate.len());
    let want =
        allan_core::dynamic::dynamic(&rate, run.dt_s, window, step, &AnalysisOptions::default())
            .unwrap();
    assert_eq!(st.windows.len(), want.len());
    for (w, v) in st.windows.iter().zip(&want) {
        assert_eq!(w.start_s, v.start_s);
        for (p, q) in w.curve.points.iter().zip(&v.curve.points) {
            // The map is of the drawn f32 copy of the rate (24 bits of a rate that carries
            // the Earth's rate: the short-tau variance of its differences to 1e-5).
            assert!(
                (p.avar / q.avar - 1.0).abs() < 1e-3,
                "{} vs {}",
                p.avar,
                q.avar
            );
        }
    }
    h.get_by_label_contains("Halves of the part kept:");
    let kept = (100.0 / run.dt_s).round() as usize;
    let halves =
        allan_core::dynamic::halves(&rate[kept..], run.dt_s, &AnalysisOptions::default()).unwrap();
    assert_eq!(st.halves.points.len(), halves.points.len());
    for (p, q) in st.halves.points.iter().zip(&halves.points) {
        assert_eq!(p.tau_s, q.tau_s);
        assert!(
            (p.ratio / q.ratio - 1.0).abs() < 1e-3,
            "{} vs {}",
            p.ratio,
            q.ratio
        );
    }
}
