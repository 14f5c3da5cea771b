//! What the subcommands share: argument parsing and writing their output.

/// A clap value parser from a type's `FromStr`.
pub(super) fn parse_from_str<T: std::str::FromStr>(s: &str) -> Result<T, String>
where
    T::Err: std::fmt::Display,
{
    s.parse::<T>().map_err(|e| e.to_string())
}

/// Writes `bytes` to `path` (atomically, never over one of `inputs`) or to stdout.
pub fn emit(
    bytes: &[u8],
    path: Option<&std::path::Path>,
    inputs: &[std::path::PathBuf],
) -> anyhow::Result<()> {
    match path {
        Some(p) => Ok(crate::export::write_atomic(p, bytes, inputs)?),
        None => {
            use std::io::Write;
            let mut out = std::io::stdout().lock();
            out.write_all(bytes)?;
            out.flush()?;
            Ok(())
        }
    }
}
