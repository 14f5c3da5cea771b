//! Allan Studio: Allan-variance noise analysis of gyros and accelerometers — the desktop
//! window (`app`). The subcommands live in `allan-cli`, what leaves the program (tables,
//! figures, VIO configs) in `allan-report`.

pub mod app;
