//! `allan_studio`: the Allan Studio engine as a Python module (PyO3, stable ABI).
//!
//! The variance curve of NumPy samples and its fit ([`curve`]), whole files analysed as
//! `allan-studio analyze` and `spectrum` do, their samples read ([`files`]), and record
//! lengths planned ([`plan`]). The computations run with the GIL released. Arguments that
//! are not understood raise `ValueError`; a file that cannot be read or analysed raises
//! [`errors::DataError`] (an `OSError`) with the engine's message, which names the file
//! and the line, topic or column.

mod args;
mod curve;
mod errors;
mod files;
mod plan;

use pyo3::prelude::*;

#[pymodule]
fn allan_studio(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DataError", m.py().get_type::<errors::DataError>())?;
    m.add_class::<curve::AllanCurve>()?;
    m.add_class::<files::Recording>()?;
    m.add_function(wrap_pyfunction!(curve::allan_variance, m)?)?;
    m.add_function(wrap_pyfunction!(curve::fit, m)?)?;
    m.add_function(wrap_pyfunction!(files::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(files::spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(files::read, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    Ok(())
}
