//! What leaves the program: the report tables (Markdown, CSV), the curve data (CSV), the
//! rounding of reported numbers and atomic file writing, shared by the command line and
//! the window.

pub mod curves;
pub mod html;
mod paper;
pub mod provenance;
pub mod rounding;
pub mod spectrum;
pub mod tables;
pub mod vio;

pub use allan_cli::atomic::{WriteError, write_atomic};
/// The text of preprocessing logs (shared with the command line, in `allan-cli`).
pub use allan_cli::preprocess_text as preprocess;
pub use paper::paper;
pub use rounding::RowScale;
pub use tables::{Style, long};

/// `body` after `lines` as `# ` comment lines (how every CSV export states its settings).
pub(crate) fn with_comments(lines: &[String], body: &str) -> String {
    let mut s: String = lines.iter().map(|l| format!("# {l}\n")).collect();
    s.push_str(body);
    s
}
