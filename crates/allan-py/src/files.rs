//! Files, as the CLI reads them: `analyze(path, **options)` and `spectrum(path,
//! **options)` give the channels of `allan-studio analyze|spectrum --format json`;
//! `read(path, **options)` gives the samples the analysis would start from.

use std::path::Path;

use allan_cli::args::input_format;
use allan_cli::files::analyze_paths;
use allan_cli::files::{FileError, Settings};
use allan_core::load::{Table, load, sample_interval};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use allan_cli::notes::Note;

use crate::args::{paths, settings};
use crate::errors::{data_error, to_python, value_error};

/// The notes of an analysis, gathered on the engine's threads, said once the GIL is back.
#[derive(Default)]
struct Notes(std::sync::Mutex<Vec<Note>>);

impl Notes {
    fn sink(&self) -> impl Fn(Note) + Sync + '_ {
        |note| {
            self.0
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .push(note);
        }
    }

    /// The notes as warnings and log lines, with a warning first when text or binary
    /// files were read as increments only because no `input` was given.
    fn emit(
        self,
        py: Python<'_>,
        options: Option<&Bound<'_, PyDict>>,
        files: &[std::path::PathBuf],
    ) -> PyResult<()> {
        let mut notes = self
            .0
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let given = options.is_some_and(|o| o.contains("input").unwrap_or(false));
        if !given && files.iter().any(|f| !allan_core::load::bag::is_bag(f)) {
            notes.insert(0, crate::errors::default_input_note());
        }
        crate::errors::emit_notes(py, notes)
    }
}

/// The Python error of an analysis of files: the options (checked before, so rare) a
/// `ValueError`, a file a `DataError`.
fn analyze_error(e: &allan_cli::analyze::AnalyzeError) -> PyErr {
    match e {
        allan_cli::analyze::AnalyzeError::Settings(e) => value_error(e),
        allan_cli::analyze::AnalyzeError::File(e) => data_error(e),
    }
}

/// Every channel of the files at `path` (one or a list), analysed and fitted as
/// `allan-studio analyze` does with the same options: the list `channels` of its
/// `--format json` document, bit for bit.
///
/// Options are the CLI's as keywords: dt=0.004 is --dt 0.004, tau_min=1.0 --tau-min 1,
/// True a flag (ignore_gaps=True), a list a comma list (`columns=['gx', 'gy']`); the
/// preprocessing steps too (trim_start='10min', outliers='mad:6', detrend='linear').
/// Raises ValueError for options, DataError (an OSError) for files.
#[pyfunction]
#[pyo3(signature = (path, **options))]
pub fn analyze<'py>(
    py: Python<'py>,
    path: &Bound<'py, PyAny>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let files = paths(path)?;
    let settings = settings("analyze", &files, options, None)?;
    let notes = Notes::default();
    let results = py.detach(|| analyze_paths(&files, &settings, false, &notes.sink()));
    notes.emit(py, options, &files)?;
    let results = results.map_err(|e| data_error(&e))?;
    let value = allan_cli::analyze_json::channels_value(&results).map_err(value_error)?;
    to_python(py, &value)
}

/// The Welch PSD of each channel's rate with its white level, as `allan-studio spectrum`
/// gives them with the same options: the list `channels` of its JSON document.
#[pyfunction]
#[pyo3(signature = (path, **options))]
pub fn spectrum<'py>(
    py: Python<'py>,
    path: &Bound<'py, PyAny>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let files = paths(path)?;
    let settings = settings("spectrum", &files, options, None)?;
    let notes = Notes::default();
    let value = py.detach(|| allan_cli::spectrum::channels_value(&files, &settings, &notes.sink()));
    notes.emit(py, options, &files)?;
    let value = value.map_err(|e| match e {
        allan_cli::spectrum::SpectrumDocError::Analyze(e) => analyze_error(&e),
        e => value_error(e),
    })?;
    to_python(py, &value)
}

/// The keywords of `read`: how a file is read, not how it is analysed.
const READ_OPTIONS: [&str; 11] = [
    "columns",
    "dt",
    "time_column",
    "temperature_column",
    "delimiter",
    "decimal_comma",
    "no_header",
    "ignore_gaps",
    "max_line_bytes",
    "binary",
    "topic",
];

