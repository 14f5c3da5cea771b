//! The preprocessing steps as text, from any bytes (as UTF-8, lossily): each line and the
//! whole text read as a length, an outlier test, a drift, a gap mode and a temperature
//! compensation; the text as a `[preprocess]` table (`StepsText`); and as a unit file's
//! `[preprocess]` and a run's own steps. Each reads or gives its error, never panics; what
//! reads is checked (a length finite and >= 0, an outlier factor finite and > 0, a window
//! of at least 3, an averaging factor of at least 1) and written back as text reads as the
//! same value: `Display` then `FromStr`, `StepsText::of` then `steps`, TOML written then
//! read, and a unit written by `to_toml` then read again.
#![no_main]

use std::fmt::Debug;
use std::fmt::Display;
use std::path::Path;
use std::str::FromStr;

use allan_core::preprocess::{Detrend, GapMode, Outliers, Preprocess, Span, StepsText, TempComp};
use allan_core::unit::{parse_unit, to_toml};
use libfuzzer_sys::fuzz_target;

/// `s` read as `T`; when it reads, its text reads as the same value.
fn round_trip<T>(s: &str) -> Option<T>
where
    T: FromStr + Display + PartialEq + Debug,
    T::Err: Display,
{
    let v = s.parse::<T>().ok()?;
    let text = v.to_string();
    match text.parse::<T>() {
        Ok(back) => assert_eq!(back, v, "{s:?} -> {text:?}"),
        Err(e) => panic!("{s:?} reads as {v:?}, written {text:?}, which does not read: {e}"),
    }
    Some(v)
}

fn check_span(s: Span) {
    if let Span::Seconds(x) = s {
        assert!(x.is_finite() && x >= 0.0, "length {s:?}");
    }
}

fn check_steps(p: &Preprocess) {
    for s in [p.trim_start, p.trim_end].into_iter().flatten() {
        check_span(s);
    }
    if let Some(o) = p.outliers {
        assert!(
            o.factor.is_finite() && o.factor > 0.0 && o.window >= 3,
            "{o:?}"
        );
    }
    assert!(p.average.is_none_or(|a| a >= 1), "{p:?}");
}

/// Steps that read: written back (as text, as TOML), they read the same.
fn steps_round_trip(p: &Preprocess) {
    check_steps(p);
    let Some(text) = StepsText::of(p) else {
        assert!(p.is_empty());
        return;
    };
    assert_eq!(text.steps().as_ref(), Ok(p), "{text:?}");
    let toml_text = toml::to_string(&text).expect("steps write as TOML");
    let back: StepsText = toml::from_str(&toml_text)
        .unwrap_or_else(|e| panic!("{toml_text:?} does not read back: {e}"));
    assert_eq!(back.steps().as_ref(), Ok(p), "{toml_text:?}");
}

const CHANNEL: &str = r#"
[[channel]]
name = "x"
kind = "gyro"
column = "x"
"#;

fn unit_round_trip(text: &str) {
    let path = Path::new("/tmp/fuzz/unit.toml");
    let Ok(u) = parse_unit(text, path) else {
        return;
    };
    check_steps(&u.preprocess);
    u.run_preprocess.iter().for_each(check_steps);
    for run in 0..u.runs.len() {
        check_steps(&u.steps(run));
    }
    let written = to_toml(&u, Path::new("/tmp/fuzz")).expect("a unit that read writes");
    let back = parse_unit(&written, path)
        .unwrap_or_else(|e| panic!("the unit written does not read back: {e}\n{written}"));
    assert_eq!(back.preprocess, u.preprocess, "{written}");
    assert_eq!(back.run_preprocess, u.run_preprocess, "{written}");
    assert_eq!(back.text.ignore_gaps, u.text.ignore_gaps, "{written}");
}

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    for s in text.lines().chain([text.as_ref()]) {
        if let Some(span) = round_trip::<Span>(s) {
            check_span(span);
            let _ = span.samples(0.01);
        }
        if let Some(o) = round_trip::<Outliers>(s) {
            assert!(
                o.factor.is_finite() && o.factor > 0.0 && o.window >= 3,
                "{o:?}"
            );
        }
        round_trip::<Detrend>(s);
        round_trip::<GapMode>(s);
        round_trip::<TempComp>(s);
    }
    // The text as the table `[preprocess]` holds.
    if let Ok(st) = toml::from_str::<StepsText>(&text)
        && let Ok(p) = st.steps()
    {
        steps_round_trip(&p);
    }
    // As a unit file's `[preprocess]`, and (its first line) as a run's own steps.
    let runs = r#"runs = ["a.csv", { file = "b.csv", preprocess = { trim_end = "2s" } }]"#;
    unit_round_trip(&format!(
        "dt = 0.01\n{runs}\n{CHANNEL}\n[preprocess]\n{text}\n"
    ));
    let first = text.lines().next().unwrap_or("");
    unit_round_trip(&format!(
        "dt = 0.01\nruns = [\"a.csv\", {{ file = \"c.csv\", preprocess = {{ {first} }} }}]\n{CHANNEL}"
    ));
});
