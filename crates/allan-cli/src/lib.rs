//! The command line of Allan Studio, every subcommand: `analyze` (how it reads, analyses
//! and fits files; its JSON contract and text outputs; `--follow`), `report`,
//! `imu-config`, `spectrum`, `dynamic`, `plan`, `topics`, `simulate` and `sample-unit`;
//! the preprocessing flags. Shared by the `allan-studio` binary (which adds the window)
//! and the Python package. Tables, figures and atomic writing come from `allan-report`.

// The arguments' doc comments are the command line's --help too, where [:X] is an optional
// part, not a link.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod analyze;
pub mod analyze_json;
pub mod args;
mod command;
pub mod dynamic;
pub mod files;
pub mod follow;
pub mod imu_config;
pub mod model_json;
pub mod notes;
pub mod output;
pub mod plan;
pub mod preprocess_args;
pub mod readout_json;
pub mod report;
pub mod result;
pub mod sample_unit;
pub mod simulate;
pub mod spectrum;
pub mod topics;

pub use command::{Command, run};
