//! The module's exceptions: `ValueError` for arguments, [`DataError`] for files.

use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    allan_studio,
    DataError,
    PyOSError,
    "A file that cannot be read or analysed. The message is the engine's: it names the file and the line, topic or column, and what is wrong."
);

/// An argument that is not understood (its message says which and what it accepts).
pub fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A file that cannot be read or analysed: the error with its causes, as the CLI prints it.
#[allow(clippy::needless_pass_by_value)] // used as `map_err(data_error)`
pub fn data_error(e: anyhow::Error) -> PyErr {
    DataError::new_err(format!("{e:#}"))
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
