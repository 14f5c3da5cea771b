//! Keyword arguments read into the typed settings every front end makes
//! (`allan_cli::files::Settings`): `analyze(path, tau_min=1.0, outliers="mad:6")` starts
//! from `Settings::default()` (the engine's defaults, which the CLI shows as its own),
//! sets each keyword's field with the engine's own parser of its value, and ends with
//! `Settings::checked`, as the CLI's arguments do. The keywords are the CLI's options'
//! names, so each means what its option means.

use std::path::PathBuf;

use allan_cli::files::{Settings, SettingsError};
use allan_core::TauGrid;
use allan_core::load::Delimiter;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};

use crate::errors::value_error;

/// Options of the CLI that a function call has no use for (it returns its result).
const NOT_HERE: [(&str, &str); 7] = [
    ("format", "the result is returned as Python objects"),
    ("output", "the result is returned, not written"),
    (
        "follow",
        "a recording in progress is followed by the CLI or the window",
    ),
    (
        "idle",
        "a recording in progress is followed by the CLI or the window",
    ),
    (
        "every",
        "a recording in progress is followed by the CLI or the window",
    ),
    (
        "target",
        "a recording in progress is followed by the CLI or the window",
    ),
    ("files", "the files are the first argument"),
];

/// One path (str, bytes or os.PathLike) as the OS spells it.
pub fn path_of(p: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    let os = p.py().import("os")?;
    os.call_method1("fsdecode", (p,))
        .and_then(|s| s.extract::<PathBuf>())
        .map_err(|_| {
            value_error(format!(
                "path: a str, bytes or os.PathLike, or a list of them, not {}",
                type_name(p)
            ))
        })
}

/// The paths of `path`: one path or a list (tuple) of them.
pub fn paths(path: &Bound<'_, PyAny>) -> PyResult<Vec<PathBuf>> {
    if path.is_instance_of::<PyList>() || path.is_instance_of::<PyTuple>() {
        let list: Vec<PathBuf> = path
            .try_iter()?
            .map(|p| path_of(&p?))
            .collect::<PyResult<_>>()?;
        if list.is_empty() {
            return Err(value_error("path: no file given"));
        }
        Ok(list)
    } else {
        Ok(vec![path_of(path)?])
    }
}

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string())
}

/// Whether `v` is a sequence of values (a list, a tuple or a one-dimensional array),
/// with its items.
fn items<'py>(v: &Bound<'py, PyAny>) -> PyResult<Option<Vec<Bound<'py, PyAny>>>> {
    let v = if v.hasattr("tolist")? && v.hasattr("ndim")? {
        if v.getattr("ndim")?.extract::<usize>()? != 1 {
            return Ok(None);
        }
        v.call_method0("tolist")?
    } else {
        v.clone()
    };
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        return Ok(Some(v.try_iter()?.collect::<PyResult<_>>()?));
    }
    Ok(None)
}

/// A bool, NumPy's included.
fn is_bool(v: &Bound<'_, PyAny>) -> bool {
    type_name(v) == "bool" || type_name(v) == "bool_"
}

/// A whole number (int, NumPy integers: anything with `__index__`), not a bool.
fn whole(v: &Bound<'_, PyAny>) -> PyResult<Option<i128>> {
    if is_bool(v) || !v.hasattr("__index__")? {
        return Ok(None);
    }
    Ok(Some(v.call_method0("__index__")?.extract::<i128>()?))
}

/// The averaging factors of a list `v` of whole numbers (`None`: `v` is not a list).
pub fn factor_list(key: &str, v: &Bound<'_, PyAny>) -> PyResult<Option<Vec<usize>>> {
    let Some(list) = items(v)? else {
        return Ok(None);
    };
    let bad = || {
        value_error(format!(
            "{key}: a list of averaging factors m, whole numbers >= 1"
        ))
    };
    list.iter()
        .map(|m| match whole(m)? {
            Some(m) => usize::try_from(m).ok().filter(|&m| m >= 1).ok_or_else(bad),
            None => Err(bad()),
        })
        .collect::<PyResult<Vec<_>>>()
        .map(Some)
}

/// Every keyword of `analyze` and `spectrum`: the CLI's options.
pub const KEYWORDS: [&str; 33] = [
    "dt",
    "input",
    "columns",
    "scale",
    "unit",
    "method",
    "terms",
    "taus",
    "max_error",
    "model",
    "filter_dt",
    "tau_min",
    "tau_max",
    "include_band_limited",
    "skip_band_limited",
    "estimator",
    "confidence",
    "delimiter",
    "decimal_comma",
    "no_header",
    "time_column",
    "ignore_gaps",
    "max_line_bytes",
    "binary",
    "topic",
    "trim_start",
    "trim_end",
    "outliers",
    "detrend",
    "average",
    "gaps",
    "temperature_column",
    "temp_comp",
];

