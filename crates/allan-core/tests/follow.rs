//! A run followed as it grows against the batch analysis of the same samples: the
//! incremental curve at several lengths, and a file written in pieces (a line split across
//! two writes, a truncation, a replacement) read through the follower. One concern (the
//! follower against the batch read), over 400 lines with the growing reader's two fuzz cases.

use std::io::Write;

use allan_core::AllanVariance;
use allan_core::follow::{FollowSpec, Growing, GrowingCurve, Restart};
use allan_core::load::{Format, GrowingRows, TextOptions, load, load_whole_lines};
use allan_core::sim::{NoiseSpec, simulate};
use allan_core::{AnalysisOptions, SampleKind, TauGrid, analyze_samples};

fn noise() -> NoiseSpec {
    NoiseSpec {
        q: 0.0,
        n: 1e-3,
        b: 2e-4,
        k: 1e-5,
        r: 0.0,
    }
}

/// Every point of `a` against `b`: the same factors, tau and terms exactly, the same
/// noise types and so EDF; variance and interval to `tol` relative.
fn assert_same_curve(a: &AllanVariance, b: &AllanVariance, tol: f64, what: &str) {
    assert_eq!(a.intervals, b.intervals, "{what}: intervals");
    assert_eq!(a.points.len(), b.points.len(), "{what}: points");
    for (p, q) in a.points.iter().zip(&b.points) {
        let at = format!("{what}, m = {}", q.m);
        assert_eq!((p.m, p.terms), (q.m, q.terms), "{at}");
        assert_eq!(p.tau_s.to_bits(), q.tau_s.to_bits(), "{at}: tau");
        assert!(
            (p.avar / q.avar - 1.0).abs() < tol,
            "{at}: {} vs {}",
            p.avar,
            q.avar
        );
        assert_eq!(p.alpha, q.alpha, "{at}: noise type");
        assert_eq!(p.edf, q.edf, "{at}: edf");
        assert_eq!(p.rel_error, q.rel_error, "{at}: eq. (1)");
        let (lo, hi) = (p.ci.unwrap(), q.ci.unwrap());
        assert!(
            (lo.0 / hi.0 - 1.0).abs() < tol && (lo.1 / hi.1 - 1.0).abs() < tol,
            "{at}: ci {lo:?} vs {hi:?}, edf {:?}",
            q.edf
        );
    }
}

#[test]
fn growing_curve_equals_the_batch_curve_at_every_length() {
    let dt = 0.01;
    for (kind, samples) in [
        (SampleKind::Increments, simulate(&noise(), dt, 150_000, 7)),
        // A rate with a large constant part (a bias) and integer codes.
        (
            SampleKind::Rate,
            simulate(&noise(), dt, 150_000, 8)
                .iter()
                .map(|x| (x * 1e5).round() + 40_000.0)
                .collect(),
        ),
        // An angle: the cumulative sum of a biased rate.
        (SampleKind::Angle, {
            let mut acc = 0.0;
            simulate(&noise(), dt, 150_000, 9)
                .iter()
                .map(|x| {
                    acc += x + 3e-3;
                    acc
                })
                .collect()
        }),
    ] {
        for grid in [TauGrid::Octave, TauGrid::PerDecade(7)] {
            let options = AnalysisOptions {
                grid: grid.clone(),
                ..Default::default()
            };
            let mut g = GrowingCurve::new(kind, dt, 1.0, &options).unwrap();
            let (mut at, mut piece) = (0, 1);
            let mut checked = 0;
            while at < samples.len() {
                let end = (at + piece).min(samples.len());
                g.extend(&samples[at..end]);
                at = end;
                piece = piece * 3 + 1; // 1, 4, 13, ... samples: every size of append
                if at >= 100 {
                    g.refresh_noise_types();
                    let grown = g.curve().unwrap();
                    let batch =
                        analyze_samples(samples[..at].to_vec(), dt, kind, 1.0, &options).unwrap();
                    assert_same_curve(&grown, &batch, 1e-9, &format!("{kind:?} {grid} at {at}"));
                    checked += 1;
                }
            }
            assert!(checked >= 5);
        }
    }
}

