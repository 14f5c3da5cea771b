//! The `analyze` output formats: JSON (the stable contract), CSV, Markdown and a
//! human-readable table.

use std::fmt::Write;

use allan_core::Term;

use allan_core::Fit;

use crate::result::{ChannelResult, coefficient_rows};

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

pub fn csv(results: &[ChannelResult]) -> String {
    let mut s = crate::result::comment_lines(results, "# ");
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
        allan_report::preprocess_text::plain_digits(r.curve.dt_s, 12),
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
                crate::preprocess_args::summary(l)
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
            let _ = writeln!(s, "preprocessing: {}", crate::preprocess_args::summary(l));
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
