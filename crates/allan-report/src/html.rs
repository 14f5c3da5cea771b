//! The report in one self-contained HTML file: the unit and its runs (file, size, SHA-256,
//! samples, interval, duration), the settings, per channel the curves figure (inline SVG),
//! the paper's tables and the comparison of the two methods. No scripts, no network, laid
//! out for A4 when printed from a browser.

use std::borrow::Borrow;
use std::io::Read;
use std::path::{Path, PathBuf};

use allan_core::AllanVariance;
use allan_core::SampleKind;
use allan_core::report::Report;
use sha2::{Digest, Sha256};

use super::paper::paper;
use super::rounding::RowScale;
use super::tables::{Style, escape, find};
use crate::figure::{
    FAMILY, FONT, Figure, FigureError, FigureOptions, Plotted, channel_panel, svg,
};

/// One run's file as read for the report.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunFile {
    /// The file as given.
    pub path: PathBuf,
    /// Its size in bytes.
    pub bytes: u64,
    /// SHA-256 of the file's bytes, lower-case hex.
    pub sha256: String,
}

/// A file that could not be read to be hashed.
#[derive(Debug, thiserror::Error)]
#[error("{}: cannot read: {source}", path.display())]
pub struct ReadError {
    /// The file.
    pub path: PathBuf,
    /// What the system said.
    pub source: std::io::Error,
}

impl RunFile {
    /// Size and SHA-256 of the file at `path` (read in blocks, never whole into memory).
    pub fn read(path: &Path) -> Result<Self, ReadError> {
        Self::hash(path).map_err(|source| ReadError {
            path: path.to_path_buf(),
            source,
        })
    }

    fn hash(path: &Path) -> std::io::Result<Self> {
        let mut f = std::fs::File::open(path)?;
        let mut hash = Sha256::new();
        let mut buf = vec![0u8; 1 << 16];
        let mut bytes = 0u64;
        loop {
            let n = f.read(&mut buf)?;
            if n == 0 {
                break;
            }
            hash.update(&buf[..n]);
            bytes += n as u64;
        }
        let sha256 = hash.finalize().iter().map(|b| format!("{b:02x}")).collect();
        Ok(Self {
            path: path.to_path_buf(),
            bytes,
            sha256,
        })
    }
}

/// How the report draws its figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HtmlOptions {
    /// Variance or deviation on the figures' y axes.
    pub quantity: Plotted,
    /// Eq. (1) bound (the tangents touch points within it).
    pub max_error: f64,
    /// Size, resolution and residual panel of each figure.
    pub figure: FigureOptions,
}

