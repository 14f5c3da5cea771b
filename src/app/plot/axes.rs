//! Log axes for `egui_plot`, which has none: values are plotted as log10, grid lines fall on
//! decades (strong) and on 2..9 times a decade (faint), and labels read as the values.

use egui_plot::{GridInput, GridMark, Plot, PlotUi};

use crate::app::plot::drawn::Y_AXIS_WIDTH;

/// `plot` with log10 axes on both sides (decade grids and labels), the axis titles, the
/// y axis's fixed width (plots above each other line up) and no box zoom.
pub fn log_log<'a>(plot: Plot<'a>, x_label: &str, y_label: String) -> Plot<'a> {
    plot.x_axis_label(x_label.to_owned())
        .y_axis_label(y_label)
        .y_axis_min_width(Y_AXIS_WIDTH)
        .x_grid_spacer(decade_marks_x)
        .y_grid_spacer(decade_marks_y)
        .x_axis_formatter(|m, _| decade_label(m))
        .y_axis_formatter(|m, _| decade_label(m))
        .allow_boxed_zoom(false)
        .allow_scroll(false)
}

/// What the toolbar says: the wheel zooms about the pointer (both axes; a notch about
/// 15 %), drag pans. `egui_plot` itself pans on the wheel and zooms on Ctrl+wheel (kept);
/// plots built here set `allow_scroll(false)` and call this in their closure.
pub fn zoom_on_wheel(pui: &mut PlotUi<'_>) {
    zoom_axes_on_wheel(pui, [true, true]);
}

/// As [`zoom_on_wheel`], of the axes `[x, y]` asked for only (a time trace zooms in time).
pub fn zoom_axes_on_wheel(pui: &mut PlotUi<'_>, [x, y]: [bool; 2]) {
    if !pui.response().hovered() {
        return;
    }
    let delta = pui.ctx().input(|i| i.smooth_scroll_delta);
    let notch = if delta.y != 0.0 { delta.y } else { delta.x };
    if notch != 0.0 {
        let factor = (notch * 0.003).exp();
        let along = |zoom: bool| if zoom { factor } else { 1.0 };
        pui.zoom_bounds_around_hovered(egui::vec2(along(x), along(y)));
    }
}

/// Points per plot unit that `egui_plot`'s `base_step_size` stands for (its default minimum
/// grid spacing, 8 points).
const GRID_SPACING_MIN: f64 = 8.0;

/// Decade marks of a log10 tau axis: labelled steps at least 64 points apart (`egui_plot`
/// labels an x step only from 60 points).
pub fn decade_marks_x(input: GridInput) -> Vec<GridMark> {
    decade_marks(input, 64.0)
}

/// Decade marks of a log10 variance axis: labelled steps at least 22 points apart.
pub fn decade_marks_y(input: GridInput) -> Vec<GridMark> {
    decade_marks(input, 22.0)
}

/// Grid marks of a log10 axis, the labelled ones every 1, 2, 3, 5 or 10 decades so that
/// they are `min_points` apart. Marks within 4 % of an end are left out: their labels
/// would stick out of the plot and print over a neighbouring plot's.
#[allow(
    clippy::needless_pass_by_value,
    reason = "egui_plot's grid spacer signature"
)]
pub fn decade_marks(input: GridInput, min_points: f64) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return Vec::new();
    }
    let span = hi - lo;
    let inside = |v: f64| v > lo + 0.04 * span && v < hi - 0.04 * span;
    let points_per_decade = GRID_SPACING_MIN / input.base_step_size.max(1e-12);
    let step = [1.0, 2.0, 3.0, 5.0, 10.0]
        .into_iter()
        .find(|s| s * points_per_decade >= min_points)
        .unwrap_or(10.0);
    let mut out = Vec::new();
    let mut d = (lo / step).floor() * step;
    while d <= hi + 1e-9 {
        if inside(d) {
            out.push(GridMark {
                value: d,
                step_size: step,
            });
        }
        if step == 1.0 && points_per_decade > 40.0 {
            for k in 2..10 {
                let v = d + f64::from(k).log10();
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
    // Less than two decades labelled (axis limits within a decade or two, e.g. 10 .. 100):
    // the 2 and 5 of each decade are labelled too (every digit where there is room), so
    // the axis never reads without numbers.
    let labelled = out.iter().filter(|m| m.step_size >= 1.0).count();
    if labelled < 2 && span < 2.5 {
        let digits: &[u32] = if points_per_decade * span > 6.0 * min_points {
            &[2, 3, 4, 5, 6, 7, 8, 9]
        } else {
            &[2, 5]
        };
        let mut d = lo.floor();
        while d <= hi {
            for &k in digits {
                let v = d + f64::from(k).log10();
                if inside(v) {
                    out.retain(|m| (m.value - v).abs() > 1e-9);
                    out.push(GridMark {
                        value: v,
                        step_size: SUB_DECADE,
                    });
                }
            }
            d += 1.0;
        }
    }
    out
}

/// The step size that marks a labelled mark within a decade (2 or 5 times a power of ten).
const SUB_DECADE: f64 = 0.5;

/// The label of a decade mark (none for the faint ones): 0.01 .. 1000 written out,
/// beyond that as 1e-5 or 1e6 (the default fonts lack superscript minus); a labelled mark
/// within a decade as its value (20, 0.05, 2e-7).
pub fn decade_label(mark: GridMark) -> String {
    if mark.step_size < SUB_DECADE {
        return String::new();
    }
    if mark.step_size < 1.0 {
        let v = 10f64.powf(mark.value);
        let n = mark.value.floor() as i32;
        let digit = (v / 10f64.powi(n)).round();
        return match n {
            -3..=-1 => format!("{:.*}", (-n) as usize, v),
            0..=4 => format!("{}", digit as i64 * 10i64.pow(n as u32)),
            _ => format!("{digit}e{n}"),
        };
    }
    allan_report::figure::decade_text(mark.value)
}

/// Tick marks of a linear axis (the residuals): about five, at least 24 points apart, at
/// 1, 2 or 5 times a power of ten, none within 4 % of an end.
#[allow(
    clippy::needless_pass_by_value,
    reason = "egui_plot's grid spacer signature"
)]
pub fn linear_marks(input: GridInput) -> Vec<GridMark> {
    let (lo, hi) = input.bounds;
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return Vec::new();
    }
    let span = hi - lo;
    let raw = (span / 5.0).max(24.0 * input.base_step_size.max(1e-12) / GRID_SPACING_MIN);
    let step = allan_report::figure::nice_step(raw);
    // Whole multiples of the step (no summed rounding: 0 is 0, never -1e-17).
    let (first, last) = ((lo / step).ceil() as i64, (hi / step).floor() as i64);
    (first..=last)
        .map(|k| k as f64 * step)
        .filter(|v| *v > lo + 0.04 * span && *v < hi - 0.04 * span)
        .map(|value| GridMark {
            value,
            step_size: step,
        })
        .collect()
}

