//! Allan Studio: Allan-variance noise analysis of gyros and accelerometers.
//!
//! With no subcommand the window opens (on the bundled sample unit, or on the files
//! given); `allan-studio analyze ...`, `report ...` and the others (all in `allan-cli`)
//! run without a display.

use std::path::PathBuf;
use std::process::ExitCode;

use allan_studio::app;
use clap::Parser;

#[derive(Debug, Parser)]
#[command(
    name = "allan-studio",
    version,
    about = "Allan-variance noise analysis of gyros and accelerometers"
)]
#[command(args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<allan_cli::Command>,
    /// Data files or unit files (.toml) to open in the window; none opens the bundled
    /// sample unit.
    files: Vec<PathBuf>,
    /// A recording a logger is still writing, to follow in the window: the import dialog
    /// opens on it, then its curves, fits, spectrum and table update as rows arrive.
    #[arg(long, value_name = "PATH")]
    follow: Option<PathBuf>,
    /// Writes a PNG of the window once the analysis is shown, then exits (smoke tests,
    /// README figures).
    #[arg(long, value_name = "PATH")]
    screenshot: Option<PathBuf>,
    /// Prints to stderr when, after launch, the window first drew itself, the first shown
    /// curve with its fit, every shown curve with its fit, and the report table.
    #[arg(long)]
    timing: bool,
}

fn main() -> ExitCode {
    app::mark_launch();
    let args = Cli::parse();
    let result = match args.command {
        Some(command) => allan_cli::run(command),
        None => app::run_window(args.files, args.follow, args.screenshot, args.timing),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("allan-studio: {}", allan_cli::notes::error_text(e.as_ref()));
            ExitCode::FAILURE
        }
    }
}