const STYLE: &str = "body{font-family:sans-serif;font-size:10pt;color:#222;max-width:190mm;margin:auto}
h1{font-size:16pt}h2{font-size:13pt;margin-top:1.4em;break-after:avoid}h3{font-size:11pt;break-after:avoid}
table{border-collapse:collapse;margin:.4em 0 1em;font-size:8.5pt;break-inside:avoid}
td,th{border:1px solid #bbb;padding:2px 5px;text-align:left;vertical-align:top}th{background:#eee}
td.num{text-align:right;font-variant-numeric:tabular-nums}code{font-size:7pt;word-break:break-all}
figure{margin:.6em 0;break-inside:avoid}figure svg{width:100%;height:auto}
figcaption{font-size:8.5pt;color:#444}
@page{size:A4;margin:14mm}@media print{h2{break-before:auto}}";

/// The figures' font, embedded (the figures were laid out in it; no network to fetch it).
fn font_face() -> String {
    use base64::Engine;
    let data = base64::engine::general_purpose::STANDARD.encode(FONT);
    let family = FAMILY.split(',').next().unwrap_or(FAMILY).trim();
    format!(
        "@font-face{{font-family:\"{family}\";src:url(data:font/ttf;base64,{data}) format(\"truetype\")}}"
    )
}

/// Size in bytes for people: kB / MB with three digits.
fn size_text(bytes: u64) -> String {
    let b = bytes as f64;
    match bytes {
        0..1_000 => format!("{bytes} B"),
        1_000..1_000_000 => format!("{:.1} kB", b / 1e3),
        _ => format!("{:.1} MB", b / 1e6),
    }
}

/// The runs' table: file, size, SHA-256, samples, interval, duration.
fn runs_table<C: Borrow<AllanVariance>>(curves: &[Vec<C>], files: &[RunFile]) -> String {
    let mut s = String::from(
        "<table>\n<tr><th>run</th><th>file</th><th>size</th><th>SHA-256</th><th>samples per channel</th><th>dt (s)</th><th>duration</th></tr>\n",
    );
    for (run, (f, c)) in files.iter().zip(curves).enumerate() {
        let Some(first) = c.first().map(Borrow::borrow) else {
            continue;
        };
        // L intervals come from L samples of increments or rates, L + 1 of an angle.
        let samples = first.intervals + usize::from(first.kind == SampleKind::Angle);
        let duration_s = first.intervals as f64 * first.dt_s;
        s.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td class=num>{}</td><td><code>{}</code></td><td class=num>{samples}</td><td class=num>{}</td><td class=num>{:.1} min ({:.0} s)</td></tr>\n",
            run + 1,
            escape(&f.path.display().to_string()),
            size_text(f.bytes),
            f.sha256,
            first.dt_s,
            duration_s / 60.0,
            duration_s,
        ));
    }
    s.push_str("</table>\n");
    s
}

/// MPO against LS per channel and term: both means with their uncertainty in one scale,
/// their difference in units of the combined uncertainty, and their ratio.
fn methods_table(report: &Report) -> String {
    if report.methods.len() < 2 {
        return "<p>Only one method was fitted.</p>\n".into();
    }
    let (a, b) = (report.methods[0], report.methods[1]);
    let mut s = format!(
        "<table>\n<tr><th>channel</th><th>term</th><th>unit</th><th>{}</th><th>{}</th><th>({} − {}) / u</th><th>{} / {}</th></tr>\n",
        a.label(),
        b.label(),
        b.label(),
        a.label(),
        b.label(),
        a.label()
    );
    for (c, spec) in report.unit.channels.iter().enumerate() {
        for term in report.terms.iter() {
            let (Some(ea), Some(eb)) = (find(report, c, term, a), find(report, c, term, b)) else {
                continue;
            };
            let both = ea.all_resolved() && eb.all_resolved();
            let reference = ea.mean.abs().max(eb.mean.abs());
            let largest_u = [ea.uncertainty, eb.uncertainty]
                .into_iter()
                .flatten()
                .reduce(f64::max);
            let exponent = RowScale::exponent_for_row(reference, largest_u);
            let show = |e: &allan_core::report::Entry| {
                if !e.estimable {
                    return allan_core::report::Verdict::NotEstimable
                        .as_str()
                        .to_owned();
                }
                let unresolved = e.resolved.iter().filter(|r| !**r).count();
                if unresolved == e.resolved.len() {
                    return "not resolved".to_owned();
                }
                let sc = RowScale::with_exponent(exponent, e.mean, e.uncertainty);
                let mut text = match e.uncertainty {
                    Some(u) => format!("{} ± {}", sc.format(e.mean), sc.format(u)),
                    None => sc.format(e.mean),
                };
                if unresolved > 0 {
                    text.push_str(&format!(
                        " (not resolved in {unresolved} of {} runs)",
                        e.resolved.len()
                    ));
                }
                text
            };
            // The difference in combined standard uncertainties (not the 68 % half-widths).
            let standard = |e: &allan_core::report::Entry| e.budget.map(|b| b.combined);
            let z = match (standard(ea), standard(eb)) {
                (Some(ua), Some(ub)) if both && ua.hypot(ub) > 0.0 => {
                    // No "-0.0": a difference that rounds to zero is zero.
                    let z = (eb.mean - ea.mean) / ua.hypot(ub);
                    if z.abs() < 0.05 {
                        "0.0".to_owned()
                    } else {
                        format!("{z:+.1}")
                    }
                }
                _ => String::new(),
            };
            let ratio = if both && ea.mean > 0.0 {
                format!("{:.3}", eb.mean / ea.mean)
            } else {
                String::new()
            };
            s.push_str(&format!(
                "<tr><td>{}</td><td>{}</td><td>{}</td><td class=num>{}</td><td class=num>{}</td><td class=num>{z}</td><td class=num>{ratio}</td></tr>\n",
                escape(&spec.name),
                term.name(),
                escape(&RowScale::with_exponent(exponent, 0.0, None).unit(ea.unit)),
                show(ea),
                show(eb),
            ));
        }
    }
    s.push_str("</table>\n");
    s
}

