//! The window's colours: the curves' from `allan_report::figure` (the same in every figure), the
//! term lines' and tangents' the text colour, toned down.

use egui::Color32;

/// The colour of run `run` of channel `channel` of the `source_index`-th opened unit.
pub fn curve_color(source_index: usize, channel: usize, run: usize) -> Color32 {
    let [r, g, b] = allan_report::figure::curve_rgb(source_index, channel, run);
    Color32::from_rgb(r, g, b)
}

/// The colour of the mean curve of channel `channel` of the `source_index`-th opened unit.
pub fn mean_color(source_index: usize, channel: usize) -> Color32 {
    let [r, g, b] = allan_report::figure::mean_rgb(source_index, channel);
    Color32::from_rgb(r, g, b)
}

/// The colour of the term lines and tangents: the text colour, toned down.
pub fn term_color(visuals: &egui::Visuals) -> Color32 {
    visuals.text_color().gamma_multiply(0.85)
}
