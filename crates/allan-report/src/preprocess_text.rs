//! What preprocessing did to a channel, as text: one line for stderr, the headers of the
//! text and Markdown outputs, the `#` lines of CSV, the reports and the window's data
//! panel; and the units of what it reports.

use allan_core::preprocess::{GapMode, PreprocessLog, TemperatureLog};

/// Says where R stands once a linear drift is removed.
pub const DRIFT_NOTE: &str = "the drift removed is what R would show; R reads only what is left";

/// The units of the drift's coefficients `c[k]`: the rate unit per s^k.
pub fn drift_units(rate_unit: &str, n: usize) -> Vec<String> {
    (0..n)
        .map(|k| match k {
            0 => rate_unit.to_owned(),
            1 => format!("{rate_unit} per s"),
            k => format!("{rate_unit} per s^{k}"),
        })
        .collect()
}

/// `x` in plain notation to nine significant digits at most (`0.3`, not
/// `0.30000000000000004`).
pub fn plain(x: f64) -> String {
    plain_digits(x, 9)
}

/// `x` in plain notation to `digits` significant digits at most.
pub fn plain_digits(x: f64, digits: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let decimals = (digits - 1 - x.abs().log10().floor() as i32).clamp(0, 17) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// The temperature column's unit: degC where its name says so (`T_degC`, `temp_c`),
/// else the column's own.
pub fn temperature_unit(t: &TemperatureLog) -> String {
    let c = t.column.to_ascii_lowercase();
    if c.contains("degc") || c.ends_with("_c") || c.ends_with("(c)") {
        "degC".to_owned()
    } else {
        format!("unit of '{}'", t.column)
    }
}

/// What the temperature column says: its range, the correlation, the slope, and whether
/// it was compensated.
pub fn temperature_text(t: &TemperatureLog, rate_unit: &str) -> String {
    let unit = temperature_unit(t);
    let slope = match (t.correlation, t.slope) {
        (Some(r), Some(k)) => format!("correlation {r:.3}, slope {k:.4e} {rate_unit} per {unit}"),
        _ => "constant: no slope".to_owned(),
    };
    let unit_t = if unit == "degC" { " degC" } else { "" };
    format!(
        "temperature '{}' {:.2} to {:.2}{unit_t} (mean {:.2}), {slope}{}",
        t.column,
        t.min,
        t.max,
        t.mean,
        match (t.compensated, t.joint) {
            (true, true) => "; compensated: rate - k (T - mean), k fitted with the drift",
            (true, false) => "; compensated: rate - k (T - mean)",
            _ => "",
        }
    )
}

/// What was done, step by step (an empty list for nothing), the rate in `rate_unit`.
pub fn steps(l: &PreprocessLog, rate_unit: &str) -> Vec<String> {
    let mut parts = Vec::new();
    if let Some(s) = l.trim_start_s {
        parts.push(format!("first {} s trimmed", plain(s)));
    }
    if let Some(s) = l.trim_end_s {
        parts.push(format!("last {} s trimmed", plain(s)));
    }
    if let Some(g) = &l.gaps {
        parts.push(match g.mode {
            GapMode::Fill => format!(
                "{} gaps filled ({} samples interpolated)",
                g.count, g.filled
            ),
            GapMode::Split => format!(
                "{} gaps ({} samples missing): {} segments pooled{}",
                g.count,
                g.missing,
                g.segments,
                if g.dropped > 0 {
                    format!(", {} differences across a gap left out", g.dropped)
                } else {
                    String::new()
                }
            ),
        });
    }
    if let Some(o) = &l.outliers {
        let first: Vec<String> = o.positions.iter().take(5).map(usize::to_string).collect();
        let at = if first.is_empty() {
            String::new()
        } else {
            let more = if o.count > 5 { ", ..." } else { "" };
            format!(" (samples {}{more})", first.join(", "))
        };
        parts.push(match o.segments {
            _ if o.count == 0 => "no outliers found".to_owned(),
            Some(s) => format!(
                "{} outliers left out{at}, the run split there ({s} segments in all)",
                o.count
            ),
            None => format!("{} outliers replaced{at}", o.count),
        });
        // Above 1 % of the samples: contamination, said wherever the log is.
        if let Some(w) = o.warning() {
            parts.push(format!("WARNING: {w}"));
        }
    }
    if let Some(t) = &l.temperature {
        parts.push(temperature_text(t, rate_unit));
    }
    if let Some(d) = &l.detrend {
        let units = drift_units(rate_unit, d.coefficients.len());
        let c: Vec<String> = d
            .coefficients
            .iter()
            .zip(&units)
            .enumerate()
            .map(|(k, (c, u))| format!("c{k} = {c:.6e} {u}"))
            .collect();
        parts.push(format!(
            "{} drift removed ({}, t from the first sample kept; {DRIFT_NOTE})",
            d.kind,
            c.join(", ")
        ));
    }
    if let Some(a) = l.average {
        parts.push(format!(
            "averaged by {} (dt {} s, {} samples dropped)",
            a.factor,
            plain(a.dt_s),
            a.dropped
        ));
    }
    parts
}

/// The steps in one line (`;` between them).
pub fn line(l: &PreprocessLog, rate_unit: &str) -> String {
    steps(l, rate_unit).join("; ")
}

/// A line per run and channel that was preprocessed, for the head of a unit's tables:
/// `run a.csv, gx: first 1200 s trimmed; ...` (`curves[run][channel]`).
pub fn unit_lines(
    unit: &allan_core::unit::UnitSpec,
    curves: &[Vec<impl std::borrow::Borrow<allan_core::AllanVariance>>],
) -> Vec<String> {
    let mut out = Vec::new();
    for (run, row) in curves.iter().enumerate() {
        let file = run_file(unit, run);
        for (channel, curve) in row.iter().enumerate() {
            let Some(log) = &curve.borrow().preprocess else {
                continue;
            };
            let Some(spec) = unit.channels.get(channel) else {
                continue;
            };
            let text = line(log, &spec.unit.label);
            if !text.is_empty() {
                out.push(format!("preprocess {file}, {}: {text}", spec.name));
            }
        }
    }
    out
}

/// The file name of run `run` of `unit` (`run N` where it has none).
fn run_file(unit: &allan_core::unit::UnitSpec, run: usize) -> String {
    unit.runs.get(run).and_then(|p| p.file_name()).map_or_else(
        || format!("run {}", run + 1),
        |f| f.to_string_lossy().into_owned(),
    )
}

/// Whether the rate analysed (after its steps) is stationary, its two halves compared
/// point by point (`checks[run][channel]`): a line for each run and channel whose halves
/// differ or could not be compared, and one for all the others.
pub fn stationarity_lines(
    unit: &allan_core::unit::UnitSpec,
    checks: &[Vec<Option<allan_core::report::Stationarity>>],
) -> Vec<String> {
    use allan_core::report::Stationarity;
    let (mut out, mut agree, mut total) = (Vec::new(), 0, 0);
    for (run, row) in checks.iter().enumerate() {
        let file = run_file(unit, run);
        for (check, spec) in row.iter().zip(&unit.channels) {
            let Some(check) = check else {
                continue;
            };
            total += 1;
            let text = match check {
                Stationarity::Halves(h) if h.differing().next().is_none() => {
                    agree += 1;
                    continue;
                }
                Stationarity::Halves(h) => h.verdict(),
                Stationarity::Failed(e) => format!("halves not compared: {e}"),
            };
            out.push(format!("stationarity {file}, {}: {text}", spec.name));
        }
    }
    if agree > 0 {
        let which = if agree == total {
            match total {
                1 => "the curve".to_owned(),
                _ => format!("every run's channels ({total} curves)"),
            }
        } else {
            match agree {
                1 => "the other curve".to_owned(),
                _ => format!("the other {agree} curves"),
            }
        };
        out.push(format!(
            "stationarity, {which}: the two halves agree at every tau (within {} standard errors)",
            allan_core::dynamic::Halves::LIMIT
        ));
    }
    out
}
