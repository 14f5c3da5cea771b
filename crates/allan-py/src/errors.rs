//! The module's exceptions: `ValueError` for arguments, [`DataError`] for files.

use std::path::Path;

use allan_cli::files::FileError;
use allan_cli::notes::{Note, Severity};
use allan_core::load::LoadError;
use allan_core::prepare::ReportError;
use allan_core::unit::UnitError;
use allan_report::unit_report::UnitReportError;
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

/// The warning of samples read as [`allan_core::SampleKind::default`] (increments) because
/// no `input` was given.
pub fn default_input_note() -> Note {
    Note::warning(format!(
        "no input given: the samples are read as {} (u per sample), the default of the CLI and unit files; give input='rate' for rates (u/s) or input='angle'",
        allan_core::SampleKind::default()
    ))
}

/// An argument that is not understood (its message says which and what it accepts).
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// An engine error about a file: which file, and the system's error number when the
/// system refused it.
pub trait Fault: std::error::Error + 'static {
    /// The file the error is about, when it is known.
    fn file(&self) -> Option<&Path>;
    /// The operating system's error number (`errno`), when the system refused the file.
    fn os_error(&self) -> Option<i32>;
}

fn load_os_error(e: &LoadError) -> Option<i32> {
    match e {
        LoadError::Io { source, .. } => source.raw_os_error(),
        _ => None,
    }
}

impl Fault for LoadError {
    fn file(&self) -> Option<&Path> {
        Some(self.path())
    }
    fn os_error(&self) -> Option<i32> {
        load_os_error(self)
    }
}

impl Fault for FileError {
    fn file(&self) -> Option<&Path> {
        Some(self.path())
    }
    fn os_error(&self) -> Option<i32> {
        self.os_error()
    }
}

impl Fault for UnitError {
    fn file(&self) -> Option<&Path> {
        Some(self.path())
    }
    fn os_error(&self) -> Option<i32> {
        match self {
            Self::Read(e) => load_os_error(e),
            _ => None,
        }
    }
}

impl Fault for UnitReportError {
    fn file(&self) -> Option<&Path> {
        match self {
            Self::Analysis(ReportError::Load(e)) => Some(e.path()),
            Self::Read(e) => Some(&e.path),
            _ => None,
        }
    }
    fn os_error(&self) -> Option<i32> {
        match self {
            Self::Analysis(ReportError::Load(e)) => load_os_error(e),
            Self::Read(e) => e.source.raw_os_error(),
            _ => None,
        }
    }
}

/// A file that cannot be read or analysed, raised as [`DataError`]: the error with those
/// of its causes that it does not already say; `errno` when the system refused (and
/// `strerror`, the message), `path` the file when the reader knows it (None otherwise).
pub fn data_error(e: &dyn Fault) -> PyErr {
    let message = allan_cli::notes::error_text(e);
    let err = DataError::new_err(message.clone());
    let code = e.os_error();
    let path = e.file().map(|p| p.display().to_string());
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

/// The engine's JSON value as Python objects: dicts, lists, str, bool, None, int and float
/// (the same double, no text between).
pub fn to_python<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_bound_py_any(py)?,
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_bound_py_any(py)?
            } else if let Some(u) = n.as_u64() {
                u.into_bound_py_any(py)?
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py)?
            }
        }
        Value::String(s) => s.into_bound_py_any(py)?,
        Value::Array(items) => {
            let list = pyo3::types::PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = pyo3::types::PyDict::new(py);
            for (k, item) in map {
                dict.set_item(k, to_python(py, item)?)?;
            }
            dict.into_any()
        }
    })
}
