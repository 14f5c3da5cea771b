//! What produced an export's numbers, described once and rendered by every exporter (report
//! tables, curve data, figures, the HTML report, IMU configs, the command line's `report`):
//! the files read and their SHA-256, the sample interval and where it came from, the
//! estimator and grid, every preprocessing step with its log, the fit (methods, terms,
//! bound, tau range, band-limited points) with the points each fit left out, and the
//! bootstrap. An exporter cannot forget a part: it renders [`Provenance::lines`] whole (or
//! [`Provenance::caption`], its one-line digest, under a figure).

use std::borrow::Borrow;
use std::path::PathBuf;

use allan_core::AllanVariance;
use allan_core::AnalysisOptions;
use allan_core::fit::{Fit, FitMethod, FitOptions, LeftOut as Why, left_out};
use allan_core::report::Report;
use allan_core::unit::UnitSpec;

use super::html::RunFile;
use super::preprocess::plain_digits;

/// Where the runs' sample interval came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntervalSource {
    /// The unit file's `dt`.
    UnitFile,
    /// Each run's time column (else, for a run without one, `fallback_s`).
    TimeColumn { fallback_s: Option<f64> },
    /// Typed in the import dialog (as an interval or a rate).
    Typed,
    /// The window's default for files without a time column, confirmed in the import dialog.
    WindowDefault,
    /// The messages' header stamps of a ROS bag.
    BagStamps,
}

impl IntervalSource {
    /// Where a unit spec's interval comes from, as far as the spec says (a unit file's
    /// `dt`, else the time columns; bags from their stamps).
    pub fn of_unit(unit: &UnitSpec) -> Self {
        if unit.runs.iter().any(|p| allan_core::load::bag::is_bag(p)) {
            Self::BagStamps
        } else if unit.dt_s.is_some() {
            Self::UnitFile
        } else {
            Self::TimeColumn {
                fallback_s: unit.fallback_dt_s,
            }
        }
    }

    fn text(self) -> String {
        match self {
            Self::UnitFile => "given in the unit file".into(),
            Self::TimeColumn { fallback_s: None } => "from each run's time column".into(),
            Self::TimeColumn {
                fallback_s: Some(d),
            } => format!("from each run's time column, else the default {d} s"),
            Self::Typed => "typed in the import dialog".into(),
            Self::WindowDefault => {
                "the window's default for files without a time column, confirmed in the import dialog"
                    .into()
            }
            Self::BagStamps => "from the messages' header stamps".into(),
        }
    }
}

/// Everything that produced an export's numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// The files read (each run's, then the unit file where there is one).
    pub files: Vec<PathBuf>,
    pub interval: IntervalSource,
    /// Each run's sample interval (s), as its curves were analysed with.
    pub dt_s: Vec<f64>,
    pub analysis: AnalysisOptions,
    pub fit: FitOptions,
    /// The methods the numbers are of (the chosen one first).
    pub methods: Vec<FitMethod>,
    /// Bootstrap refits per fit (0: none).
    pub bootstrap: usize,
    /// Every preprocessing step applied, with its log (a line per run and channel).
    pub steps: Vec<String>,
    /// The points each fit left out ([`points_lines`]).
    pub points: Vec<String>,
    /// What this export adds (e.g. which fits an IMU config took).
    pub notes: Vec<String>,
    /// When the files were read for these numbers (a file changed since is said to be).
    pub read_at: Option<std::time::SystemTime>,
}

impl Provenance {
    /// The description of `report` (its curves `curves[run][channel]`): the files are the
    /// unit's runs and unit file, the interval as the unit says (`interval` overrides it,
    /// e.g. typed in the import dialog), the steps of every curve's log.
    pub fn of_report<C: Borrow<AllanVariance>>(
        report: &Report,
        curves: &[Vec<C>],
        analysis: AnalysisOptions,
        fit: FitOptions,
        bootstrap: usize,
        interval: Option<IntervalSource>,
    ) -> Self {
        let unit = &report.unit;
        let mut files = unit.runs.clone();
        if unit.path.extension().is_some_and(|e| e == "toml") {
            files.push(unit.path.clone());
        }
        Self {
            files,
            interval: interval.unwrap_or_else(|| IntervalSource::of_unit(unit)),
            dt_s: report.dt_s.clone(),
            analysis,
            fit,
            methods: report.methods.clone(),
            bootstrap,
            steps: steps_lines(unit, curves),
            points: points_lines(report, curves, &fit),
            notes: bias_lines(unit),
            read_at: None,
        }
    }

    /// The sample interval line: the values and where they came from.
    pub fn interval_line(&self) -> String {
        // To 12 digits: a median step of a time column carries its text's rounding.
        let mut values: Vec<String> = self
            .dt_s
            .iter()
            .map(|dt| format!("{} s", plain_digits(*dt, 12)))
            .collect();
        values.dedup();
        format!(
            "sample interval {}, {}",
            values.join(", "),
            self.interval.text()
        )
    }

