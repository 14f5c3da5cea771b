//! Colours. A curve's colour follows from what it is (its channel and run in its unit),
//! never from what else is shown, so it stays when others are shown or hidden: each
//! channel has a hue; its first two runs are a dark and a light shade of it, the next four
//! the dark shade turned by +45, -45, +90 and -90 degrees (the light shades, too pale to
//! turn apart, only once those are used), so that six runs of one channel read apart. Term lines and tangents are drawn in a neutral grey or
//! the text colour, which no curve uses.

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
    const TURN_DEG: [f32; 4] = [45.0, -45.0, 90.0, -90.0];
    match run {
        0 => dark,
        1 => light,
        r if r < 6 => rotate_hue(dark, TURN_DEG[r - 2]),
        r => rotate_hue(light, TURN_DEG[(r - 6) % 4]),
    }
}

/// The colour of the mean curve of a channel's runs: the channel's dark shade, darker.
pub fn mean_rgb(source_index: usize, channel: usize) -> [u8; 3] {
    let (dark, _) = HUES[(channel + 3 * source_index) % HUES.len()];
    dark.map(|v| (f32::from(v) * 0.6).round() as u8)
}

/// `rgb` with its hue turned by `deg` (saturation and value kept).
fn rotate_hue(rgb: [u8; 3], deg: f32) -> [u8; 3] {
    if deg == 0.0 {
        return rgb;
    }
    let [r, g, b] = rgb.map(|v| f32::from(v) / 255.0);
    let max = r.max(g).max(b);
    let min = r.min(g).min(b);
    let chroma = max - min;
    if chroma <= 0.0 {
        return rgb;
    }
    let hue = if max == r {
        60.0 * ((g - b) / chroma).rem_euclid(6.0)
    } else if max == g {
        60.0 * ((b - r) / chroma + 2.0)
    } else {
        60.0 * ((r - g) / chroma + 4.0)
    };
    let h = (hue + deg).rem_euclid(360.0) / 60.0;
    let x = chroma * (1.0 - (h.rem_euclid(2.0) - 1.0).abs());
    let rgb: [f32; 3] = match h as u32 {
        0 => [chroma, x, 0.0],
        1 => [x, chroma, 0.0],
        2 => [0.0, chroma, x],
        3 => [0.0, x, chroma],
        4 => [x, 0.0, chroma],
        _ => [chroma, 0.0, x],
    };
    rgb.map(|v| ((v + min) * 255.0 + 0.5).clamp(0.0, 255.0) as u8)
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
        // Six runs of one channel: every two at least 45 apart (sum of channel
        // differences), of all nine hues.
        for c in 0..9 {
            let runs: Vec<[u8; 3]> = (0..6).map(|r| curve_rgb(0, c, r)).collect();
            for (i, a) in runs.iter().enumerate() {
                for b in &runs[i + 1..] {
                    let d: i32 = (0..3)
                        .map(|k| (i32::from(a[k]) - i32::from(b[k])).abs())
                        .sum();
                    assert!(d >= 45, "channel {c}: {a:?} and {b:?} are {d} apart");
                }
            }
        }
        // Turning by 0 or 360 degrees keeps the colour; by 120 it moves red to green.
        assert_eq!(rotate_hue([0xd6, 0x27, 0x28], 360.0), [0xd6, 0x27, 0x28]);
        assert_eq!(rotate_hue([255, 0, 0], 120.0), [0, 255, 0]);
        // The first run of the first channel is the window test's blue.
        assert_eq!(curve_rgb(0, 0, 0), [0x1f, 0x77, 0xb4]);
        assert_eq!(curve_rgb(0, 0, 1), [0xae, 0xc7, 0xe8]);
    }
}