/// The samples of one file, as the analysis starts from them (before any scale factor or
/// preprocessing).
#[pyclass(frozen, module = "allan_studio")]
pub struct Recording {
    #[pyo3(get)]
    file: String,
    /// Sample interval (s): given, else from the time column or the bag's stamps.
    #[pyo3(get)]
    dt: f64,
    /// Channel names in file order.
    #[pyo3(get)]
    names: Vec<String>,
    /// name -> float64 array of the samples.
    #[pyo3(get)]
    channels: Py<PyDict>,
    /// name -> unit, for ROS bags (rad/s, m/s^2); empty for other files.
    #[pyo3(get)]
    units: Py<PyDict>,
    /// The temperature column, when the file has one.
    #[pyo3(get)]
    temperature: Option<Py<PyArray1<f64>>>,
    #[pyo3(get)]
    time_column: Option<String>,
    /// The bag topic read.
    #[pyo3(get)]
    topic: Option<String>,
    /// Gaps read on over (`ignore_gaps`): (row before which samples are missing, count).
    #[pyo3(get)]
    gaps: Vec<(usize, usize)>,
    /// What was noticed and worked around while reading (a bag's repeated stamps, ...).
    #[pyo3(get)]
    notes: Vec<String>,
}

#[pymethods]
impl Recording {
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        self.channels.bind(py).as_any().get_item(name)
    }
    fn __len__(&self) -> usize {
        self.names.len()
    }
    fn __repr__(&self, py: Python<'_>) -> String {
        let samples = self
            .names
            .first()
            .and_then(|n| self.channels.bind(py).get_item(n).ok().flatten())
            .and_then(|a| a.len().ok())
            .unwrap_or(0);
        format!(
            "Recording({:?}, {} channels x {samples} samples, dt={} s)",
            self.file,
            self.names.len(),
            self.dt
        )
    }
}

/// Reads one file as the CLI does (ROS bag, raw binary or text) and its sample interval.
fn read_table(path: &Path, settings: &Settings) -> Result<(Table, f64), FileError> {
    let read = &settings.read;
    let format = input_format(path, read.topic.as_deref(), read.binary)?;
    let table = load(path, &format, &settings.text, &read.columns, None)?;
    let (dt, _) = sample_interval(read.dt_s, &table, None)?;
    Ok((table, dt))
}

/// The samples of the file at `path` as NumPy float64 arrays, with their interval (s)
/// and names, read as `analyze` reads them: text, raw binary (binary='i32le:8:0') or a
/// ROS bag (gyro_* in rad/s, accel_* in m/s^2; topic=...). Options: columns, dt,
/// time_column, temperature_column, delimiter, decimal_comma, no_header, ignore_gaps,
/// max_line_bytes, binary, topic. Raises ValueError, DataError.
#[pyfunction]
#[pyo3(signature = (path, **options))]
pub fn read<'py>(
    py: Python<'py>,
    path: &Bound<'py, PyAny>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Recording> {
    let files = paths(path)?;
    let [file] = files.as_slice() else {
        return Err(crate::errors::value_error("read(): one file at a time"));
    };
    let settings = settings("read", &files, options, Some(&READ_OPTIONS))?;
    let (table, dt) = py
        .detach(|| read_table(file, &settings))
        .map_err(|e| data_error(&e))?;
    let bag = table.topic.is_some();
    let channels = PyDict::new(py);
    let units = PyDict::new(py);
    let mut names = Vec::new();
    for c in table.columns {
        if bag {
            units.set_item(&c.name, allan_cli::files::bag_unit(&c.name))?;
        }
        channels.set_item(&c.name, PyArray1::from_vec(py, c.values))?;
        names.push(c.name);
    }
    Ok(Recording {
        file: file.display().to_string(),
        dt,
        names,
        channels: channels.unbind(),
        units: units.unbind(),
        temperature: table
            .temperature
            .map(|t| PyArray1::from_vec(py, t.values).unbind()),
        time_column: table.time_column,
        topic: table.topic,
        gaps: table.gaps.iter().map(|g| (g.row, g.missing)).collect(),
        notes: table.notes,
    })
}