#[test]
fn noise_types_kept_between_refreshes_stay_close() {
    // Without the refresh a point's noise type is the one of at most 1/16 fewer averages:
    // on a run of one noise the same everywhere.
    let dt = 0.01;
    let samples = simulate(&noise(), dt, 200_000, 11);
    let options = AnalysisOptions::default();
    let mut g = GrowingCurve::new(SampleKind::Increments, dt, 1.0, &options).unwrap();
    for chunk in samples.chunks(100) {
        g.extend(chunk);
    }
    let grown = g.curve().unwrap();
    let batch = analyze_samples(samples, dt, SampleKind::Increments, 1.0, &options).unwrap();
    let same = grown
        .points
        .iter()
        .zip(&batch.points)
        .filter(|(p, q)| p.alpha == q.alpha)
        .count();
    assert!(
        same + 1 >= batch.points.len(),
        "{same} of {}",
        batch.points.len()
    );
}

fn spec() -> FollowSpec {
    FollowSpec {
        format: Format::Text,
        text: TextOptions::default(),
        columns: Vec::new(),
        kind: SampleKind::Rate,
        scales: Vec::new(),
        dt_s: None,
        fallback_dt_s: None,
        analysis: AnalysisOptions::default(),
    }
}

/// A text recording of two channels and a time column at 100 Hz.
fn text(rows: std::ops::Range<usize>, seed: u64) -> String {
    let a = simulate(&noise(), 0.01, rows.end, seed);
    let b = simulate(&noise(), 0.01, rows.end, seed + 100);
    let mut s = String::new();
    if rows.start == 0 {
        s.push_str("time,gx,gy\n");
    }
    for i in rows {
        s.push_str(&format!(
            "{:.2},{:.9},{:.9}\n",
            i as f64 * 0.01,
            a[i] * 100.0,
            b[i] * 100.0
        ));
    }
    s
}

fn batch_curves(path: &std::path::Path) -> Vec<AllanVariance> {
    let table = load(path, &Format::Text, &TextOptions::default(), &[], None).unwrap();
    let dt = table.dt_s.unwrap();
    table
        .columns
        .into_iter()
        .map(|c| {
            analyze_samples(
                c.values,
                dt,
                SampleKind::Rate,
                1.0,
                &AnalysisOptions::default(),
            )
            .unwrap()
        })
        .collect()
}

#[test]
fn a_file_written_in_pieces_reads_as_the_whole_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    let whole = text(0..20_000, 1);
    let mut file = std::fs::File::create(&path).unwrap();
    let mut g = Growing::open(&path, spec()).unwrap();
    // Pieces cut anywhere: inside a number, at a newline, inside the header.
    let cuts = [7, 300, 301, 5_000, 5_003, 77_777, 200_000, whole.len()];
    let mut at = 0;
    let mut last_samples = 0;
    for &cut in &cuts {
        file.write_all(&whole.as_bytes()[at..cut]).unwrap();
        file.flush().unwrap();
        at = cut;
        let u = g.poll(false).unwrap();
        assert!(u.restarted.is_empty());
        // Only whole lines are taken: the samples are the newlines written, less the header.
        let lines = whole[..cut].matches('\n').count();
        if g.samples() > 0 {
            assert_eq!(g.samples(), lines - 1, "after {cut} bytes");
        }
        assert!(g.samples() >= last_samples);
        last_samples = g.samples();
    }
    assert_eq!(g.names(), ["gx", "gy"]);
    assert!((g.dt_s().unwrap() - 0.01).abs() < 1e-12);
    g.refresh_noise_types();
    let grown: Vec<AllanVariance> = g.curves().into_iter().map(Result::unwrap).collect();
    for (k, (a, b)) in grown.iter().zip(batch_curves(&path)).enumerate() {
        assert_same_curve(a, &b, 1e-9, &format!("channel {k}"));
    }
}

#[test]
fn a_truncated_or_replaced_file_is_said_and_followed_from_its_start() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    std::fs::write(&path, text(0..8_000, 2)).unwrap();
    let mut g = Growing::open(&path, spec()).unwrap();
    g.poll(false).unwrap();
    assert_eq!(g.samples(), 8_000);
    // Truncated and written again, shorter.
    std::fs::write(&path, text(0..3_000, 3)).unwrap();
    let u = g.poll(false).unwrap();
    assert!(
        matches!(u.restarted[..], [Restart::Truncated { now_bytes, .. }] if now_bytes > 0),
        "{u:?}"
    );
    assert_eq!(g.samples(), 3_000);
    // Written again from its start, longer than before: its first bytes differ.
    std::fs::write(&path, text(0..9_000, 4)).unwrap();
    let u = g.poll(false).unwrap();
    assert_eq!(u.restarted, [Restart::Rewritten]);
    assert_eq!(g.samples(), 9_000);
    // Replaced by another file (a log rotated: renamed over the name).
    let other = dir.path().join("next.csv");
    std::fs::write(&other, text(0..4_000, 5)).unwrap();
    std::fs::rename(&other, &path).unwrap();
    let u = g.poll(false).unwrap();
    assert_eq!(u.restarted, [Restart::Replaced]);
    assert_eq!(g.samples(), 4_000);
    g.refresh_noise_types();
    let grown: Vec<AllanVariance> = g.curves().into_iter().map(Result::unwrap).collect();
    for (a, b) in grown.iter().zip(batch_curves(&path)) {
        assert_same_curve(a, &b, 1e-9, "after the replacement");
    }
}

