//! The command line's typed settings: the input split at whitespace into arguments (bytes
//! as the OS would pass them, not necessarily UTF-8) after a file name, parsed by clap
//! as `analyze`'s options (`AnalyzeArgs`, as the CLI and Python's keywords parse them),
//! then checked by `Settings::of`. Neither panics; settings that are made agree with what
//! was asked: an interval finite and > 0, a confidence strictly inside (0, 1), a fit bound
//! > 0, a tau range finite at its low end and not reversed, a scale finite and not 0, the
//! steps as the flags gave them (lengths finite and >= 0, an outlier factor finite and > 0
//! with a window of at least 3), gaps read on over where they are split or filled.
#![no_main]

use std::ffi::OsString;
use std::os::unix::ffi::OsStringExt;

use allan_cli::analyze::AnalyzeArgs;
use allan_cli::files::Settings;
use allan_core::preprocess::Span;
use clap::Parser;
use libfuzzer_sys::fuzz_target;

#[derive(Parser)]
#[command(name = "analyze")]
struct Call {
    #[command(flatten)]
    args: AnalyzeArgs,
}

fuzz_target!(|data: &[u8]| {
    // (the file first: after the arguments, an option left without its value would take it)
    let argv: Vec<OsString> = [b"analyze".to_vec(), b"fuzz.csv".to_vec()]
        .into_iter()
        .chain(
            data.split(|b| b.is_ascii_whitespace())
                .filter(|a| !a.is_empty())
                .map(<[u8]>::to_vec),
        )
        .map(OsString::from_vec)
        .collect();
    let Ok(call) = Call::try_parse_from(&argv) else {
        return;
    };
    let a = call.args;
    let Ok(s) = Settings::of(&a) else {
        return;
    };
    if let Some(dt) = s.read.dt_s {
        assert!(dt.is_finite() && dt > 0.0, "dt {dt}");
    }
    assert_eq!(s.read.dt_s.map(f64::to_bits), a.dt.map(f64::to_bits));
    let c = s.analysis.confidence.expect("a confidence level");
    assert!(c > 0.0 && c < 1.0, "confidence {c}");
    assert!(s.fit.max_error > 0.0, "bound {}", s.fit.max_error);
    assert_eq!(s.fit.max_error.to_bits(), a.max_error.to_bits());
    if let Some((lo, hi)) = s.fit.tau_range {
        assert!(
            lo.is_finite() && !hi.is_nan() && lo <= hi,
            "tau range {lo} .. {hi}"
        );
    }
    assert_eq!(
        s.fit.tau_range.is_some(),
        a.tau_min.is_some() || a.tau_max.is_some()
    );
    assert!(s.read.scale.is_finite() && s.read.scale != 0.0);
    assert_eq!(s.read.scale.to_bits(), a.scale.to_bits());
    assert_eq!(s.read.columns, a.columns);
    assert_eq!(s.read.input, a.input);
    assert_eq!(s.fit.method, a.method);
    assert_eq!(s.fit.skip_band_limited, !a.include_band_limited);
    assert_eq!(s.text.time_column, a.time_column);
    assert_eq!(s.text.max_line_bytes, a.max_line_bytes);
    assert_eq!(s.text.decimal_comma, a.decimal_comma.then_some(true));
    assert_eq!(s.text.header, a.no_header.then_some(false));
    assert_eq!(s.text.temperature_column, a.preprocess.temperature_column);
    assert_eq!(
        s.text.ignore_gaps,
        a.ignore_gaps || a.preprocess.gaps.is_some()
    );
    let p = &s.steps;
    assert_eq!(*p, a.preprocess.steps());
    for span in [p.trim_start, p.trim_end].into_iter().flatten() {
        if let Span::Seconds(x) = span {
            assert!(x.is_finite() && x >= 0.0, "length {span:?}");
        }
    }
    if let Some(o) = p.outliers {
        assert!(
            o.factor.is_finite() && o.factor > 0.0 && o.window >= 3,
            "{o:?}"
        );
    }
    assert_eq!(
        a.files.first().map(|f| f.as_os_str()),
        Some("fuzz.csv".as_ref())
    );
});
