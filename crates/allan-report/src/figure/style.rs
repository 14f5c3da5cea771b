//! The figures' type and lines: the font (egui's Ubuntu Light, so a figure looks the same
//! everywhere and needs no system fonts), sizes in points, the neutral colours.

use plotters::prelude::*;
use plotters::style::FontStyle;

use super::page::FigureError;

/// The figures' font: registered under this name for plotters' layout, and written as the
/// SVG's `font-family`, a CSS list: egui's Ubuntu Light (embedded by the HTML report),
/// else Ubuntu, else the viewer's sans-serif.
pub const FAMILY: &str = "Ubuntu Light, Ubuntu, sans-serif";

/// The font's bytes (TrueType).
pub const FONT: &[u8] = epaint_default_fonts::UBUNTU_LIGHT;

/// Registers the font with plotters (once).
pub fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font shipped with egui; failing here is a bug.
        plotters::style::register_font(FAMILY, FontStyle::Normal, FONT)
            .unwrap_or_else(|_| panic!("egui's Ubuntu Light font does not load"));
    });
}

/// Sizes in pixels from points: `px` per point.
#[derive(Clone, Copy)]
pub struct Scale(pub f64);

impl Scale {
    pub fn px(self, pt: f64) -> i32 {
        (pt * self.0).round() as i32
    }
    pub fn font(self, pt: f64) -> FontDesc<'static> {
        FontDesc::new(FontFamily::Name(FAMILY), pt * self.0, FontStyle::Normal)
    }
}

pub const INK: RGBColor = RGBColor(0x30, 0x30, 0x30);
pub const GRID: RGBColor = RGBColor(0xdd, 0xdd, 0xdd);
pub const GRID_MINOR: RGBColor = RGBColor(0xf0, 0xf0, 0xf0);

pub fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// A drawing step's error as a [`FigureError`].
pub fn err<E: std::fmt::Display>(e: E) -> FigureError {
    FigureError::Draw(e.to_string())
}
