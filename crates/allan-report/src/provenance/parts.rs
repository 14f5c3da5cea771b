//! The parts of a provenance that are read off the unit and its fits: the files a path
//! stands for, the steps in force, the points each fit left out and why, what B limits were
//! judged against, the bound in words.

use std::borrow::Borrow;
use std::path::PathBuf;

use allan_core::AllanVariance;
use allan_core::fit::{Fit, FitOptions, LeftOut as Why, left_out};
use allan_core::report::Report;
use allan_core::unit::UnitSpec;

use crate::preprocess_text::plain_digits;

/// The files `path` stands for: itself, or for a directory (a ROS 2 bag, an MCAP folder)
/// the files in it, sorted.
pub(super) fn files_of(path: &std::path::Path) -> Vec<PathBuf> {
    if !path.is_dir() {
        return vec![path.to_path_buf()];
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map(|d| {
            d.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.is_file())
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}

/// The steps' lines a figure's caption gives whole.
pub(super) const CAPTION_STEPS: usize = 6;

/// Why a fit did not use its points, counted.
#[derive(Debug, Clone, Default, PartialEq)]
struct LeftOut {
    used: usize,
    all: usize,
    /// Beyond the eq. (1) bound: count, and the shortest such tau (s).
    bound: Vec<f64>,
    /// Outside the tau range.
    range: usize,
    /// Band-limited: their taus (s).
    band: Vec<f64>,
    /// A variance of zero or not finite.
    empty: usize,
}

impl LeftOut {
    fn of(curve: &AllanVariance, fit: &Fit, options: &FitOptions) -> Self {
        let mut out = Self {
            all: curve.points.len(),
            ..Self::default()
        };
        for (p, why) in curve.points.iter().zip(left_out(curve, fit, options)) {
            match why {
                None => out.used += 1,
                Some(Why::Empty) => out.empty += 1,
                Some(Why::BeyondBound) => out.bound.push(p.tau_s),
                Some(Why::OutsideRange) => out.range += 1,
                Some(Why::BandLimited) => out.band.push(p.tau_s),
            }
        }
        out
    }

    fn text(&self) -> String {
        let taus = |t: &[f64]| {
            t.iter()
                .map(|x| plain_digits(*x, 4))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut why = Vec::new();
        if !self.band.is_empty() {
            why.push(format!(
                "{} band-limited (tau {} s)",
                self.band.len(),
                taus(&self.band)
            ));
        }
        if let Some(lo) = self.bound.iter().copied().reduce(f64::min) {
            why.push(format!(
                "{} beyond the reliability bound (tau from {} s)",
                self.bound.len(),
                plain_digits(lo, 4)
            ));
        }
        if self.range > 0 {
            why.push(format!("{} outside the tau range", self.range));
        }
        if self.empty > 0 {
            why.push(format!("{} of zero variance", self.empty));
        }
        let why = if why.is_empty() {
            "none left out".to_owned()
        } else {
            format!("left out {}", why.join(", "))
        };
        format!("{} of {} points used; {why}", self.used, self.all)
    }
}

/// A line for each way the fits of `report` used their points, with the curves and methods
/// it holds for (`curves[run][channel]`): `fit points, MPO and LS of every curve: 17 of 21
/// points used; left out 1 band-limited (tau 0.004 s), 3 beyond the reliability bound (tau from
/// 655.4 s)`.
pub fn points_lines<C: Borrow<AllanVariance>>(
    report: &Report,
    curves: &[Vec<C>],
    fit: &FitOptions,
) -> Vec<String> {
    let mut groups: Vec<(String, Vec<String>)> = Vec::new();
    let mut count = 0;
    for (run, row) in report.fits.iter().enumerate() {
        for (channel, methods) in row.iter().enumerate() {
            let Some(curve) = curves.get(run).and_then(|r| r.get(channel)) else {
                continue;
            };
            count += 1;
            let run_name = crate::figure::run_label(&report.unit.runs[run], run);
            let name = &report.unit.channels[channel].name;
            for (m, rf) in methods.iter().enumerate() {
                let method = report.methods.get(m).map_or("", |m| m.label());
                let text = LeftOut::of(curve.borrow(), &rf.fit, fit).text();
                let who = format!("{method} of {run_name} {name}");
                match groups.iter_mut().find(|(t, _)| *t == text) {
                    Some((_, whos)) => whos.push(who),
                    None => groups.push((text, vec![who])),
                }
            }
        }
    }
    let fits = count * report.methods.len();
    groups
        .into_iter()
        .map(|(text, whos)| {
            let who = if whos.len() == fits && fits > 1 {
                format!("every fit ({fits})")
            } else {
                whos.join(", ")
            };
            format!("fit points, {who}: {text}")
        })
        .collect()
}

/// What the B limits of `unit` were judged against, a line per definition used.
pub(super) fn bias_lines(unit: &UnitSpec) -> Vec<String> {
    use allan_core::unit::BiasLimit;
    [
        (BiasLimit::Coefficient, "the fitted flicker coefficient B"),
        (
            BiasLimit::DeviationMinimum,
            "the Allan deviation's minimum (B from it)",
        ),
    ]
    .into_iter()
    .filter_map(|(definition, text)| {
        let names: Vec<&str> = unit
            .channels
            .iter()
            .filter(|c| c.limits[allan_core::Term::B.index()].is_some())
            .filter(|c| c.bias_limit == definition)
            .map(|c| c.name.as_str())
            .collect();
        (!names.is_empty()).then(|| format!("B limits judged against {text}: {}", names.join(", ")))
    })
    .collect()
}

/// The fits' reliability bound in words: eq. (1)'s relative error for the Allan family,
/// `1/sqrt(2 EDF)` for the total and Theo estimators (what the window calls the EDF bound).
pub(super) fn bound_text(estimator: allan_core::Estimator, max_error: f64) -> String {
    use allan_core::Estimator as E;
    let which = match estimator {
        E::Total | E::ModifiedTotal | E::HadamardTotal | E::Theo1 | E::TheoBr | E::TheoH => {
            "EDF bound 1/sqrt(2 EDF) <="
        }
        _ => "eq. (1) bound <=",
    };
    format!("{which} {} %", plain_digits(100.0 * max_error, 6))
}

/// The steps in force as set (the unit's, each run's own), then what each did to each
/// curve (its log).
pub(super) fn steps_lines<C: Borrow<AllanVariance>>(
    unit: &UnitSpec,
    curves: &[Vec<C>],
) -> Vec<String> {
    use allan_core::preprocess::StepsText;
    let mut out: Vec<String> = StepsText::of(&unit.preprocess)
        .map(|t| format!("preprocess steps of every run: {t}"))
        .into_iter()
        .collect();
    for (run, own) in unit.run_preprocess.iter().enumerate() {
        if let Some(t) = StepsText::of(own) {
            let name = crate::figure::run_label(&unit.runs[run], run);
            out.push(format!("preprocess steps of {name}: {t}"));
        }
    }
    out.extend(crate::preprocess_text::unit_lines(unit, curves));
    out
}
