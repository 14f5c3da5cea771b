//! `allan_studio`: the Allan Studio engine as a Python module (PyO3, stable ABI).
//!
//! The variance curve of NumPy samples and its fit ([`curve`]), whole files analysed as
//! `allan-studio analyze` and `spectrum` do, their samples read ([`files`]), and record
//! lengths planned ([`plan`]), a unit's report and figure ([`report`]). The computations run with the GIL released. Arguments that
//! are not understood raise `ValueError`; a file that cannot be read or analysed raises
//! [`errors::DataError`] (an `OSError`) with the engine's message, which names the file
//! and the line, topic or column.

mod args;
mod curve;
mod errors;
mod files;
mod notebook;
mod plan;
mod report;

use pyo3::prelude::*;

/// Allan-variance noise analysis of gyros and accelerometers: the Allan Studio engine.
///
/// allan_variance(x, dt, ...) and fit(curve, ...) on NumPy arrays; analyze(path,
/// **options), spectrum(path, **options) and read(path, **options) of files with the
/// CLI's options as keywords; plan(dt, ...) of a record length; report(unit_file, ...) and
/// figure(unit_file, ...) of a unit. Bad arguments raise
/// ValueError, bad files DataError (an OSError); doubts about a result are
/// AnalysisWarning warnings, what was read and done goes to the 'allan_studio' logger.
#[pymodule]
fn allan_studio(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DataError", m.py().get_type::<errors::DataError>())?;
    m.add(
        "AnalysisWarning",
        m.py().get_type::<errors::AnalysisWarning>(),
    )?;
    m.add_class::<curve::AllanCurve>()?;
    m.add_class::<files::Recording>()?;
    m.add_function(wrap_pyfunction!(curve::allan_variance, m)?)?;
    m.add_function(wrap_pyfunction!(curve::fit, m)?)?;
    m.add_function(wrap_pyfunction!(files::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(files::spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(files::read, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(notebook::model, m)?)?;
    m.add_function(wrap_pyfunction!(report::report, m)?)?;
    m.add_function(wrap_pyfunction!(report::figure, m)?)?;
    Ok(())
}
