//! What leaves Allan Studio, without a window: the report tables (paper and long layouts;
//! Markdown, CSV), the one-file HTML report, the rounding of reported numbers, curve data
//! and spectrum CSV, VIO/INS noise configs, what produced an export's numbers
//! (`provenance`), the text of preprocessing logs, the print figures (`figure`: SVG and
//! PNG through plotters) and atomic file writing. Shared by the command line
//! (`allan-cli`), the window and the Python module.

#![warn(missing_docs)]

pub mod atomic;
pub mod curves;
pub mod figure;
pub mod html;
mod paper;
pub mod preprocess_text;
pub mod provenance;
pub mod rounding;
pub mod spectrum;
pub mod tables;
pub mod unit_report;
pub mod vio;

pub use atomic::{WriteError, write_atomic};
pub use paper::paper;
pub use rounding::RowScale;
pub use tables::{Style, long};

/// `body` after `lines` as `# ` comment lines (how every CSV export states its settings).
pub fn with_comments(lines: &[String], body: &str) -> String {
    let mut s: String = lines.iter().map(|l| format!("# {l}\n")).collect();
    s.push_str(body);
    s
}
