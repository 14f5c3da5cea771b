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
use allan_core::fit::{FitMethod, FitOptions};
use allan_core::report::Report;
use allan_core::unit::UnitSpec;

mod parts;

pub use parts::points_lines;
use parts::{CAPTION_STEPS, bias_lines, bound_text, files_of, steps_lines};

use crate::html::{ReadError, RunFile};
use crate::preprocess_text::plain_digits;

/// Where the runs' sample interval came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IntervalSource {
    /// The unit file's `dt`.
    UnitFile,
    /// Each run's time column (else, for a run without one, `fallback_s`).
    TimeColumn {
        /// The interval (s) of a run without a time column; `None`: no fallback.
        fallback_s: Option<f64>,
    },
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
        // A given interval wins over a bag's stamps, as `sample_interval` has it.
        if unit.dt_s.is_some() {
            Self::UnitFile
        } else if unit.runs.iter().any(|p| allan_core::load::bag::is_bag(p)) {
            Self::BagStamps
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
    /// Where the sample intervals came from.
    pub interval: IntervalSource,
    /// Each run's sample interval (s), as its curves were analysed with.
    pub dt_s: Vec<f64>,
    /// The estimator, tau grid and confidence level of the curves.
    pub analysis: AnalysisOptions,
    /// The fit options (terms, reliability bound, tau range, band-limited points).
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
    pub fn lines(&self) -> Result<Vec<String>, ReadError> {
        let mut out = vec![format!("Allan Studio {}", env!("CARGO_PKG_VERSION"))];
        for p in self.files.iter().flat_map(|p| files_of(p)) {
            let f = RunFile::read(&p)?;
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
    pub fn caption_with_files(&self) -> Result<String, ReadError> {
        let mut files = Vec::new();
        for p in self.files.iter().flat_map(|p| files_of(p)) {
            let f = RunFile::read(&p)?;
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

#[cfg(test)]
mod tests {
    use super::IntervalSource;

    /// The loader takes a given interval before a bag's stamps (`sample_interval`): the
    /// provenance says the same.
    #[test]
    fn a_given_interval_is_named_before_a_bags_stamps() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../sample_data/bins/unit.toml");
        let mut unit = allan_core::unit::read_unit(&path).unwrap();
        unit.runs = vec!["flight.bag".into()];
        unit.dt_s = Some(0.005);
        assert_eq!(IntervalSource::of_unit(&unit), IntervalSource::UnitFile);
        unit.dt_s = None;
        assert_eq!(IntervalSource::of_unit(&unit), IntervalSource::BagStamps);
    }
}