#[test]
fn bad_rows_in_a_growing_file_name_their_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    let mut s = text(0..200, 6);
    s.push_str("2.00,0.1,oops\n");
    std::fs::write(&path, &s).unwrap();
    let mut g = Growing::open(&path, spec()).unwrap();
    let e = g.poll(false).unwrap_err().to_string();
    assert!(
        e.contains("line 202") && e.contains("'oops' is not a number"),
        "{e}"
    );
    // A gap in the time.
    let mut s = text(0..200, 6);
    s.push_str("2.50,0.1,0.1\n");
    std::fs::write(&path, &s).unwrap();
    let mut g = Growing::open(&path, spec()).unwrap();
    g.poll(false).unwrap_err();
    let mut s = text(0..100, 6);
    std::fs::write(&path, &s).unwrap();
    let mut g = Growing::open(&path, spec()).unwrap();
    g.poll(false).unwrap();
    s.push_str(&text(100..150, 6));
    s.push_str("9.00,0.1,0.1\n");
    std::fs::write(&path, &s).unwrap();
    let e = g.poll(false).unwrap_err().to_string();
    assert!(
        e.contains("line 152") && e.contains("a gap in the time"),
        "{e}"
    );
}

#[test]
fn a_followed_fit_is_made_again_when_it_could_differ() {
    // An hour at 100 Hz followed a second at a time from its 20th minute: the fit kept at
    // each update against the fit of the curve from scratch.
    use allan_core::follow::FollowedFit;
    use allan_core::{FitOptions, fit_curve};
    let dt = 0.01;
    let samples = simulate(&noise(), dt, 360_000, 21);
    let options = AnalysisOptions::default();
    let mut g = GrowingCurve::new(SampleKind::Increments, dt, 1.0, &options).unwrap();
    g.extend(&samples[..120_000]);
    let fit = FitOptions::default();
    let mut followed = FollowedFit::default();
    let (mut refits, mut updates, mut worst, mut jitter) = (0, 0, 0.0f64, 0.0f64);
    let mut last_fresh: Option<allan_core::Fit> = None;
    for chunk in samples[120_000..].chunks(100) {
        g.extend(chunk);
        let curve = g.curve().unwrap();
        let before = followed.fitted_samples();
        let kept = followed.fit(&curve, &fit, g.samples()).unwrap().clone();
        let fresh = fit_curve(&curve, &fit).unwrap();
        updates += 1;
        // How far a second more moves a fit made from scratch.
        if let Some(last) = &last_fresh {
            for t in [allan_core::Term::N, allan_core::Term::B] {
                let (a, b) = (
                    last.coefficients.get(t).unwrap(),
                    fresh.coefficients.get(t).unwrap(),
                );
                jitter = jitter.max((a / b - 1.0).abs());
            }
        }
        last_fresh = Some(fresh.clone());
        if followed.fitted_samples() != before {
            refits += 1;
            assert_eq!(
                kept.coefficients, fresh.coefficients,
                "a fit made is the full search"
            );
        } else {
            // Kept: its points have moved by less than FIT_REFRESH; so have the terms the
            // record resolves, N and B (Q, absent, and K, at its floor after an hour, come
            // and go between two fresh fits as well).
            for t in [allan_core::Term::N, allan_core::Term::B] {
                let (k, f) = (
                    kept.coefficients.get(t).unwrap(),
                    fresh.coefficients.get(t).unwrap(),
                );
                worst = worst.max((k / f - 1.0).abs());
            }
        }
    }
    eprintln!(
        "{refits} fits in {updates} updates; N and B of a kept fit within {worst:.2e} of a new one, of two new fits a second apart within {jitter:.2e}"
    );
    assert!(refits < updates, "{refits} fits in {updates} updates");
    assert!(worst <= jitter, "{worst} against {jitter}");
}

