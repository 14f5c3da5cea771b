//! Keyword arguments read as the command line's options: `analyze(path, tau_min=1.0,
//! outliers="mad:6")` is `allan-studio analyze --tau-min 1 --outliers mad:6 PATH`, parsed
//! by the CLI's own parser, so every option means what it means there.

use std::ffi::OsString;
use std::path::PathBuf;

use allan_cli::analyze::AnalyzeArgs;
use allan_core::TauGrid;
use clap::Parser;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyList, PyString, PyTuple};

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

/// One keyword on the command line.
enum Token {
    /// `True`: the option alone.
    Flag,
    /// The option and this value.
    Value(String),
}

/// One keyword's value as the CLI's text: True a flag (None and False: absent, as an
/// empty list is), a list comma-separated, a float in its shortest exact form.
fn value_text(key: &str, v: &Bound<'_, PyAny>) -> PyResult<Option<Token>> {
    let bad = || {
        value_error(format!(
            "{key}: a str, number, bool, path or list of them, not {}",
            type_name(v)
        ))
    };
    if v.is_none() {
        return Ok(None);
    }
    if is_bool(v) {
        return Ok(v.is_truthy()?.then_some(Token::Flag));
    }
    let value = |s: String| Ok(Some(Token::Value(s)));
    if let Ok(s) = v.cast::<PyString>() {
        return value(s.to_cow()?.into_owned());
    }
    if let Some(i) = whole(v)? {
        return value(i.to_string());
    }
    if v.is_instance_of::<PyFloat>() || v.hasattr("__float__")? {
        return value(v.call_method0("__float__")?.extract::<f64>()?.to_string());
    }
    if let Some(list) = items(v)? {
        if list.is_empty() {
            return Ok(None);
        }
        let mut texts = Vec::new();
        for item in &list {
            match value_text(key, item)? {
                Some(Token::Value(t)) => texts.push(t),
                _ => return Err(bad()),
            }
        }
        return value(texts.join(","));
    }
    if v.hasattr("__fspath__")? {
        return value(path_of(v)?.display().to_string());
    }
    Err(bad())
}

/// The `analyze` arguments of a call of `function` on `files` with `kwargs`; `allowed`
/// (when given) lists the only keywords it takes. Every check the CLI makes before it
/// reads a file is made here (a `ValueError`), so that what fails later is the file's.
pub fn analyze_args(
    function: &str,
    files: &[PathBuf],
    kwargs: Option<&Bound<'_, PyDict>>,
    allowed: Option<&[&str]>,
) -> PyResult<AnalyzeArgs> {
    let mut argv: Vec<OsString> = vec!["analyze".into()];
    // A list of averaging factors is the grid `List` itself (its text would read one
    // factor as a number of points per decade).
    let mut factors = None;
    let command = <Call as clap::CommandFactory>::command();
    let known: Vec<&str> = command
        .get_arguments()
        .filter_map(clap::Arg::get_long)
        .filter(|l| !NOT_HERE.iter().any(|(n, _)| *n == *l))
        .collect();
    for (k, v) in kwargs.into_iter().flat_map(|d| d.iter()) {
        let key: String = k.extract()?;
        if let Some((_, why)) = NOT_HERE.iter().find(|(n, _)| *n == key) {
            return Err(value_error(format!(
                "{function}() takes no '{key}' ({why})"
            )));
        }
        let option = format!("--{}", key.replace('_', "-"));
        if !known.contains(&&option[2..]) {
            return Err(value_error(format!(
                "{function}() takes no '{key}' (its keywords are the CLI's options: {})",
                known
                    .iter()
                    .map(|k| k.replace('-', "_"))
                    .collect::<Vec<_>>()
                    .join(", ")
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
        if key == "taus"
            && let Some(ms) = factor_list("taus", &v)?
        {
            factors = Some(ms);
            continue;
        }
        match value_text(&key, &v)? {
            Some(Token::Flag) => argv.push(option.into()),
            // `--key=value`: a value that begins with '-' stays a value.
            Some(Token::Value(text)) => argv.push(format!("{option}={text}").into()),
            None => {}
        }
    }
    argv.push("--".into());
    argv.extend(files.iter().map(|f| f.clone().into_os_string()));
    let mut call = Call::try_parse_from(&argv).map_err(|e| {
        let text = e.to_string();
        let first = text.lines().next().unwrap_or_default();
        value_error(format!(
            "{function}(): {} (keywords are the CLI's options: tau_min=1.0 for --tau-min 1)",
            first.trim_start_matches("error: ")
        ))
    })?;
    if let Some(ms) = factors {
        call.args.taus = TauGrid::List(ms);
    }
    let args = call.args;
    allan_cli::files::Settings::of(&args).map_err(|e| value_error(format!("{e:#}")))?;
    for file in files {
        allan_cli::args::input_format(file, args.topic.as_deref(), args.binary)
            .map_err(|e| value_error(format!("{e:#}")))?;
    }
    Ok(args)
}
