//! The module's exceptions: `ValueError` for arguments, [`DataError`] for files.

use allan_cli::files::{Note, Severity};
use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    allan_studio,
    DataError,
    PyOSError,
    "A file that cannot be read or analysed. The message is the engine's: it names the file and the line, topic or column, and what is wrong."
);

pyo3::create_exception!(
    allan_studio,
    AnalysisWarning,
    pyo3::exceptions::PyUserWarning,
    "A doubt about a result: a fit that misses its points, fewer points than terms, samples read as increments because no input was given."
);

/// The notes of an analysis in Python: the doubts (warnings) as [`AnalysisWarning`]s, the
/// rest (what was read and done) to the `allan_studio` logger at INFO level.
pub fn emit_notes(py: Python<'_>, notes: Vec<Note>) -> PyResult<()> {
    if notes.is_empty() {
        return Ok(());
    }
    let warnings = py.import("warnings")?;
    let logger = py
        .import("logging")?
        .call_method1("getLogger", ("allan_studio",))?;
    let category = py.get_type::<AnalysisWarning>();
    for note in notes {
        match note.severity {
            Severity::Warning => {
                let kwargs = pyo3::types::PyDict::new(py);
                kwargs.set_item("stacklevel", 1)?;
                warnings.call_method("warn", (note.text, &category), Some(&kwargs))?;
            }
            Severity::Info => {
                logger.call_method1("info", (note.text,))?;
            }
        }
    }
    Ok(())
}

/// An argument that is not understood (its message says which and what it accepts).
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A file that cannot be read or analysed: the error with those of its causes that it
/// does not already say; `errno` when the system refused (and `strerror`, the message),
/// `path` the file when the reader knows it (None otherwise).
#[allow(clippy::needless_pass_by_value)] // used as `map_err(data_error)`
pub fn data_error(e: anyhow::Error) -> PyErr {
    let mut message = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if !message.contains(&text) {
            if !message.is_empty() {
                message.push_str(": ");
            }
            message.push_str(&text);
        }
    }
    let err = DataError::new_err(message.clone());
    let code = e
        .chain()
        .find_map(|c| c.downcast_ref::<std::io::Error>())
        .and_then(std::io::Error::raw_os_error);
    let path = e
        .chain()
        .find_map(|c| c.downcast_ref::<allan_core::load::LoadError>())
        .map(|l| l.path().display().to_string());
    // `filename` is left unset: OSError would print it again after the message, which
    // names the file already; `path` holds it.
    Python::attach(|py| {
        let value = err.value(py);
        if let Some(code) = code {
            let _ = value.setattr("errno", code);
            let _ = value.setattr("strerror", &message);
        }
        let _ = value.setattr("path", path);
    });
    err
}

/// A Python object parsed into `T` by the engine's `FromStr`, a `ValueError` naming
/// `what` otherwise.
pub fn parse<T: std::str::FromStr>(what: &str, text: &str) -> PyResult<T>
where
    T::Err: std::fmt::Display,
{
    text.parse::<T>()
        .map_err(|e| PyValueError::new_err(format!("{what}={text:?}: {e}")))
}

/// Text as a JSON document becomes Python objects (floats bit for bit: JSON numbers
/// are written shortest round-trip, and Python reads them back to the same double).
pub fn from_json<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}
