//! Allan Studio: Allan-variance noise analysis of gyros and accelerometers.
//!
//! `allan-studio analyze ...` runs the engine from the command line; see `--help`.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("allan-studio: {e:#}");
            ExitCode::FAILURE
        }
    }
}