/// One keyword's value, read as its field needs it; `None` and `False` leave a field as
/// it is (an empty list too).
struct Value<'a, 'py> {
    key: &'a str,
    v: &'a Bound<'py, PyAny>,
}

impl Value<'_, '_> {
    fn bad(&self, what: &str) -> PyErr {
        value_error(format!("{}={}: {what}", self.key, repr(self.v)))
    }

    fn absent(&self) -> PyResult<bool> {
        Ok(self.v.is_none() || (is_bool(self.v) && !self.v.is_truthy()?))
    }

    /// A str, or a path for the keywords that name files and columns.
    fn text(&self) -> PyResult<String> {
        if let Ok(s) = self.v.cast::<PyString>() {
            return Ok(s.to_cow()?.into_owned());
        }
        if let Some(i) = whole(self.v)? {
            return Ok(i.to_string());
        }
        Err(self.bad(&format!("a str, not {}", type_name(self.v))))
    }

    /// A value the engine parses from its text (`T::from_str`, the CLI's parser too).
    fn parsed<T: std::str::FromStr>(&self) -> PyResult<T>
    where
        T::Err: std::fmt::Display,
    {
        let text = if is_bool(self.v) {
            return Err(self.bad("a str, not a bool"));
        } else if let Some(i) = whole(self.v)? {
            i.to_string()
        } else if self.v.hasattr("__float__")? && self.v.cast::<PyString>().is_err() {
            self.number()?.to_string()
        } else {
            self.text()?
        };
        text.parse::<T>().map_err(|e| self.bad(&e.to_string()))
    }

    fn number(&self) -> PyResult<f64> {
        if is_bool(self.v) || self.v.cast::<PyString>().is_ok() || !self.v.hasattr("__float__")? {
            return Err(self.bad(&format!("a number, not {}", type_name(self.v))));
        }
        self.v.call_method0("__float__")?.extract::<f64>()
    }

    fn count(&self) -> PyResult<usize> {
        match whole(self.v)? {
            Some(n) => usize::try_from(n).map_err(|_| self.bad("a whole number >= 0")),
            None => Err(self.bad(&format!("a whole number, not {}", type_name(self.v)))),
        }
    }

    fn flag(&self) -> PyResult<bool> {
        if is_bool(self.v) {
            self.v.is_truthy()
        } else {
            Err(self.bad(&format!("True or False, not {}", type_name(self.v))))
        }
    }

    /// A list of names or 1-based indices (a str alone is one).
    fn names(&self) -> PyResult<Vec<String>> {
        match items(self.v)? {
            Some(list) => list
                .iter()
                .map(|item| {
                    Value {
                        key: self.key,
                        v: item,
                    }
                    .text()
                })
                .collect(),
            None => Ok(self.text()?.split(',').map(str::to_owned).collect()),
        }
    }
}

fn repr(v: &Bound<'_, PyAny>) -> String {
    v.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string())
}

/// The delimiter a keyword names, as the CLI's `--delimiter`.
fn delimiter(v: &Value<'_, '_>) -> PyResult<Delimiter> {
    match v.text()?.to_ascii_lowercase().as_str() {
        "comma" => Ok(Delimiter::Comma),
        "semicolon" => Ok(Delimiter::Semicolon),
        "tab" => Ok(Delimiter::Tab),
        "space" => Ok(Delimiter::Whitespace),
        _ => Err(v.bad("comma, semicolon, tab or space")),
    }
}

/// The tau grid of `taus`: a list of averaging factors m, a number of points per decade,
/// or a grid's name.
fn grid(v: &Value<'_, '_>) -> PyResult<TauGrid> {
    if let Some(ms) = factor_list(v.key, v.v)? {
        return Ok(TauGrid::List(ms));
    }
    v.parsed()
}

