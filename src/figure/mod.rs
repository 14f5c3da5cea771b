//! Figures of the variance curves: the plot model the window and the print figures both
//! draw (`model`), the tangent read-off, label placement, and the print renderer (SVG and
//! PNG through plotters).

mod clip;
mod colors;
pub mod labels;
pub mod model;
mod numfmt;
mod render;
pub mod tangent;
mod unit;

pub use colors::curve_rgb;
pub use model::{CurveInput, Mark, MarkKind, Panel, PanelStyle, Quantity, Trace};
pub use numfmt::number;
pub use render::{Figure, FigureError, FigureOptions, FigurePanel, decade_text, png, svg};
pub use tangent::{Tangent, tangent};
pub use unit::{channel_panel, run_label};