    /// The analysis, fit and bootstrap lines (no file is read).
    pub fn settings_lines(&self) -> Vec<String> {
        let a = &self.analysis;
        let f = &self.fit;
        let methods: Vec<&str> = self.methods.iter().map(|m| m.label()).collect();
        let range = f.tau_range.map_or("all taus".to_owned(), |(lo, hi)| {
            format!("tau {lo} .. {hi} s")
        });
        let band = if f.skip_band_limited {
            "band-limited points left out"
        } else {
            "band-limited points included"
        };
        vec![
            format!(
                "estimator {}, tau grid {}, intervals at {}",
                a.estimator,
                a.grid,
                a.confidence
                    .map_or("none".to_owned(), |c| format!("{:.2} %", 100.0 * c))
            ),
            format!(
                "fits {}, terms {}, {}, {range}, {band}",
                methods.join(" and "),
                f.terms,
                bound_text(a.estimator, f.max_error)
            ),
            format!("bootstrap {} refits per fit", self.bootstrap),
        ]
    }

    /// Every line, the files read and hashed (an error names the file that could not be).
    pub fn lines(&self) -> Result<Vec<String>, String> {
        let mut out = vec![format!("Allan Studio {}", env!("CARGO_PKG_VERSION"))];
        for p in self.files.iter().flat_map(|p| files_of(p)) {
            let f = RunFile::read(&p).map_err(|e| format!("{}: {e}", p.display()))?;
            let modified = std::fs::metadata(&p).and_then(|m| m.modified()).ok();
            let changed = match (modified, self.read_at) {
                (Some(m), Some(r)) if m > r => {
                    ": CHANGED since it was read for these numbers (a recording still written?); the size and hash are of the file now"
                }
                _ => "",
            };
            out.push(format!(
                "file {}, {} bytes, SHA-256 {}{changed}",
                p.display(),
                f.bytes,
                f.sha256
            ));
        }
        out.push(self.interval_line());
        out.extend(self.settings_lines());
        if self.steps.is_empty() {
            out.push("preprocess: none".into());
        }
        out.extend(self.steps.iter().cloned());
        out.extend(self.points.iter().cloned());
        out.extend(self.notes.iter().cloned());
        Ok(out)
    }

    /// [`Self::caption`] with the files read: each one's name and the start of its
    /// SHA-256 (a PNG has no room for more, and no metadata).
    pub fn caption_with_files(&self) -> Result<String, String> {
        let mut files = Vec::new();
        for p in self.files.iter().flat_map(|p| files_of(p)) {
            let f = RunFile::read(&p).map_err(|e| format!("{}: {e}", p.display()))?;
            let name = p.file_name().map_or_else(
                || p.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            files.push(format!("{name} (SHA-256 {}…)", &f.sha256[..12]));
        }
        Ok(format!("{} · files {}", self.caption(), files.join(", ")))
    }

    /// One line for under a figure: the estimator, the fit, the steps (counted) and the
    /// band-limited points.
    pub fn caption(&self) -> String {
        let f = &self.fit;
        let methods: Vec<&str> = self.methods.iter().map(|m| m.label()).collect();
        let mut parts = vec![
            format!("Allan Studio {}", env!("CARGO_PKG_VERSION")),
            format!("{}, {} grid", self.analysis.estimator, self.analysis.grid),
            self.interval_line(),
            format!(
                "{} fit of {}, {}{}",
                methods.join("/"),
                f.terms,
                bound_text(self.analysis.estimator, f.max_error),
                f.tau_range
                    .map_or(String::new(), |(lo, hi)| format!(", tau {lo} .. {hi} s"))
            ),
            if f.skip_band_limited {
                "band-limited points left out".to_owned()
            } else {
                "band-limited points included".to_owned()
            },
        ];
        // Every step with its counts (at most six curves' worth: a caption stays a caption).
        if self.steps.is_empty() {
            parts.push("no preprocessing".to_owned());
        }
        parts.extend(self.steps.iter().take(CAPTION_STEPS).cloned());
        if self.steps.len() > CAPTION_STEPS {
            parts.push(format!(
                "and {} more curves preprocessed",
                self.steps.len() - CAPTION_STEPS
            ));
        }
        parts.join(" · ")
    }
}

/// The files `path` stands for: itself, or for a directory (a ROS 2 bag, an MCAP folder)
/// the files in it, sorted.
fn files_of(path: &std::path::Path) -> Vec<PathBuf> {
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
const CAPTION_STEPS: usize = 6;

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
fn bias_lines(unit: &UnitSpec) -> Vec<String> {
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
fn bound_text(estimator: allan_core::Estimator, max_error: f64) -> String {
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
fn steps_lines<C: Borrow<AllanVariance>>(unit: &UnitSpec, curves: &[Vec<C>]) -> Vec<String> {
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
    out.extend(super::preprocess::unit_lines(unit, curves));
    out
}
