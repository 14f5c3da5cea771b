//! Command-line subcommands.

mod analyze;
mod output;
pub mod report;
mod sample_unit;
mod simulate;

use clap::{Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(
    name = "allan-studio",
    version,
    about = "Allan-variance noise analysis of gyros and accelerometers"
)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Data files or unit files (.toml) to open in the window; none opens the bundled
    /// sample unit.
    pub files: Vec<std::path::PathBuf>,
    /// Writes a PNG of the window once the analysis is shown, then exits (smoke tests,
    /// README figures).
    #[arg(long, value_name = "PATH")]
    pub screenshot: Option<std::path::PathBuf>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Allan variance of each channel with the fitted noise polynomial (Q N B K R).
    Analyze(analyze::AnalyzeArgs),
    /// Report of a unit (TOML): each characteristic per channel, averaged over runs, MPO
    /// beside LS, against the datasheet limits.
    Report(report::ReportArgs),
    /// Writes the synthetic sample unit (4 accelerometers, 4 FOGs, two runs) into a folder.
    SampleUnit(sample_unit::SampleUnitArgs),
    /// Simulated run of the five noise terms, written as CSV (increments per sample).
    Simulate(simulate::SimulateArgs),
}

/// Runs a subcommand.
pub fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Analyze(args) => analyze::run(&args),
        Command::Report(args) => report::run(&args),
        Command::SampleUnit(args) => sample_unit::run(&args),
        Command::Simulate(args) => simulate::run(&args),
    }
}

/// Writes `text` to `path` (atomically, never over one of `inputs`) or to stdout.
pub fn emit(
    text: &str,
    path: Option<&std::path::Path>,
    inputs: &[std::path::PathBuf],
) -> anyhow::Result<()> {
    match path {
        Some(p) => write_atomic(p, text.as_bytes(), inputs),
        None => {
            use std::io::Write;
            let mut out = std::io::stdout().lock();
            out.write_all(text.as_bytes())?;
            out.flush()?;
            Ok(())
        }
    }
}

/// Writes `bytes` to `path` atomically: a temporary file beside it, then a rename, so a
/// reader never sees a partial file. Refuses to overwrite any of `inputs`.
pub fn write_atomic(
    path: &std::path::Path,
    bytes: &[u8],
    inputs: &[std::path::PathBuf],
) -> anyhow::Result<()> {
    use anyhow::Context;
    use std::io::Write;
    let target = path.canonicalize().ok();
    for input in inputs {
        if target.is_some() && input.canonicalize().ok() == target {
            anyhow::bail!("{}: refusing to overwrite an input file", path.display());
        }
    }
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let name = path
        .file_name()
        .with_context(|| format!("{}: not a file name", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.with_context(|| format!("{}: cannot write", path.display()))
}
