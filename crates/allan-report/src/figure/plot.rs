//! The plot model both the window and the print figures draw: for each curve its points
//! (used filled, left out hollow), intervals, fitted polynomial and residuals; for the
//! decorated curve its term lines and tangents with their labels' candidate places. All in
//! plot coordinates: x = log10 tau (s), y = log10 sigma^2 or log10 sigma in the drawn unit.

use allan_core::AllanVariance;
use allan_core::units::to_report;

use super::input::{CurveInput, PanelStyle, Plotted};
use super::readoff::{fitted, overshoots, readout, tangent_label};
use super::tangent::tangent;

/// One curve as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// The curve's name in the legend.
    pub name: String,
    /// Its colour, sRGB.
    pub rgb: [u8; 3],
    /// Points the drawn method's fit used, `[log10 tau, y]`.
    pub filled: Vec<[f64; 2]>,
    /// Points it left out, `[log10 tau, y]`.
    pub hollow: Vec<[f64; 2]>,
    /// Vertical segments of the confidence intervals.
    pub intervals: Vec<[[f64; 2]; 2]>,
    /// The fitted polynomial over the curve's tau range and a margin (empty without a fit).
    pub model: Vec<[f64; 2]>,
    /// `ln sigma^2 - ln p^2` of the used points, of the drawn method and the one beside it.
    pub residuals: [Vec<[f64; 2]>; 2],
}

/// A term line (dashed) or a tangent (dotted).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkKind {
    /// One term of the fit alone (dashed).
    Term,
    /// A tangent, IEEE 952's slope read-off (dotted).
    Tangent,
}

/// A line of the decorated curve with its label.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// Term line or tangent.
    pub kind: MarkKind,
    /// The line, in plot coordinates.
    pub path: Vec<[f64; 2]>,
    /// Its label (the term and the value read off).
    pub text: String,
    /// Candidate label centres in order of preference: a plot point and a downward offset
    /// in text heights (the renderer scales it to its font).
    pub candidates: Vec<([f64; 2], f32)>,
}

/// A whole plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// The curves, in drawing order.
    pub traces: Vec<Trace>,
    /// The decorated curve's term lines and tangents.
    pub marks: Vec<Mark>,
    /// log10 tau range of the points and a margin.
    pub x_bounds: Option<(f64, f64)>,
    /// y range of the points and intervals (never of the term lines) and a margin.
    pub y_bounds: Option<(f64, f64)>,
    /// The decorated curve's name.
    pub decorated: Option<String>,
    /// Read-off lines of the decorated curve: fitted value and tangent bound per term.
    pub readout: Vec<String>,
    /// The confidence level of the intervals drawn (the curves'; `None`: none, or the
    /// curves' levels differ).
    pub confidence: Option<f64>,
}

/// log10 tau range of `curves` and 0.3 decades each side.
fn x_bounds<'a>(curves: impl IntoIterator<Item = &'a AllanVariance>) -> Option<(f64, f64)> {
    let (lo, hi) = curves
        .into_iter()
        .flat_map(|c| c.points.iter().map(|p| p.tau_s.log10()))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    (lo < hi).then_some((lo - 0.3, hi + 0.3))
}

