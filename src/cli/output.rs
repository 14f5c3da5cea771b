//! The `analyze` output formats: JSON (the stable contract), CSV, Markdown and a
//! human-readable table.

use std::fmt::Write;

use allan_core::Term;
use allan_core::units::{Quantity, RateUnit, coefficient_unit, report_unit, to_report};
use allan_core::{AllanVariance, Fit};
use serde::Serialize;

/// One analysed channel.
pub struct ChannelResult {
    pub file: String,
    pub name: String,
    pub samples: usize,
    pub curve: AllanVariance,
    pub fit: Fit,
    /// The rate unit of the scaled samples, when known (the coefficients in report units).
    pub unit: Option<RateUnit>,
    /// The fit's reliability bound (the readings take the points within it).
    pub max_error: f64,
    /// The rate samples (unit/s, after preprocessing), kept only for the spectrum.
    pub rate: Option<Vec<f64>>,
    /// What preprocessing did (none asked: `None`).
    pub preprocess: Option<super::preprocess_args::Preprocessed>,
}

const GENERIC_RATE: &str = "u/s";

/// The rate unit's label (`u/s` without `--unit`).
pub(super) fn rate_label(unit: Option<&RateUnit>) -> String {
    unit.map_or(GENERIC_RATE.to_owned(), |u| u.label.clone())
}

/// `{"channels": [...]}`, pretty, with a final newline: the JSON of `analyze`, `spectrum`
/// and `dynamic`.
pub(super) fn channels_json<T: Serialize>(channels: Vec<T>) -> anyhow::Result<String> {
    #[derive(Serialize)]
    struct JsonDoc<T> {
        channels: Vec<T>,
    }
    let mut s = serde_json::to_string_pretty(&JsonDoc { channels })?;
    s.push('\n');
    Ok(s)
}

#[derive(Serialize)]
struct JsonChannel<'a> {
    file: &'a str,
    name: &'a str,
    dt: f64,
    samples: usize,
    input: &'static str,
    estimator: &'static str,
    rate_unit: String,
    confidence: Option<f64>,
    tau: Vec<f64>,
    avar: Vec<f64>,
    terms_count: Vec<usize>,
    rel_error: Vec<f64>,
    alpha: Vec<Option<i32>>,
    edf: Vec<Option<f64>>,
    ci_low: Vec<Option<f64>>,
    ci_high: Vec<Option<f64>>,
    fit_used: Vec<bool>,
    /// Samples the rate was pre-averaged over at each point (1: the full data).
    averaged: Vec<usize>,
    fit: JsonFit,
    /// The classic readings beside the fit (channel units; null where undefined).
    readouts: super::readout_json::JsonReadouts,
    /// The tangent read-off per fitted term (an upper bound; null where no point qualifies).
    tangents: std::collections::BTreeMap<String, Option<f64>>,
    /// What preprocessing did (only when asked for).
    #[serde(skip_serializing_if = "Option::is_none")]
    preprocess: Option<super::preprocess_args::JsonPreprocess>,
}

#[derive(Serialize)]
struct JsonFit {
    method: &'static str,
    terms: String,
    objective: f64,
    coefficients: std::collections::BTreeMap<String, Option<f64>>,
    coefficient_units: std::collections::BTreeMap<String, String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    report: Option<std::collections::BTreeMap<String, JsonQuantity>>,
    residuals: Vec<Option<f64>>,
    /// The largest |ln residual| of the used points in their standard errors.
    misfit: f64,
    /// Whether that is beyond 3: the fitted curve misses its points.
    misses_points: bool,
    /// Terms asked for that the estimator cannot estimate (no coefficient).
    not_estimable: String,
}

#[derive(Serialize)]
struct JsonQuantity {
    value: Option<f64>,
    unit: &'static str,
}