/// The whole report of `report` (curves `curves[run][channel]`, files `files[run]`, the
/// lines of its [`super::provenance::Provenance`]).
pub fn html_report<C: Borrow<AllanVariance>>(
    report: &Report,
    curves: &[Vec<C>],
    files: &[RunFile],
    settings: &[String],
    options: &HtmlOptions,
) -> Result<String, FigureError> {
    let name = escape(&report.unit.name);
    let mut s = format!(
        "<!DOCTYPE html>\n<html lang=en>\n<head>\n<meta charset=utf-8>\n<title>{name}: Allan variance report</title>\n<style>\n{STYLE}\n{}\n</style>\n</head>\n<body>\n<h1>{name}: Allan variance report</h1>\n",
        font_face()
    );
    s.push_str(&format!(
        "<p>{} channels, {} runs. Each table cell: the mean over the runs ± the half-width of its 68 % interval (the larger of the runs' own parametric-bootstrap uncertainty and their scatter s/√n, with Student's t; for a single run, its bootstrap uncertainty with Student's t of the refits), rounded to two digits of it, in the row's unit and scale; then the spread between the runs. <i>not resolved</i>: a run's fit set the term to zero (an upper bound only, not judged against the limit).</p>\n",
        report.unit.channels.len(),
        report.unit.runs.len()
    ));
    s.push_str("<h2>Runs</h2>\n");
    s.push_str(&runs_table(curves, files));
    s.push_str("<h2>Settings</h2>\n<ul>\n");
    for l in settings {
        s.push_str(&format!("<li>{}</li>\n", escape(l)));
    }
    s.push_str("</ul>\n<h2>Results</h2>\n");
    s.push_str(&paper(report, Style::Html, &[]));
    s.push_str(&format!(
        "<h2>{} against {}</h2>\n",
        report.methods.first().map_or("", |m| m.label()),
        report.methods.get(1).map_or("", |m| m.label())
    ));
    s.push_str(&methods_table(report));
    s.push_str("<h2>Curves</h2>\n");
    for c in 0..report.unit.channels.len() {
        let panel = channel_panel(report, curves, c, 0, options.quantity, options.max_error);
        let title = format!("{} {}", report.unit.name, panel.title);
        let fig = Figure {
            title: String::new(),
            panels: vec![panel],
            caption: String::new(),
            metadata: Vec::new(),
        };
        let svg = svg(&fig, &options.figure)?;
        // The XML declaration, if any, cannot stand inside HTML.
        let svg = svg.trim_start_matches(|c| c != '<');
        let svg = match svg.strip_prefix("<?xml") {
            Some(rest) => rest.split_once("?>").map_or(rest, |(_, r)| r),
            None => svg,
        };
        // Inside HTML an <svg> is SVG without its namespace attribute (and the report then
        // holds no URL at all).
        let svg = svg.replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1);
        s.push_str(&format!(
            "<figure>\n{}\n<figcaption>{}: every run, the first with its term lines and tangents; residuals of both methods under it.</figcaption>\n</figure>\n",
            svg.trim(),
            escape(&title)
        ));
    }
    s.push_str("</body>\n</html>\n");
    Ok(s)
}