fn y_bounds(curves: &[CurveInput<'_>], q: Plotted) -> Option<(f64, f64)> {
    let values = curves.iter().flat_map(|c| {
        c.curve.points.iter().flat_map(move |p| {
            let (lo, hi) = p.ci.unwrap_or((p.avar, p.avar));
            [p.avar, lo, hi]
                .into_iter()
                .filter(|v| *v > 0.0 && v.is_finite())
                .map(move |v| q.y(v * c.k2))
        })
    });
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let margin = 0.08 * (hi - lo).max(0.5);
    (lo <= hi).then_some((lo - margin, hi + margin))
}

fn trace(c: &CurveInput<'_>, style: &PanelStyle) -> Trace {
    let q = style.quantity;
    let pts = &c.curve.points;
    let used = |i: usize| match c.fits[0] {
        Some(f) => f.used.get(i).copied().unwrap_or(false),
        None => pts[i].rel_error <= style.max_error,
    };
    let at = |i: usize| [pts[i].tau_s.log10(), q.y(pts[i].avar * c.k2)];
    let intervals = pts
        .iter()
        .filter(|_| style.intervals)
        .filter_map(|p| {
            let (lo, hi) = p.ci.filter(|(lo, _)| *lo > 0.0)?;
            let x = p.tau_s.log10();
            Some([[x, q.y(lo * c.k2)], [x, q.y(hi * c.k2)]])
        })
        .collect();
    let model = match (c.fits[0], x_bounds([c.curve])) {
        (Some(f), Some((x0, x1))) => (0..200)
            .map(|i| x0 + (x1 - x0) * f64::from(i) / 199.0)
            .map(|x| [x, q.y(c.curve.model(&f.coefficients, 10f64.powf(x)) * c.k2)])
            .collect(),
        _ => Vec::new(),
    };
    let residuals = c.fits.map(|f| {
        f.map(|f| {
            pts.iter()
                .zip(&f.residuals)
                .zip(&f.used)
                .filter(|(_, used)| **used)
                .filter_map(|((p, r), _)| r.map(|r| [p.tau_s.log10(), r]))
                .collect()
        })
        .unwrap_or_default()
    });
    Trace {
        name: c.name.clone(),
        rgb: c.rgb,
        filled: (0..pts.len()).filter(|&i| used(i)).map(at).collect(),
        hollow: (0..pts.len()).filter(|&i| !used(i)).map(at).collect(),
        intervals,
        model,
        residuals,
    }
}

/// The term lines and tangents of `c` over the log10 tau range `x0..x1`, term lines kept
/// within a decade of the y range `y0..y1`.
fn marks(
    c: &CurveInput<'_>,
    style: &PanelStyle,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Vec<Mark> {
    let Some(fit) = c.fits[0] else {
        return Vec::new();
    };
    let q = style.quantity;
    let xs: Vec<f64> = (0..=60)
        .map(|i| x0 + (x1 - x0) * f64::from(i) / 60.0)
        .collect();
    let mut out = Vec::new();
    for term in fit.terms.iter().filter(|_| style.terms) {
        let Some(coef) = fit.coefficients.get(term).filter(|&v| v > 0.0) else {
            continue;
        };
        // The term's model under the curve's estimator (its straight line for OAVAR).
        let alone = |x: f64| {
            let tau = 10f64.powf(x);
            term.value(coef, tau) * c.curve.response_at(tau)[term.index()]
        };
        let y = |x: f64| q.y(alone(x) * c.k2);
        let path = xs
            .iter()
            .map(|&x| [x, y(x)])
            .filter(|p| p[1] > y0 - 1.0 && p[1] < y1 + 1.0)
            .collect();
        // Below the term's line, nearest first to where the term dominates the fit (there
        // the line meets the curve, so not at it).
        let share = |x: f64| alone(x) / c.curve.model(&fit.coefficients, 10f64.powf(x));
        let home = xs
            .iter()
            .copied()
            .max_by(|a, b| share(*a).total_cmp(&share(*b)))
            .unwrap_or(x0);
        let mut cands: Vec<f64> = xs.iter().copied().filter(|&x| share(x) < 0.5).collect();
        cands.sort_by(|a, b| (a - home).abs().total_cmp(&(b - home).abs()));
        // Below first, then above (where the line crowds the curve's floor).
        let candidates = [0.7, 1.7, 2.7, -0.7, -1.7, -2.7]
            .iter()
            .flat_map(|&dy| cands.iter().map(move |&x| ([x, y(x)], dy)))
            .collect();
        let slope = q.slope_factor() * f64::from(term.exponent());
        out.push(Mark {
            kind: MarkKind::Term,
            path,
            text: format!("{} ({slope:+})", term.letter()),
            candidates,
        });
    }
    for term in fit.terms.iter().filter(|_| style.tangents) {
        let Some(tg) = tangent(c.curve, fit, term, style.max_error) else {
            continue;
        };
        let y = |x: f64| q.y(10f64.powf(tg.at(c.curve, x)) * c.k2);
        let r = to_report(c.unit, term, tg.coefficient);
        let candidates = [0.9, 1.9, 2.9, 3.9, -0.9, -1.9, -2.9, -3.9]
            .iter()
            .flat_map(|&dy| {
                (0..12).flat_map(move |k| [(f64::from(k) * 0.08, dy), (-f64::from(k) * 0.08, dy)])
            })
            .map(|(dx, dy)| ([tg.log_tau + dx, y(tg.log_tau + dx)], dy))
            .collect();
        out.push(Mark {
            kind: MarkKind::Tangent,
            path: [tg.log_tau - 1.0, tg.log_tau + 1.0]
                .iter()
                .map(|&x| [x, y(x)])
                .collect(),
            text: tangent_label(
                term,
                r.value,
                overshoots(c.curve, &tg, fitted(fit, c.unit, term), r.value),
                r.unit,
            ),
            candidates,
        });
    }
    out
}

/// The one level of `levels`, `None` when there is none or they differ.
fn one_level(mut levels: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let first = levels.next()??;
    levels.all(|l| l == Some(first)).then_some(first)
}

impl Panel {
    /// The plot of `curves` drawn as `style` says.
    pub fn build(curves: &[CurveInput<'_>], style: &PanelStyle) -> Self {
        let x_bounds = x_bounds(curves.iter().map(|c| c.curve));
        let y_bounds = y_bounds(curves, style.quantity);
        let decorated = style.decorated.and_then(|i| curves.get(i));
        let marks = match (decorated, x_bounds, y_bounds) {
            (Some(c), Some(xb), Some(yb)) => marks(c, style, xb, yb),
            _ => Vec::new(),
        };
        Self {
            traces: curves.iter().map(|c| trace(c, style)).collect(),
            marks,
            x_bounds,
            y_bounds,
            decorated: decorated.map(|c| c.name.clone()),
            readout: decorated.map(|c| readout(c, style)).unwrap_or_default(),
            confidence: one_level(curves.iter().map(|c| c.curve.confidence)),
        }
    }

    /// Every measured point (labels never cover one).
    pub fn points(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.traces
            .iter()
            .flat_map(|t| t.filled.iter().chain(&t.hollow).copied())
    }

    /// Points along the fitted lines, term lines and tangents (labels keep off them where
    /// they can): each segment sampled every 0.05 decade.
    pub fn model_points(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        let paths = self
            .traces
            .iter()
            .map(|t| &t.model)
            .chain(self.marks.iter().map(|m| &m.path));
        paths.flat_map(|path| {
            path.windows(2).flat_map(|w| {
                let n = ((w[1][0] - w[0][0]).abs() / 0.05).ceil().max(1.0) as usize;
                (0..n).map(move |k| {
                    let f = k as f64 / n as f64;
                    [
                        w[0][0] + f * (w[1][0] - w[0][0]),
                        w[0][1] + f * (w[1][1] - w[0][1]),
                    ]
                })
            })
        })
    }
}

#[cfg(test)]
#[path = "plot_tests.rs"]
mod tests;
