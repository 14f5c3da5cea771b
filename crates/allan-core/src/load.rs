//! Reading channels from plain CSV text: a header row, one column per channel.

use std::io::Read;
use std::path::{Path, PathBuf};

/// One column of a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub values: Vec<f64>,
}

/// Why a file could not be read. Every variant names the file; line numbers are 1-based and
/// count the header.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: line {line}: {message}")]
    Syntax {
        path: PathBuf,
        line: u64,
        message: String,
    },
    #[error("{path}: line {line}, column {column} ('{name}'): '{value}' is not a number")]
    NotANumber {
        path: PathBuf,
        line: u64,
        column: usize,
        name: String,
        value: String,
    },
    #[error("{path}: line {line}, column {column} ('{name}'): {value} is not a finite number")]
    NonFinite {
        path: PathBuf,
        line: u64,
        column: usize,
        name: String,
        value: String,
    },
    #[error("{path}: line {line} has {found} fields, the header has {expected}")]
    Ragged {
        path: PathBuf,
        line: u64,
        found: usize,
        expected: usize,
    },
    #[error("{path}: the file is empty")]
    Empty { path: PathBuf },
    #[error("{path}: the file has a header but no data rows")]
    NoRows { path: PathBuf },
    #[error("{path}: no column '{wanted}' (the header has: {available})")]
    NoColumn {
        path: PathBuf,
        wanted: String,
        available: String,
    },
}

/// Reads `path` and returns the columns selected by `columns` (header names or 1-based
/// indices; empty selects all), in the order asked for.
pub fn read_csv(path: &Path, columns: &[String]) -> Result<Vec<Column>, LoadError> {
    let io = |source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut text = String::new();
    std::fs::File::open(path)
        .and_then(|mut f| f.read_to_string(&mut text))
        .map_err(io)?;
    parse_csv(&text, path, columns)
}

/// Parses CSV `text` (see [`read_csv`]); `path` only names the source in errors.
pub fn parse_csv(text: &str, path: &Path, columns: &[String]) -> Result<Vec<Column>, LoadError> {
    let path_buf = || path.to_path_buf();
    if text.trim().is_empty() {
        return Err(LoadError::Empty { path: path_buf() });
    }
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let header: Vec<String> = rdr
        .headers()
        .map_err(|e| LoadError::Syntax {
            path: path_buf(),
            line: 1,
            message: e.to_string(),
        })?
        .iter()
        .map(str::to_string)
        .collect();
    let selected = select(&header, columns).map_err(|wanted| LoadError::NoColumn {
        path: path_buf(),
        wanted,
        available: header.join(", "),
    })?;
    let mut out: Vec<Column> = selected
        .iter()
        .map(|&i| Column {
            name: header[i].clone(),
            values: Vec::new(),
        })
        .collect();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| LoadError::Syntax {
            path: path_buf(),
            line: e.position().map_or(0, |p| p.line()),
            message: e.to_string(),
        })?;
        let line = rec.position().map_or(0, |p| p.line());
        if rec.len() != header.len() {
            return Err(LoadError::Ragged {
                path: path_buf(),
                line,
                found: rec.len(),
                expected: header.len(),
            });
        }
        for (col, &i) in out.iter_mut().zip(&selected) {
            let field = &rec[i];
            let v: f64 = field.parse().map_err(|_| LoadError::NotANumber {
                path: path_buf(),
                line,
                column: i + 1,
                name: header[i].clone(),
                value: field.to_string(),
            })?;
            if !v.is_finite() {
                return Err(LoadError::NonFinite {
                    path: path_buf(),
                    line,
                    column: i + 1,
                    name: header[i].clone(),
                    value: field.to_string(),
                });
            }
            col.values.push(v);
        }
    }
    if out.first().is_none_or(|c| c.values.is_empty()) {
        return Err(LoadError::NoRows { path: path_buf() });
    }
    Ok(out)
}

/// Indices of the wanted columns (names first, then 1-based numbers), or the first one
/// that is not there.
fn select(header: &[String], wanted: &[String]) -> Result<Vec<usize>, String> {
    if wanted.is_empty() {
        return Ok((0..header.len()).collect());
    }
    wanted
        .iter()
        .map(|w| {
            header
                .iter()
                .position(|h| h == w)
                .or_else(|| {
                    w.parse::<usize>()
                        .ok()
                        .filter(|&i| (1..=header.len()).contains(&i))
                        .map(|i| i - 1)
                })
                .ok_or_else(|| w.clone())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str, cols: &[&str]) -> Result<Vec<Column>, LoadError> {
        let cols: Vec<String> = cols.iter().map(|s| s.to_string()).collect();
        parse_csv(text, Path::new("run.csv"), &cols)
    }

    #[test]
    fn reads_selected_columns() {
        let c = parse("gx,gy,gz\n1,2,3\n4,5,6\n", &["gz", "1"]).unwrap();
        assert_eq!(
            c[0],
            Column {
                name: "gz".into(),
                values: vec![3.0, 6.0]
            }
        );
        assert_eq!(c[1].name, "gx");
        assert_eq!(parse("a\n1\n", &[]).unwrap()[0].values, vec![1.0]);
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let e = parse("a,b\n1,2\n3,x\n", &[]).unwrap_err().to_string();
        assert_eq!(e, "run.csv: line 3, column 2 ('b'): 'x' is not a number");
        let e = parse("a,b\n1,2\n3\n", &[]).unwrap_err().to_string();
        assert_eq!(e, "run.csv: line 3 has 1 fields, the header has 2");
        let e = parse("a\nNaN\n", &[]).unwrap_err().to_string();
        assert_eq!(
            e,
            "run.csv: line 2, column 1 ('a'): NaN is not a finite number"
        );
        assert!(matches!(parse("", &[]), Err(LoadError::Empty { .. })));
        assert!(matches!(parse("a,b\n", &[]), Err(LoadError::NoRows { .. })));
        let e = parse("a,b\n1,2\n", &["c"]).unwrap_err().to_string();
        assert_eq!(e, "run.csv: no column 'c' (the header has: a, b)");
    }
}
