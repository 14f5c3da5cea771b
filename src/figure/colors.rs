//! Colours. A curve's colour follows from what it is (its channel and run in its unit),
//! never from what else is shown, so it stays when others are shown or hidden: each
//! channel has a hue, its runs alternate a dark and a light shade of it. Term lines and
//! tangents are drawn in a neutral grey or the text colour, which no curve uses.

/// Pairs of (dark, light) shades of nine hues (the grey pair left out for the terms).
const HUES: [([u8; 3], [u8; 3]); 9] = [
    ([0x1f, 0x77, 0xb4], [0xae, 0xc7, 0xe8]),
    ([0xff, 0x7f, 0x0e], [0xff, 0xbb, 0x78]),
    ([0x2c, 0xa0, 0x2c], [0x98, 0xdf, 0x8a]),
    ([0xd6, 0x27, 0x28], [0xff, 0x98, 0x96]),
    ([0x94, 0x67, 0xbd], [0xc5, 0xb0, 0xd5]),
    ([0x8c, 0x56, 0x4b], [0xc4, 0x9c, 0x94]),
    ([0xe3, 0x77, 0xc2], [0xf7, 0xb6, 0xd2]),
    ([0xbc, 0xbd, 0x22], [0xdb, 0xdb, 0x8d]),
    ([0x17, 0xbe, 0xcf], [0x9e, 0xda, 0xe5]),
];

/// The colour of run `run` of channel `channel` of the `source_index`-th opened unit.
pub fn curve_rgb(source_index: usize, channel: usize, run: usize) -> [u8; 3] {
    let (dark, light) = HUES[(channel + 3 * source_index) % HUES.len()];
    let shade = if run.is_multiple_of(2) { dark } else { light };
    // Third and later runs: the shades again, a little darker each pair.
    let k = 1.0 - 0.18 * (run / 2 % 3) as f32;
    shade.map(|v| (f32::from(v) * k + 0.5) as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sixteen_curves_of_a_unit_have_sixteen_colours() {
        let mut seen = std::collections::HashSet::new();
        for c in 0..8 {
            for r in 0..2 {
                assert!(seen.insert(curve_rgb(0, c, r)));
            }
        }
        // None is grey (the terms' colour).
        for c in seen {
            let (r, g, b) = (i32::from(c[0]), i32::from(c[1]), i32::from(c[2]));
            assert!((r - g).abs() + (g - b).abs() + (r - b).abs() > 40, "{c:?}");
        }
        // The first run of the first channel is the window test's blue.
        assert_eq!(curve_rgb(0, 0, 0), [0x1f, 0x77, 0xb4]);
        assert_eq!(curve_rgb(0, 0, 1), [0xae, 0xc7, 0xe8]);
    }
}