pub fn json(results: &[ChannelResult]) -> anyhow::Result<String> {
    let channels = results
        .iter()
        .map(|r| {
            let unit = r.unit.as_ref();
            let rate = rate_label(unit);
            let pts = &r.curve.points;
            let rows = coefficient_rows(r);
            let coefficients = rows
                .iter()
                .map(|row| (row.term.to_string(), row.value))
                .collect();
            let coefficient_units = rows
                .iter()
                .map(|row| (row.term.to_string(), row.unit.clone()))
                .collect();
            let report = unit.map(|u| {
                rows.iter()
                    .map(|row| {
                        let (label, _) = report_unit(u.sensor, row.term);
                        let value = row.report.as_ref().map(|q| q.value);
                        (row.term.to_string(), JsonQuantity { value, unit: label })
                    })
                    .collect()
            });
            JsonChannel {
                file: &r.file,
                name: &r.name,
                dt: r.curve.dt_s,
                samples: r.samples,
                input: r.curve.kind.as_str(),
                estimator: r.curve.estimator.as_str(),
                rate_unit: rate,
                confidence: r.curve.confidence,
                tau: pts.iter().map(|p| p.tau_s).collect(),
                avar: pts.iter().map(|p| p.avar).collect(),
                terms_count: pts.iter().map(|p| p.terms).collect(),
                rel_error: pts.iter().map(|p| p.rel_error).collect(),
                alpha: pts.iter().map(|p| p.alpha).collect(),
                edf: pts.iter().map(|p| p.edf).collect(),
                ci_low: pts.iter().map(|p| p.ci.map(|c| c.0)).collect(),
                ci_high: pts.iter().map(|p| p.ci.map(|c| c.1)).collect(),
                fit_used: r.fit.used.clone(),
                averaged: pts.iter().map(|p| p.averaged).collect(),
                fit: JsonFit {
                    method: r.fit.method.as_str(),
                    terms: r.fit.terms.to_string(),
                    objective: r.fit.objective,
                    coefficients,
                    coefficient_units,
                    report,
                    residuals: r.fit.residuals.clone(),
                    misfit: r.fit.misfit,
                    misses_points: r.fit.misses_points(),
                    not_estimable: r.fit.not_estimable.to_string(),
                },
                readouts: super::readout_json::readouts(&r.curve, &r.fit, r.max_error),
                tangents: super::readout_json::tangents(&r.curve, &r.fit, r.max_error),
                preprocess: r.preprocess.as_ref().map(Into::into),
            }
        })
        .collect();
    channels_json(channels)
}

/// A coefficient that has no value: switched off, or not estimable with the estimator.
fn absent(r: &ChannelResult, term: Term) -> &'static str {
    if r.fit.not_estimable.contains(term) {
        "not estimable"
    } else {
        "off"
    }
}

/// The fit's quality as a line for people.
fn quality_line(fit: &Fit) -> String {
    let verdict = if fit.misses_points() {
        "the fit misses its points: its coefficients are suspect"
    } else {
        "within 3"
    };
    format!(
        "fit quality: worst used point {:.2} standard errors from the curve ({verdict})",
        fit.misfit
    )
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x:.6e}"))
}

/// One coefficient: its value for the rate unit, that unit, and the report-unit value.
struct CoefficientRow {
    term: Term,
    value: Option<f64>,
    unit: String,
    report: Option<Quantity>,
}

fn coefficient_rows(r: &ChannelResult) -> Vec<CoefficientRow> {
    let unit = r.unit.as_ref();
    let rate = rate_label(unit);
    Term::ALL
        .iter()
        .map(|&term| {
            let value = r.fit.coefficients.get(term);
            let report = unit.and_then(|u| value.map(|x| to_report(u, term, x)));
            CoefficientRow {
                term,
                value,
                unit: coefficient_unit(term, &rate),
                report,
            }
        })
        .collect()
}

