//! What the window tests share: a harness around a `Studio` at 1400x900, and stepping it
//! until every job is done.

#![allow(dead_code)] // each test binary uses its part

use std::time::{Duration, Instant};

use allan_studio::app::{Command, Model, Studio};
use egui_kittest::Harness;

/// A harness on `model`, settled.
pub fn harness_with(model: Model) -> Harness<'static, Studio> {
    let mut h = Harness::builder()
        .with_size([1400.0, 900.0])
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
