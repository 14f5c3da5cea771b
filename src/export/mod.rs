//! What leaves the program: the report tables (Markdown, CSV), the curve data (CSV), the
//! rounding of reported numbers and atomic file writing, shared by the command line and
//! the window.

mod atomic;
pub mod curves;
pub mod html;
mod paper;
pub mod preprocess;
pub mod rounding;
pub mod spectrum;
pub mod tables;
pub mod vio;

pub use atomic::{WriteError, write_atomic};
pub use paper::paper;
pub use rounding::RowScale;
pub use tables::{Style, long};

/// `body` after `lines` as `# ` comment lines (how every CSV export states its settings).
pub(crate) fn with_comments(lines: &[String], body: &str) -> String {
    let mut s: String = lines.iter().map(|l| format!("# {l}\n")).collect();
    s.push_str(body);
    s
}
