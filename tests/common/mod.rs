//! What the window tests share: a harness around a `Studio` at 1400x900 (on the sample
//! unit, or a model of one's own), stepping it until every job is done, typing into a
//! field, and the report's entries.

#![allow(dead_code)] // each test binary uses its part

pub mod cli;

use std::time::{Duration, Instant};

use allan_core::Term;
use allan_core::fit::FitMethod;
use allan_studio::app::{Command, Model, Settings, Studio, sample_unit};
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

/// A harness on `model`, settled.
pub fn harness_with(model: Model) -> Harness<'static, Studio> {
    harness_sized(model, [1400.0, 900.0])
}

/// A harness of `size` (points) on `model`, settled.
pub fn harness_sized(model: Model, size: [f32; 2]) -> Harness<'static, Studio> {
    let mut h = Harness::builder()
        .with_size(size)
        .build_ui_state(|ui, app: &mut Studio| app.frame(ui), Studio::new(model));
    settle(&mut h);
    h
}

/// Steps until every job is done and every command applied.
pub fn settle(h: &mut Harness<'static, Studio>) {
    let start = Instant::now();
    loop {
        h.step();
        if h.state().settled() {
            h.run_steps(2);
            if h.state().settled() {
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

/// Applies `c` as the window would, and settles.
pub fn command(h: &mut Harness<'static, Studio>, c: Command) {
    h.state_mut().pending.push(c);
    settle(h);
}

/// A harness on the bundled sample unit, settled.
pub fn harness() -> Harness<'static, Studio> {
    let mut model = Model::new(Settings::default());
    model.apply(Command::Open(vec![
        sample_unit().expect("the bundled sample unit"),
    ]));
    harness_with(model)
}

/// The report entry of channel 0 for `term` and `method`.
pub fn entry(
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
pub fn type_into(h: &mut Harness<'static, Studio>, label: &str, text: &str) {
    h.get_by_role_and_label(Role::TextInput, label).focus();
    h.step();
    for _ in 0..12 {
        h.key_press(egui::Key::Backspace);
    }
    h.get_by_role_and_label(Role::TextInput, label)
        .type_text(text);
    h.step();
}

/// Each run's curves of the first source against the engine's on the source's own unit
/// spec (the steps in force included).
pub fn assert_engine_curves(h: &Harness<'static, Studio>) {
    let s = &h.state().model.sources[0];
    for run in 0..s.runs() {
        let want = allan_core::report::analyze_run(
            &s.unit.spec,
            run,
            allan_core::report::load_run(&s.unit.spec, run, None).unwrap(),
            &allan_core::AnalysisOptions::default(),
        )
        .unwrap();
        for (c, w) in want.iter().enumerate() {
            assert_eq!(**s.curve(run, c).unwrap(), *w, "run {run} channel {c}");
        }
    }
}
