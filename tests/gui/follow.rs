//! A recording followed in the window: File > Follow on a file a "logger" goes on writing
//! (its last line half-written), the curves growing in place with the targets in the
//! table, then "stop following": the curves are the batch analysis of the whole rows,
//! bit for bit, and the file is untouched.

use std::io::Write;
use std::time::{Duration, Instant};

use crate::common::{command, harness_with, settle};
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{AnalysisOptions, SampleKind, analyze_samples};
use allan_studio::app::model::settings::Settings;
use allan_studio::app::{Command, Model, Studio};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

const DT: f64 = 0.01;

/// Rows `time,gx,gy` (rates) `from..to`.
fn rows(gx: &[f64], gy: &[f64], from: usize, to: usize) -> String {
    (from..to)
        .map(|i| {
            format!(
                "{:.2},{:.9e},{:.9e}\n",
                i as f64 * DT,
                gx[i] / DT,
                gy[i] / DT
            )
        })
        .collect()
}

/// Steps the window until source 0 has `samples` a channel (its follow steps run every 2 s).
fn wait_for(h: &mut Harness<'static, Studio>, samples: usize) {
    let start = Instant::now();
    loop {
        h.step();
        let m = &h.state().model;
        let got = m
            .sources
            .first()
            .and_then(|s| s.curve(0, 0))
            .map(|c| c.intervals);
        if got == Some(samples) && m.jobs.is_empty() {
            h.run_steps(2);
            return;
        }
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "at {got:?} samples, not {samples}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The batch analysis of a column of rates.
fn batch(v: &[f64]) -> allan_core::AllanVariance {
    analyze_samples(
        v.to_vec(),
        DT,
        SampleKind::Rate,
        1.0,
        &AnalysisOptions::default(),
    )
    .unwrap()
}

/// `(tau, avar)` of two curves to `tol` relative (the interval from the time column may
/// differ from DT in its last bit).
fn assert_close(a: &allan_core::AllanVariance, b: &allan_core::AllanVariance, tol: f64) {
    assert_eq!(a.points.len(), b.points.len());
    for (p, q) in a.points.iter().zip(&b.points) {
        assert!((p.tau_s / q.tau_s - 1.0).abs() < 1e-12, "m = {}", q.m);
        assert!((p.avar / q.avar - 1.0).abs() < tol, "m = {}", q.m);
    }
}

#[test]
fn a_followed_recording_grows_in_place_and_ends_as_its_batch_analysis() {
    let spec = NoiseSpec {
        n: 1e-3,
        b: 1e-4,
        ..NoiseSpec::default()
    };
    let (gx, gy) = (
        simulate(&spec, DT, 60_000, 3),
        simulate(&spec, DT, 60_000, 4),
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("live.csv");
    let mut text = String::from("time,gx,gy\n");
    text.push_str(&rows(&gx, &gy, 0, 30_000));
    std::fs::write(&path, &text).unwrap();
    let mut h = harness_with(Model::new(Settings::default()));
    command(&mut h, Command::FollowFile(path.clone()));
    h.get_by_label("Follow a recording");
    // The dialog's choices (rates, the time column's interval) as they were guessed.
    let spec = {
        let req = h.state().model.import.clone().expect("the import dialog");
        let mut s = allan_studio::app::model::import_spec::guess(
            vec![path.clone()],
            &req.previews[0],
            None,
        );
        s.input = SampleKind::Rate;
        for c in &mut s.columns {
            c.scale = 1.0;
        }
        s
    };
    command(&mut h, Command::Follow(spec));
    wait_for(&mut h, 30_000);
    // Following, with the targets in the table.
    h.get_by_label("stop following");
    h.get_by_label("target");
    let rate = |g: &[f64], n: usize| g[..n].iter().map(|x| x / DT).collect::<Vec<f64>>();
    {
        let s = &h.state().model.sources[0];
        for (k, g) in [&gx, &gy].into_iter().enumerate() {
            assert_close(s.curve(0, k).unwrap(), &batch(&rate(g, 30_000)), 1e-9);
        }
    }
    // The logger writes on, its last line cut in two.
    let more = rows(&gx, &gy, 30_000, 45_000);
    let cut = more.len() - 7;
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(&path)
        .unwrap();
    f.write_all(&more.as_bytes()[..cut]).unwrap();
    f.flush().unwrap();
    wait_for(&mut h, 44_999);
    let written = std::fs::read(&path).unwrap();
    let id = h.state().model.sources[0].id;
    command(&mut h, Command::StopFollowing(id));
    settle(&mut h);
    let m = &h.state().model;
    assert!(
        m.follows.is_empty() && m.errors.is_empty(),
        "{:?}",
        m.errors
    );
    // The rows read, analysed as a batch: the file cut at its last whole line, opened.
    let whole = written.iter().rposition(|&b| b == b'\n').unwrap() + 1;
    let cut_file = dir.path().join("cut.csv");
    std::fs::write(&cut_file, &written[..whole]).unwrap();
    let table = allan_core::load::load(
        &cut_file,
        &allan_core::load::Format::Text,
        &allan_core::load::TextOptions::default(),
        &[],
        None,
    )
    .unwrap();
    let dt = table.dt_s.unwrap();
    for (k, col) in table.columns.into_iter().enumerate() {
        let want = analyze_samples(
            col.values,
            dt,
            SampleKind::Rate,
            1.0,
            &AnalysisOptions::default(),
        )
        .unwrap();
        let got = m.sources[0].curve(0, k).unwrap();
        assert_eq!(got.points, want.points, "channel {k}");
        assert_eq!(got.intervals, 44_999);
    }
    assert_eq!(
        std::fs::read(&path).unwrap(),
        written,
        "the file is never written"
    );
}
