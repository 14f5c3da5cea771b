//! Figures of the variance curves: the plot model the window and the print figures both
//! draw (`plot`), the tangent read-off, label placement, and the print renderer (SVG and
//! PNG through plotters).

mod axis;
mod clip;
mod colors;
mod input;
pub mod key;
pub mod labels;
mod legend;
mod numfmt;
mod page;
pub mod plot;
mod readoff;
mod render;
mod residuals;
mod style;
pub mod tangent;
mod unit;

pub use axis::{decade_text, nice_step};
pub use colors::{curve_rgb, mean_rgb};
pub use input::{CurveInput, PanelStyle, Plotted};
pub use numfmt::number;
pub use page::{Figure, FigureError, FigureOptions, FigurePanel};
pub use plot::{Mark, MarkKind, Panel, Trace};
pub use render::{png, svg};
pub use style::{FAMILY, FONT};
pub use tangent::{Tangent, tangent};
pub use unit::{channel_panel, run_label};
