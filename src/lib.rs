//! Allan Studio: Allan-variance noise analysis of gyros and accelerometers — the desktop
//! application (`app`) and the command-line subcommands (`cli`).

pub mod app;
pub mod cli;
pub mod export;
pub mod figure;