/// A linear tick's label with the decimals its step needs (0.005 steps: three); never
/// "-0".
pub fn linear_label(mark: GridMark) -> String {
    let decimals = (-mark.step_size.log10().floor()).max(0.0) as usize;
    let text = format!("{:.*}", decimals, mark.value);
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_owned(),
        _ => text,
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
    }

    #[test]
    fn a_span_within_two_decades_keeps_labels() {
        // Axis limits y 10 .. 100 on 300 points: 2 and 5 (or every digit) labelled.
        let marks = decade_marks_y(GridInput {
            bounds: (1.0, 2.0),
            base_step_size: 8.0 / 300.0,
        });
        let labels: Vec<String> = marks
            .into_iter()
            .map(decade_label)
            .filter(|l| !l.is_empty())
            .collect();
        assert!(labels.contains(&"20".to_owned()), "{labels:?}");
        assert!(labels.contains(&"50".to_owned()), "{labels:?}");
        let m = |value: f64| GridMark {
            value: value.log10(),
            step_size: SUB_DECADE,
        };
        assert_eq!(decade_label(m(0.05)), "0.05");
        assert_eq!(decade_label(m(2e-7)), "2e-7");
        assert_eq!(decade_label(m(3000.0)), "3000");
    }

    #[test]
    fn linear_ticks_are_multiples_and_never_minus_zero() {
        let marks = linear_marks(GridInput {
            bounds: (-0.0123, 0.0111),
            base_step_size: 1e-6,
        });
        let labels: Vec<String> = marks.into_iter().map(linear_label).collect();
        assert_eq!(labels, ["-0.010", "-0.005", "0.000", "0.005", "0.010"]);
        let m = |value, step_size| GridMark { value, step_size };
        assert_eq!(linear_label(m(-1e-17, 0.2)), "0.0");
        assert_eq!(linear_label(m(-0.4, 0.2)), "-0.4");
        assert_eq!(linear_label(m(20.0, 10.0)), "20");
    }

    #[test]
    fn no_labelled_mark_at_the_ends() {
        // 5 decades on 800 points: every decade labelled.
        let marks = decade_marks_x(GridInput {
            bounds: (-3.0, 2.0),
            base_step_size: 5.0 * 8.0 / 800.0,
        });
        let decades: Vec<f64> = marks
            .iter()
            .filter(|m| m.step_size >= 1.0)
            .map(|m| m.value)
            .collect();
        assert_eq!(decades, vec![-2.0, -1.0, 0.0, 1.0]);
        // 9 decades on 130 points (14 per decade): every second decade is 29 points apart,
        // enough for the y axis (22).
        let marks = decade_marks_y(GridInput {
            bounds: (-16.0, -7.0),
            base_step_size: 9.0 * 8.0 / 130.0,
        });
        let steps: Vec<f64> = marks
            .iter()
            .filter(|m| m.step_size >= 1.0)
            .map(|m| m.step_size)
            .collect();
        assert!(
            !steps.is_empty() && steps.iter().all(|&s| s == 2.0),
            "{steps:?}"
        );
        let lin = linear_marks(GridInput {
            bounds: (-1.0, 1.0),
            base_step_size: 0.1,
        });
        let v: Vec<f64> = lin.iter().map(|m| m.value).collect();
        assert_eq!(v, vec![-0.5, 0.0, 0.5]);
    }
}