/// The field of `s` that keyword `key` sets, set from `v`; a tau bound into `tau`.
fn set(s: &mut Settings, tau: &mut [Option<f64>; 2], v: &Value<'_, '_>) -> PyResult<()> {
    if v.absent()? || items(v.v)?.is_some_and(|l| l.is_empty()) {
        return Ok(());
    }
    let (read, text, steps) = (&mut s.read, &mut s.text, &mut s.steps);
    match v.key {
        "dt" => read.dt_s = Some(v.number()?),
        "input" => read.input = v.parsed()?,
        "columns" => read.columns = v.names()?,
        "scale" => read.scale = v.number()?,
        "unit" => read.unit = Some(v.parsed()?),
        "binary" => read.binary = Some(v.parsed()?),
        "topic" => read.topic = Some(v.text()?),
        "method" => s.fit.method = v.parsed()?,
        "terms" => s.fit.terms = v.parsed()?,
        "taus" => s.analysis.grid = grid(v)?,
        "max_error" => s.fit.max_error = v.number()?,
        "model" => s.model = Some(v.parsed()?),
        "filter_dt" => s.filter_dt_s = Some(v.number()?),
        "tau_min" => tau[0] = Some(v.number()?),
        "tau_max" => tau[1] = Some(v.number()?),
        "include_band_limited" => s.fit.skip_band_limited = !v.flag()?,
        "skip_band_limited" => s.fit.skip_band_limited = v.flag()?,
        "estimator" => s.analysis.estimator = v.parsed()?,
        "confidence" => s.analysis.confidence = Some(v.number()?),
        "delimiter" => text.delimiter = Some(delimiter(v)?),
        "decimal_comma" => text.decimal_comma = v.flag()?.then_some(true),
        "no_header" => text.header = v.flag()?.then_some(false),
        "time_column" => text.time_column = Some(v.text()?),
        "ignore_gaps" => text.ignore_gaps = v.flag()?,
        "max_line_bytes" => text.max_line_bytes = Some(v.count()?),
        "trim_start" => steps.trim_start = Some(v.parsed()?),
        "trim_end" => steps.trim_end = Some(v.parsed()?),
        "outliers" => steps.outliers = Some(v.parsed()?),
        "detrend" => steps.detrend = Some(v.parsed()?),
        "average" => steps.average = Some(v.count()?),
        "gaps" => steps.gaps = Some(v.parsed()?),
        "temperature_column" => text.temperature_column = Some(v.text()?),
        "temp_comp" => steps.temp_comp = Some(v.parsed()?),
        _ => unreachable!("keywords are checked against KEYWORDS first"),
    }
    Ok(())
}

/// A `SettingsError` in the keywords' names.
fn settings_error(function: &str, e: &SettingsError) -> PyErr {
    value_error(match e {
        SettingsError::Dt(dt) => format!("{function}(): dt={dt}: a number of seconds > 0"),
        SettingsError::Confidence(c) => {
            format!("{function}(): confidence={c}: a level strictly between 0 and 1")
        }
        SettingsError::Scale(k) => {
            format!("{function}(): scale={k}: a finite number other than 0")
        }
        SettingsError::Fit(e) => format!("{function}(): {e}"),
        SettingsError::FilterDt(dt) => {
            format!("{function}(): filter_dt={dt}: a number of seconds > 0")
        }
    })
}

/// The settings of a call of `function` on `files` with `kwargs`; `allowed` (when given)
/// lists the only keywords it takes. Every check that needs no file is made here (a
/// `ValueError`), so that what fails later is the file's.
pub fn settings(
    function: &str,
    files: &[PathBuf],
    kwargs: Option<&Bound<'_, PyDict>>,
    allowed: Option<&[&str]>,
) -> PyResult<Settings> {
    let known = &KEYWORDS;
    let mut s = Settings::default();
    let mut tau = [None, None];
    for (k, v) in kwargs.into_iter().flat_map(|d| d.iter()) {
        let key: String = k.extract()?;
        if let Some((_, why)) = NOT_HERE.iter().find(|(n, _)| *n == key) {
            return Err(value_error(format!(
                "{function}() takes no '{key}' ({why})"
            )));
        }
        if !known.contains(&key.as_str()) {
            return Err(value_error(format!(
                "{function}() takes no '{key}' (its keywords are the CLI's options: {})",
                known.join(", ")
            )));
        }
        if let Some(allowed) = allowed
            && !allowed.contains(&key.as_str())
        {
            return Err(value_error(format!(
                "{function}() takes no '{key}'; it takes {}",
                allowed.join(", ")
            )));
        }
        set(&mut s, &mut tau, &Value { key: &key, v: &v })
            .map_err(|e| value_error(format!("{function}(): {}", e.value(k.py()))))?;
    }
    if tau != [None, None] {
        s.fit.tau_range = Some((tau[0].unwrap_or(0.0), tau[1].unwrap_or(f64::INFINITY)));
    }
    let s = s.checked().map_err(|e| settings_error(function, &e))?;
    for file in files {
        allan_cli::args::input_format(file, s.read.topic.as_deref(), s.read.binary)
            .map_err(|e| value_error(format!("{function}(): {e}")))?;
    }
    Ok(s)
}
