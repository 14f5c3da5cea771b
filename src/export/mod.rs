//! What leaves the program: the report tables (Markdown, CSV) and atomic file writing,
//! shared by the command line and the window.

mod atomic;
pub mod rounding;
pub mod tables;

pub use atomic::{WriteError, write_atomic};
pub use rounding::RowScale;
pub use tables::{Style, long, paper};
