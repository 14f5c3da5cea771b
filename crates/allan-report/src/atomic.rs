//! Atomic file writing: a temporary file in the target's folder, synced, then renamed over
//! the target, so a reader never sees a partial file; an input file is never overwritten.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a file was not written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The target is one of the input files; holds the path.
    #[error("{0}: refusing to overwrite an input file")]
    Input(PathBuf),
    /// The target path has no file name (e.g. ends in `..` or is a root).
    #[error("{0}: not a file name")]
    NotAFile(PathBuf),
    /// Creating, writing, syncing or renaming failed.
    #[error("{path}: cannot write: {source}")]
    Io {
        /// The file being written.
        path: PathBuf,
        /// The operating system's error.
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
    // Readable as any other new file (the mode 0666 less the umask), or with the mode of
    // the file it replaces; a temporary file alone would be private (0600).
    let mut builder = tempfile::Builder::new();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(path).map_or(0o666, |m| m.permissions().mode() & 0o7777);
        builder.permissions(std::fs::Permissions::from_mode(mode));
    }
    let mut tmp = builder.tempfile_in(dir).map_err(io)?;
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
        // A replaced file keeps its mode; a new one gets the mode of any new file (0666
        // less the umask), not the private 0600 of a temporary file.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
            std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o640)).unwrap();
            write_atomic(&out, b"e\n", &[]).unwrap();
            assert_eq!(mode(&out), 0o640);
            let fresh = dir.path().join("fresh.csv");
            write_atomic(&fresh, b"f\n", &[]).unwrap();
            let plain = dir.path().join("plain");
            std::fs::File::create(&plain).unwrap();
            assert_eq!(mode(&fresh), mode(&plain));
        }
    }
}