/// The rows a growing reader gives for `text` fed in pieces of `piece` bytes.
fn grown_rows(
    path: &std::path::Path,
    text: impl AsRef<[u8]>,
    piece: usize,
) -> Result<Vec<Vec<f64>>, String> {
    let mut g = GrowingRows::new(path, &Format::Text, &TextOptions::default(), &[]).unwrap();
    let (mut pending, mut out) = (Vec::new(), Vec::<Vec<f64>>::new());
    let bytes = text.as_ref();
    let ends = (piece..bytes.len()).step_by(piece).chain([bytes.len()]);
    let mut at = 0;
    for (end, last) in ends.map(|e| (e, false)).chain([(bytes.len(), true)]) {
        pending.extend_from_slice(&bytes[at..end]);
        at = end;
        let new = g.decode(&mut pending, last).map_err(|e| e.to_string())?;
        if out.is_empty() {
            out = new;
        } else {
            out.iter_mut().zip(new).for_each(|(a, b)| a.extend(b));
        }
    }
    Ok(out)
}

#[test]
fn a_growing_file_is_laid_out_from_its_first_lines_as_the_batch_reader_does() {
    // (seen while writing the growing fuzz target's comparison) Fifty rows with a semicolon between
    // fields and no decimal comma, then a row with one: the batch reader judges the
    // layout from the first 50 lines (no decimal comma: '0,5' is not a number); a growing
    // reader handed the whole file at once judged it from all its lines (a decimal comma),
    // so that the same bytes read differently as they arrived in one piece or in several.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    let mut text = String::from("time;x\n");
    for i in 0..60 {
        text.push_str(&format!("{i};{}\n", if i == 55 { "0,5" } else { "1" }));
    }
    std::fs::write(&path, &text).unwrap();
    let batch = load_whole_lines(&path, &TextOptions::default(), &[])
        .unwrap_err()
        .to_string();
    assert!(
        batch.contains("line 57") && batch.contains("'0,5' is not a number"),
        "{batch}"
    );
    for piece in [1, 7, 100, text.len()] {
        assert_eq!(
            grown_rows(&path, &text, piece),
            Err(batch.clone()),
            "pieces of {piece}"
        );
    }
    // Without the odd row, every cut gives the batch reader's rows.
    let text = text.replace("0,5", "1");
    std::fs::write(&path, &text).unwrap();
    let batch = load_whole_lines(&path, &TextOptions::default(), &[]).unwrap();
    for piece in [1, 7, 100, text.len()] {
        let rows = grown_rows(&path, &text, piece).unwrap();
        assert_eq!(
            rows,
            vec![batch.columns[0].values.clone()],
            "pieces of {piece}"
        );
    }
}

#[test]
fn a_growing_file_gives_its_first_bad_line() {
    // (found by the growing fuzz target) A bad number on line 50 and a line that is not
    // text on line 51, handed over in one piece: the growing reader read every line of the
    // piece before it decoded any and named line 51; the batch reader names line 50, the
    // first bad one, and so does the growing reader now, however the file is cut.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.csv");
    let mut bytes = b"time,x\n".to_vec();
    for i in 0..48 {
        bytes.extend_from_slice(format!("{i},1\n").as_bytes());
    }
    bytes.extend_from_slice(b"48,x\n49,\xff\n");
    for i in 50..60 {
        bytes.extend_from_slice(format!("{i},1\n").as_bytes());
    }
    std::fs::write(&path, &bytes).unwrap();
    let batch = load_whole_lines(&path, &TextOptions::default(), &[])
        .unwrap_err()
        .to_string();
    assert!(
        batch.contains("line 50") && batch.contains("'x' is not a number"),
        "{batch}"
    );
    for piece in [1, 7, 100, bytes.len()] {
        assert_eq!(
            grown_rows(&path, &bytes, piece),
            Err(batch.clone()),
            "pieces of {piece}"
        );
    }
    // An unfinished last line already past the line limit is named after the bad lines
    // before it.
    let options = TextOptions {
        max_line_bytes: Some(64),
        ..TextOptions::default()
    };
    let mut g = GrowingRows::new(&path, &Format::Text, &options, &[]).unwrap();
    let line_50_end = bytes.windows(5).position(|w| w == b"48,x\n").unwrap() + 5;
    let mut pending = bytes[..line_50_end].to_vec();
    pending.extend_from_slice(&[b'7'; 100]);
    let e = g.decode(&mut pending, false).unwrap_err().to_string();
    assert!(e.contains("line 50"), "{e}");
}
