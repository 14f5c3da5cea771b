//! The command line's analyses that need no window, shared by the `allan-studio` binary
//! and the Python package: the `analyze` arguments and how they read, analyse and fit
//! files; its JSON and text outputs; `spectrum`, `plan`, `topics` and `--follow`; the
//! text of preprocessing logs; atomic file writing.

pub mod analyze;
pub mod analyze_json;
pub mod args;
pub mod atomic;
pub mod follow;
pub mod output;
pub mod plan;
pub mod preprocess_args;
pub mod preprocess_text;
pub mod readout_json;
pub mod spectrum;
pub mod topics;