pub fn csv(results: &[ChannelResult]) -> String {
    let mut s = super::preprocess_args::comment_lines(results, "# ");
    s.push_str(
        "file,name,tau_s,avar,adev,terms,rel_error,alpha,edf,ci_low,ci_high,fit_used,residual,averaged\n",
    );
    for r in results {
        for (i, p) in r.curve.points.iter().enumerate() {
            let _ = writeln!(
                s,
                "{},{},{:e},{:.9e},{:.9e},{},{:.6},{},{},{},{},{},{},{}",
                quote(&r.file),
                quote(&r.name),
                p.tau_s,
                p.avar,
                p.adev(),
                p.terms,
                p.rel_error,
                p.alpha.map_or(String::new(), |a| a.to_string()),
                opt(p.edf),
                opt(p.ci.map(|c| c.0)),
                opt(p.ci.map(|c| c.1)),
                r.fit.used[i],
                opt(r.fit.residuals[i]),
                p.averaged,
            );
        }
    }
    s.push_str("\nfile,name,method,terms,objective,term,value,unit,report_value,report_unit\n");
    for r in results {
        for row in coefficient_rows(r) {
            let _ = writeln!(
                s,
                "{},{},{},{},{:.9e},{},{},{},{},{}",
                quote(&r.file),
                quote(&r.name),
                r.fit.method,
                r.fit.terms,
                r.fit.objective,
                row.term,
                opt(row.value),
                quote(&row.unit),
                opt(row.report.as_ref().map(|q| q.value)),
                row.report.as_ref().map_or("", |q| q.unit),
            );
        }
    }
    s
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

fn header(r: &ChannelResult) -> String {
    let averaged = r
        .curve
        .points
        .iter()
        .find(|p| p.averaged > 1)
        .map_or(String::new(), |p| {
            format!(
                "; from tau = {:.4e} s on the rate pre-averaged (over {} samples there)",
                p.tau_s, p.averaged
            )
        });
    format!(
        "{} : {} — {} samples of {} at dt = {} s, {} estimator, {} fit ({}) over {} of {} points{averaged}",
        r.file,
        r.name,
        r.samples,
        r.curve.kind,
        crate::export::preprocess::plain_digits(r.curve.dt_s, 12),
        r.curve.estimator,
        r.fit.method.as_str().to_uppercase(),
        r.fit.terms,
        r.fit.used.iter().filter(|u| **u).count(),
        r.curve.points.len()
    )
}

pub fn markdown(results: &[ChannelResult]) -> String {
    let mut s = String::new();
    for r in results {
        let _ = writeln!(s, "## {}\n", header(r));
        if let Some(l) = &r.preprocess {
            let _ = writeln!(
                s,
                "Preprocessing: {}.\n",
                super::preprocess_args::summary(l)
            );
        }
        s.push_str("| tau (s) | sigma^2 | sigma | terms | rel. error | sigma low | sigma high | used | ln residual |\n");
        s.push_str("|---:|---:|---:|---:|---:|---:|---:|:---:|---:|\n");
        for (i, p) in r.curve.points.iter().enumerate() {
            let _ = writeln!(
                s,
                "| {:.4e} | {:.5e} | {:.5e} | {} | {:.4} | {} | {} | {} | {} |",
                p.tau_s,
                p.avar,
                p.adev(),
                p.terms,
                p.rel_error,
                p.ci.map_or(String::new(), |c| format!("{:.5e}", c.0.sqrt())),
                p.ci.map_or(String::new(), |c| format!("{:.5e}", c.1.sqrt())),
                if r.fit.used[i] { "yes" } else { "no" },
                r.fit.residuals[i].map_or(String::new(), |v| format!("{v:+.4}")),
            );
        }
        let _ = writeln!(
            s,
            "\n| term | coefficient | unit | report value | report unit |\n|---|---:|---|---:|---|"
        );
        for row in coefficient_rows(r) {
            let _ = writeln!(
                s,
                "| {} ({}) | {} | {} | {} | {} |",
                row.term,
                row.term.name(),
                row.value
                    .map_or(absent(r, row.term).to_owned(), |x| format!("{x:.5e}")),
                row.unit,
                row.report
                    .as_ref()
                    .map_or(String::new(), |q| format!("{:.5e}", q.value)),
                row.report.as_ref().map_or("", |q| q.unit),
            );
        }
        let _ = writeln!(
            s,
            "\nObjective ({}): {:.6e}; {}.\n",
            r.fit.method,
            r.fit.objective,
            quality_line(&r.fit)
        );
    }
    s
}

pub fn table(results: &[ChannelResult]) -> String {
    let mut s = String::new();
    for r in results {
        let _ = writeln!(s, "{}", header(r));
        if let Some(l) = &r.preprocess {
            let _ = writeln!(s, "preprocessing: {}", super::preprocess_args::summary(l));
        }
        let _ = writeln!(
            s,
            "{:>12} {:>13} {:>13} {:>9} {:>8} {:>13} {:>13} {:>4} {:>9}",
            "tau_s",
            "sigma^2",
            "sigma",
            "terms",
            "rel_err",
            "sigma_low",
            "sigma_high",
            "fit",
            "ln_resid"
        );
        for (i, p) in r.curve.points.iter().enumerate() {
            let _ = writeln!(
                s,
                "{:>12.4e} {:>13.5e} {:>13.5e} {:>9} {:>8.4} {:>13} {:>13} {:>4} {:>9}",
                p.tau_s,
                p.avar,
                p.adev(),
                p.terms,
                p.rel_error,
                p.ci.map_or("-".to_owned(), |c| format!("{:.5e}", c.0.sqrt())),
                p.ci.map_or("-".to_owned(), |c| format!("{:.5e}", c.1.sqrt())),
                if r.fit.used[i] { "*" } else { "" },
                r.fit.residuals[i].map_or("-".to_owned(), |v| format!("{v:+.4}")),
            );
        }
        for row in coefficient_rows(r) {
            let value = row.value.map_or(absent(r, row.term).to_owned(), |x| {
                format!("{x:.5e} {}", row.unit)
            });
            let report = row
                .report
                .as_ref()
                .map_or(String::new(), |q| format!("  = {:.5e} {}", q.value, q.unit));
            let _ = writeln!(
                s,
                "  {} {:<28} {}{}",
                row.term,
                row.term.name(),
                value,
                report
            );
        }
        let _ = writeln!(
            s,
            "  objective ({}): {:.6e}\n  {}\n",
            r.fit.method,
            r.fit.objective,
            quality_line(&r.fit)
        );
    }
    s
}
