//! The paper's layout of the report tables: rows = characteristics, columns = channels x
//! methods, one table per sensor kind, each cell the mean ± its 68 % half-width, the spread,
//! the limit and the verdict (Markdown, CSV, HTML).

use allan_core::report::{Entry, Report, Verdict};
use allan_core::units::SensorKind;

use super::rounding::RowScale;
use super::tables::{Style, find, settings_head, write_rows};

/// Rows = characteristics, columns = channels x methods, one table per sensor kind.
pub fn paper(r: &Report, style: Style, settings: &[String]) -> String {
    let mut s = String::new();
    if let Style::Csv { .. } = style {
        s.push_str(&settings_head(style, settings));
    }
    if style == Style::Markdown {
        s.push_str(&format!(
            "# {}\n\nRuns: {}; each cell: mean over the runs ± the half-width of its 68 % interval (the larger of the runs' own bootstrap uncertainty and their scatter s/sqrt(n), Student's t; the part that dominates is named), rounded to two digits of it, in the row's unit and scale, then the spread (standard deviation) between the runs; FAIL = mean over the datasheet limit; not resolved = a run's fit set the term to zero (an upper bound only, not judged); not estimable = the estimator cannot see the term; fit misses its points = a used point lies more than 3 standard errors from the fitted curve (the value is suspect).\n\n",
            r.unit.name,
            r.unit.runs.len()
        ));
        s.push_str(&settings_head(style, settings));
    }
    for (sensor, title) in [
        (SensorKind::Accelerometer, "Accelerometers"),
        (SensorKind::Gyro, "Gyros"),
    ] {
        let chans: Vec<usize> = (0..r.unit.channels.len())
            .filter(|&c| r.unit.channels[c].sensor == sensor)
            .collect();
        if chans.is_empty() {
            continue;
        }
        match style {
            Style::Markdown => s.push_str(&format!("## {title}\n\n")),
            Style::Html => s.push_str(&format!("<h3>{title}</h3>\n")),
            Style::Csv { .. } => {}
        }
        let mut head = vec!["characteristic".to_owned(), "unit".to_owned()];
        for &c in &chans {
            for m in &r.methods {
                head.push(format!("{} {}", r.unit.channels[c].name, m.label()));
            }
        }
        let mut rows = vec![head];
        for term in r.terms.iter() {
            let Some(any) = chans.iter().find_map(|&c| find(r, c, term, r.methods[0])) else {
                continue;
            };
            // One scale for the row (Markdown): its largest mean reads 0.1 to 999 in it.
            let measured = chans
                .iter()
                .flat_map(|&c| r.methods.iter().filter_map(move |&m| find(r, c, term, m)))
                .map(|e| e.mean)
                .filter(|v| v.is_finite())
                .fold(0.0f64, |a, v| a.max(v.abs()));
            let largest_u = chans
                .iter()
                .flat_map(|&c| r.methods.iter().filter_map(move |&m| find(r, c, term, m)))
                .filter_map(|e| e.uncertainty)
                .filter(|u| u.is_finite())
                .reduce(f64::max);
            let exponent = RowScale::exponent_for_row(measured, largest_u);
            let unit = if style.rounded() {
                RowScale::with_exponent(exponent, 0.0, None).unit(any.unit)
            } else {
                any.unit.to_owned()
            };
            let mut row = vec![term.name().to_owned(), unit];
            for &c in &chans {
                for &m in &r.methods {
                    row.push(
                        find(r, c, term, m).map_or(String::new(), |e| cell(e, style, exponent)),
                    );
                }
            }
            rows.push(row);
        }
        s.push_str(&write_rows(style, &rows));
        s.push('\n');
    }
    s
}

/// A cell of the paper's layout: mean ± u; spread (limit, verdict). Markdown rounds to the
/// uncertainty in the row's scale `10^exponent`; CSV keeps five digits (for machines).
fn cell(e: &Entry, style: Style, exponent: i32) -> String {
    if !e.estimable {
        return Verdict::NotEstimable.as_str().into();
    }
    let unresolved = e.resolved.iter().filter(|&&r| !r).count();
    // A limit judged on the measured deviation minimum has a verdict whatever the fit.
    if unresolved == e.resolved.len() && e.judged.is_none() {
        return "not resolved".into();
    }
    let sc = RowScale::with_exponent(exponent, e.mean, e.uncertainty);
    let number = |v: f64| {
        if style.rounded() {
            sc.format(v)
        } else {
            style.number(v)
        }
    };
    let mut cell = match (e.uncertainty, e.budget) {
        (Some(u), Some(b)) if e.per_run.len() > 1 => format!(
            "{} ± {} ({})",
            number(e.mean),
            number(u),
            b.dominant.as_str()
        ),
        (Some(u), _) => format!("{} ± {}", number(e.mean), number(u)),
        _ => number(e.mean),
    };
    if e.misses_points() {
        cell.push_str("; fit misses its points");
    }
    // A single run has no spread.
    if e.per_run.len() > 1 {
        cell.push_str(&format!("; spread {}", number(e.spread)));
    }
    if unresolved > 0 {
        cell.push_str(&format!(
            "; not resolved in {unresolved} of {} runs",
            e.resolved.len()
        ));
    }
    if let Some(l) = e.limit {
        let v = e.verdict();
        let v = if v == Verdict::NotResolved {
            "not judged"
        } else {
            v.as_str()
        };
        let limit = if style.rounded() {
            sc.format_short(l)
        } else {
            style.number(l)
        };
        match e.judged {
            Some(j) if !j.is_finite() => cell.push_str(&format!(
                " (limit {limit} of the Allan deviation's minimum: no minimum measured, not judged)"
            )),
            Some(j) => {
                let j = if style.rounded() {
                    RowScale::with_exponent(exponent, j, None).format(j)
                } else {
                    style.number(j)
                };
                cell.push_str(&format!(
                    " (limit {limit} of the Allan deviation's minimum, measured {j}, {v})"
                ));
            }
            None => cell.push_str(&format!(" (limit {limit}, {v})")),
        }
    }
    cell
}
