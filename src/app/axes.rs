//! Log axes for egui_plot, which has none: values are plotted as log10, grid lines fall on
//! decades (strong) and on 2..9 times a decade (faint), and labels read as the values.

use egui_plot::{GridInput, GridMark};

/// Grid marks of a log10 axis.
pub fn decade_marks(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return Vec::new();
    }
    let span = hi - lo;
    // Many decades: every decade (or every other) only.
    let step = if span > 24.0 { 2.0 } else { 1.0 };
    let mut out = Vec::new();
    let mut d = (lo / step).floor() * step;
    while d <= hi + 1e-9 {
        out.push(GridMark {
            value: d,
            step_size: step,
        });
        if span <= 8.0 {
            for k in 2..10 {
                let v = d + (k as f64).log10();
                if v > lo && v < hi {
                    out.push(GridMark {
                        value: v,
                        step_size: 0.1,
                    });
                }
            }
        }
        d += step;
    }
    out
}

/// The label of a decade mark (none for the faint ones): 0.01 .. 1000 written out,
/// beyond that as 1e-5 or 1e6 (the default fonts lack superscript minus).
pub fn decade_label(mark: GridMark) -> String {
    if mark.step_size < 0.5 {
        return String::new();
    }
    let n = mark.value.round() as i32;
    match n {
        -2..=-1 => format!("{:.*}", (-n) as usize, 10f64.powi(n)),
        0..=3 => format!("{}", 10i64.pow(n as u32)),
        _ => format!("1e{n}"),
    }
}

/// A value for readouts: 4 significant digits, exponent form when needed.
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-2..1e4).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decade_labels_read_as_values() {
        let m = |value, step_size| GridMark { value, step_size };
        assert_eq!(decade_label(m(-2.0, 1.0)), "0.01");
        assert_eq!(decade_label(m(0.0, 1.0)), "1");
        assert_eq!(decade_label(m(3.0, 1.0)), "1000");
        assert_eq!(decade_label(m(-7.0, 1.0)), "1e-7");
        assert_eq!(decade_label(m(0.301, 0.1)), "");
        assert_eq!(number(0.012345), "0.01235");
        assert_eq!(number(2.5e-7), "2.500e-7");
    }
}
