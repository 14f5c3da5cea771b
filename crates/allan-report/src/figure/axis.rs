//! The figures' axes: log10 values on linear plotters axes with decade marks (minor marks
//! at 2..9 when a decade is wide), the residuals' linear ticks.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;

/// Decade tick label: the same as the window's axes.
pub fn decade_text(log10: f64) -> String {
    let n = log10.round() as i32;
    match n {
        -2..=-1 => format!("{:.*}", (-n) as usize, 10f64.powi(n)),
        0..=3 => format!("{}", 10i64.pow(n as u32)),
        _ => format!("1e{n}"),
    }
}

/// A linear axis (of log10 values) with the given bold and light grid marks.
pub struct Axis {
    pub range: Range<f64>,
    pub bold: Vec<f64>,
    pub light: Vec<f64>,
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, (a, b): (i32, i32)) -> i32 {
        let f = (v - self.range.start) / (self.range.end - self.range.start);
        a + (f * f64::from(b - a)).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.max_num_points() == 0 {
            Vec::new()
        } else if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

/// Decades of `lo..hi`, every `step`-th, and the 2..9 minor marks when a decade is wide.
pub fn decades(lo: f64, hi: f64, max_labels: usize) -> (Vec<f64>, Vec<f64>) {
    let span = hi - lo;
    let step = [1, 2, 3, 5, 10]
        .into_iter()
        .find(|&k| span / f64::from(k) <= max_labels as f64)
        .unwrap_or(10);
    let major: Vec<f64> = ((lo.ceil() as i32)..=(hi.floor() as i32))
        .filter(|d| d.rem_euclid(step) == 0)
        .map(f64::from)
        .collect();
    let minor = if step == 1 {
        ((lo.floor() as i32)..=(hi.ceil() as i32))
            .flat_map(|d| (2..10).map(move |k| f64::from(d) + f64::from(k).log10()))
            .filter(|v| (lo..=hi).contains(v))
            .collect()
    } else {
        Vec::new()
    };
    (major, minor)
}

/// The smallest of 1, 2, 5 or 10 times a power of ten that is at least `raw` (> 0).
pub fn nice_step(raw: f64) -> f64 {
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|k| k * p)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * p)
}

/// Ticks of `-max..max` at 1, 2 or 5 times a power of ten, about five.
pub fn linear_ticks(max: f64) -> Vec<f64> {
    let step = nice_step(2.0 * max / 5.0);
    let n = (max / step).floor() as i32;
    (-n..=n).map(|k| f64::from(k) * step).collect()
}
