//! Atomic file writing: a temporary file in the target's folder, synced, then renamed over
//! the target, so a reader never sees a partial file; an input file is never overwritten.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a file was not written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error("{0}: refusing to overwrite an input file")]
    Input(PathBuf),
    #[error("{0}: not a file name")]
    NotAFile(PathBuf),
    #[error("{path}: cannot write: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// Writes `bytes` to `path` atomically. Refuses to overwrite any of `inputs`.
pub fn write_atomic(path: &Path, bytes: &[u8], inputs: &[PathBuf]) -> Result<(), WriteError> {
    if let Ok(target) = path.canonicalize()
        && inputs
            .iter()
            .any(|i| i.canonicalize().is_ok_and(|i| i == target))
    {
        return Err(WriteError::Input(path.to_path_buf()));
    }
    if path.file_name().is_none() {
        return Err(WriteError::NotAFile(path.to_path_buf()));
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let io = |source| WriteError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(io)?;
    tmp.write_all(bytes).map_err(io)?;
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_files_and_never_an_input() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("table.csv");
        write_atomic(&out, b"a,b\n", &[]).unwrap();
        write_atomic(&out, b"c,d\n", &[]).unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"c,d\n");
        let e = write_atomic(&out, b"x", std::slice::from_ref(&out)).unwrap_err();
        assert!(
            e.to_string()
                .ends_with("refusing to overwrite an input file")
        );
        assert_eq!(std::fs::read(&out).unwrap(), b"c,d\n");
        // Only the file itself is left in the folder (no temporary file).
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
