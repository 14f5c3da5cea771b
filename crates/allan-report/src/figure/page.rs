//! What a print figure is: its panels, title, caption and metadata, its size and
//! resolution, and why one could not be drawn.

use super::plot::Panel;

/// A figure's size and resolution.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct FigureOptions {
    /// Figure width (mm).
    pub width_mm: f64,
    /// Figure height (mm).
    pub height_mm: f64,
    /// Pixels per inch of a PNG (an SVG is laid out at the CSS 96 per inch).
    pub dpi: f64,
    /// The residual panel under each plot.
    pub residuals: bool,
}

impl Default for FigureOptions {
    fn default() -> Self {
        Self {
            width_mm: 170.0,
            height_mm: 110.0,
            dpi: 300.0,
            residuals: true,
        }
    }
}

impl FigureOptions {
    /// Pixel size at `dpi`.
    pub fn pixels(&self, dpi: f64) -> (u32, u32) {
        let px = |mm: f64| (mm / 25.4 * dpi).round().clamp(16.0, 20_000.0) as u32;
        (px(self.width_mm), px(self.height_mm))
    }
}

/// One plot of a figure.
pub struct FigurePanel {
    /// The panel's title (the report's: the channel and the fit method).
    pub title: String,
    /// The y axis label, with the drawn unit.
    pub y_label: String,
    /// What the panel draws.
    pub panel: Panel,
    /// Names of the drawn method and the one beside it (legend, residual key).
    pub methods: [String; 2],
}

/// A figure: a title over a grid of panels, a caption under them.
pub struct Figure {
    /// The title over the panels.
    pub title: String,
    /// The panels, laid out in a grid.
    pub panels: Vec<FigurePanel>,
    /// What produced its numbers in a line or two, printed under the panels (empty: none).
    pub caption: String,
    /// What produced its numbers in full: an SVG's `<metadata>` (PNG: the caption only).
    pub metadata: Vec<String>,
}

/// Why a figure was not drawn.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// plotters refused a drawing step (its backend's message).
    #[error("cannot draw the figure: {0}")]
    Draw(String),
    /// The SVG backend's output has no `<svg>` element to put the metadata in.
    #[error("cannot write the figure's SVG: the document has no <svg> element")]
    NoSvgElement,
    /// The PNG's pixel buffer is not `width x height` RGB.
    #[error("cannot make the PNG: its pixels do not fill {width} x {height}")]
    Buffer {
        /// Width asked for (pixels).
        width: u32,
        /// Height asked for (pixels).
        height: u32,
    },
    /// The PNG encoder's error.
    #[error("cannot encode the PNG: {0}")]
    Png(#[from] image::ImageError),
}
