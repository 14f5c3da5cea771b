//! Allan Studio: Allan-variance noise analysis of gyros and accelerometers.
//!
//! With no subcommand the window opens (on the bundled sample unit, or on the files
//! given); `allan-studio analyze ...`, `report ...` and the others run without a display.

use std::process::ExitCode;

use allan_studio::{app, cli};
use clap::Parser;

fn main() -> ExitCode {
    app::mark_launch();
    let args = cli::Cli::parse();
    let result = match args.command {
        Some(command) => cli::run(command),
        None => app::run_window(args.files, args.follow, args.screenshot, args.timing),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("allan-studio: {e:#}");
            ExitCode::FAILURE
        }
    }
}
