//! Keyword arguments read as the command line's options: `analyze(path, tau_min=1.0,
//! outliers="mad:6")` is `allan-studio analyze --tau-min 1 --outliers mad:6 PATH`, parsed
//! by the CLI's own parser, so every option means what it means there.

use std::path::PathBuf;

use allan_cli::analyze::AnalyzeArgs;
use clap::Parser;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyList, PyString, PyTuple};

use crate::errors::value_error;

#[derive(Parser)]
#[command(name = "analyze")]
struct Call {
    #[command(flatten)]
    args: AnalyzeArgs,
}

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

/// The paths of `path`: one path (str or os.PathLike) or a list of them.
pub fn paths(path: &Bound<'_, PyAny>) -> PyResult<Vec<PathBuf>> {
    let fspath = |p: &Bound<'_, PyAny>| -> PyResult<PathBuf> {
        let os = p.py().import("os")?;
        os.call_method1("fspath", (p,))?
            .extract::<PathBuf>()
            .map_err(|_| value_error("path: a str or os.PathLike, or a list of them"))
    };
    if path.is_instance_of::<PyList>() || path.is_instance_of::<PyTuple>() {
        let list: Vec<PathBuf> = path
            .try_iter()?
            .map(|p| fspath(&p?))
            .collect::<PyResult<_>>()?;
        if list.is_empty() {
            return Err(value_error("path: no file given"));
        }
        Ok(list)
    } else {
        Ok(vec![fspath(path)?])
    }
}

/// One keyword on the command line.
enum Token {
    /// `True`: the option alone.
    Flag,
    /// The option and this value.
    Value(String),
}

/// One keyword's value as the CLI's text: True a flag (None and False: absent), a list
/// comma-separated, a float in its shortest exact form.
fn value_text(key: &str, v: &Bound<'_, PyAny>) -> PyResult<Option<Token>> {
    let bad = || {
        value_error(format!(
            "{key}: a str, number, bool, path or list of them, not {}",
            v.get_type()
                .name()
                .map_or_else(|_| "?".to_owned(), |n| n.to_string())
        ))
    };
    if v.is_none() {
        return Ok(None);
    }
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(b.is_true().then_some(Token::Flag));
    }
    let value = |s: String| Ok(Some(Token::Value(s)));
    if let Ok(s) = v.cast::<PyString>() {
        return value(s.to_cow()?.into_owned());
    }
    if v.is_instance_of::<PyFloat>() {
        return value(v.extract::<f64>()?.to_string());
    }
    if let Ok(i) = v.extract::<i64>() {
        return value(i.to_string());
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for item in v.try_iter()? {
            match value_text(key, &item?)? {
                Some(Token::Value(t)) => items.push(t),
                _ => return Err(bad()),
            }
        }
        return value(items.join(","));
    }
    if v.hasattr("__fspath__")? {
        let p: PathBuf = v
            .py()
            .import("os")?
            .call_method1("fspath", (v,))?
            .extract()?;
        return value(p.display().to_string());
    }
    Err(bad())
}

/// The `analyze` arguments of a call of `function` on `files` with `kwargs`; `allowed`
/// (when given) lists the only keywords it takes.
pub fn analyze_args(
    function: &str,
    files: &[PathBuf],
    kwargs: Option<&Bound<'_, PyDict>>,
    allowed: Option<&[&str]>,
) -> PyResult<AnalyzeArgs> {
    let mut argv = vec!["analyze".to_owned()];
    for (k, v) in kwargs.into_iter().flat_map(|d| d.iter()) {
        let key: String = k.extract()?;
        if let Some((_, why)) = NOT_HERE.iter().find(|(n, _)| *n == key) {
            return Err(value_error(format!(
                "{function}() takes no '{key}' ({why})"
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
        let option = format!("--{}", key.replace('_', "-"));
        match value_text(&key, &v)? {
            Some(Token::Flag) => argv.push(option),
            // `--key=value`: a value that begins with '-' stays a value.
            Some(Token::Value(text)) => argv.push(format!("{option}={text}")),
            None => {}
        }
    }
    argv.push("--".to_owned());
    argv.extend(files.iter().map(|f| f.display().to_string()));
    let call = Call::try_parse_from(&argv).map_err(|e| {
        let text = e.to_string();
        let first = text.lines().next().unwrap_or_default();
        value_error(format!(
            "{function}(): {} (keywords are the CLI's options: tau_min=1.0 for --tau-min 1)",
            first.trim_start_matches("error: ")
        ))
    })?;
    // The checks the CLI makes before reading (an interval, a confidence level).
    allan_cli::analyze::Settings::of(&call.args).map_err(|e| value_error(format!("{e:#}")))?;
    Ok(call.args)
}
