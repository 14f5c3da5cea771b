//! Colours. A curve's colour follows from what it is (its channel and run in its unit),
//! never from what else is shown, so it stays when others are shown or hidden: each
//! channel has a hue, its runs alternate a dark and a light shade of it. Term lines and
//! tangents are drawn in the neutral text colour, which no curve uses.

use egui::Color32;

/// Pairs of (dark, light) shades of nine hues (the grey pair left out for the terms).
const HUES: [(Color32, Color32); 9] = [
    (
        Color32::from_rgb(0x1f, 0x77, 0xb4),
        Color32::from_rgb(0xae, 0xc7, 0xe8),
    ),
    (
        Color32::from_rgb(0xff, 0x7f, 0x0e),
        Color32::from_rgb(0xff, 0xbb, 0x78),
    ),
    (
        Color32::from_rgb(0x2c, 0xa0, 0x2c),
        Color32::from_rgb(0x98, 0xdf, 0x8a),
    ),
    (
        Color32::from_rgb(0xd6, 0x27, 0x28),
        Color32::from_rgb(0xff, 0x98, 0x96),
    ),
    (
        Color32::from_rgb(0x94, 0x67, 0xbd),
        Color32::from_rgb(0xc5, 0xb0, 0xd5),
    ),
    (
        Color32::from_rgb(0x8c, 0x56, 0x4b),
        Color32::from_rgb(0xc4, 0x9c, 0x94),
    ),
    (
        Color32::from_rgb(0xe3, 0x77, 0xc2),
        Color32::from_rgb(0xf7, 0xb6, 0xd2),
    ),
    (
        Color32::from_rgb(0xbc, 0xbd, 0x22),
        Color32::from_rgb(0xdb, 0xdb, 0x8d),
    ),
    (
        Color32::from_rgb(0x17, 0xbe, 0xcf),
        Color32::from_rgb(0x9e, 0xda, 0xe5),
    ),
];

/// The colour of run `run` of channel `channel` of the `source_index`-th opened unit.
pub fn curve_color(source_index: usize, channel: usize, run: usize) -> Color32 {
    let (dark, light) = HUES[(channel + 3 * source_index) % HUES.len()];
    let shade = if run.is_multiple_of(2) { dark } else { light };
    // Third and later runs: the shades again, a little darker each pair.
    shade
        .gamma_multiply(1.0 - 0.18 * (run / 2 % 3) as f32)
        .to_opaque()
}

/// The colour of the term lines and tangents: the text colour, toned down.
pub fn term_color(visuals: &egui::Visuals) -> Color32 {
    visuals.text_color().gamma_multiply(0.85)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sixteen_curves_of_a_unit_have_sixteen_colours() {
        let mut seen = std::collections::HashSet::new();
        for c in 0..8 {
            for r in 0..2 {
                assert!(seen.insert(curve_color(0, c, r).to_array()));
            }
        }
        // None is grey (the terms' colour).
        for c in seen {
            let (r, g, b) = (c[0] as i32, c[1] as i32, c[2] as i32);
            assert!((r - g).abs() + (g - b).abs() + (r - b).abs() > 40, "{c:?}");
        }
    }
}
