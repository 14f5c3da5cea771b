//! The notes of an analysis: what was read and done, and what to doubt, with their weight,
//! and where they go (the CLI's standard error, Python's warnings and log).

/// How much a note weighs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    /// What was read and done (the CLI's standard error, Python's log).
    Info,
    /// A doubt about a result (the CLI's `warning: `, Python's `AnalysisWarning`).
    Warning,
}

/// A note of an analysis: what was worked around, or what to doubt.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Note {
    pub severity: Severity,
    pub text: String,
}

impl Note {
    pub fn info(text: String) -> Self {
        Self {
            severity: Severity::Info,
            text,
        }
    }

    pub fn warning(text: String) -> Self {
        Self {
            severity: Severity::Warning,
            text,
        }
    }
}

impl std::fmt::Display for Note {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.severity {
            Severity::Info => f.write_str(&self.text),
            Severity::Warning => write!(f, "warning: {}", self.text),
        }
    }
}

/// Where the notes of an analysis go: the CLI's standard error, or the Python module's
/// warnings and log. Called from the channels' threads.
pub type NoteSink<'a> = &'a (dyn Fn(Note) + Sync);

/// The CLI's [`NoteSink`]: each note on standard error after the program's name.
#[allow(clippy::needless_pass_by_value)] // a `NoteSink`
pub fn to_stderr(note: Note) {
    eprintln!("allan-studio: {note}");
}

/// What to say of a fit of the curve at `where_`: terms the estimator cannot give, a fit
/// that misses its points, fewer points than terms (these two are warnings).
pub fn fit_notes(
    where_: &str,
    curve: &allan_core::AllanVariance,
    fit: &allan_core::Fit,
) -> Vec<Note> {
    let mut notes = Vec::new();
    if !fit.not_estimable.is_empty() {
        notes.push(Note::info(format!(
            "{where_}: {} not estimable with {} (no coefficient given)",
            fit.not_estimable, curve.estimator
        )));
    }
    if fit.misses_points() {
        notes.push(Note::warning(format!(
            "{where_}: the {} fit misses its points (a point lies {:.1} standard errors from the fitted curve)",
            fit.method.label(),
            fit.misfit
        )));
    }
    let used = fit.used.iter().filter(|u| **u).count();
    if used < fit.terms.len() {
        notes.push(Note::warning(format!(
            "{where_}: the fit uses {used} points for {} terms; the data do not determine the coefficients",
            fit.terms.len()
        )));
    }
    notes
}

/// An error and each of its causes that its text does not already say, joined by `": "`
/// (the engine's errors say their cause; a context added at the edge does not): the CLI's
/// last line and Python's `DataError` message.
pub fn error_text(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = String::new();
    let mut cause = Some(e);
    while let Some(c) = cause {
        let line = c.to_string();
        if !text.contains(&line) {
            if !text.is_empty() {
                text.push_str(": ");
            }
            text.push_str(&line);
        }
        cause = c.source();
    }
    text
}
