//! What a variance plot is drawn from: the curves (with their colour and drawn unit) and
//! the style (quantity, method, bound, what is shown).

use allan_core::AllanVariance;
use allan_core::fit::FitMethod;
use allan_core::units::RateUnit;
use egui::Color32;

use super::command::CurveId;
use super::settings::Quantity;
use super::source::MethodFits;

/// One curve as drawn.
pub struct PlotCurve<'a> {
    pub id: CurveId,
    pub name: String,
    pub color: Color32,
    pub curve: &'a AllanVariance,
    pub fits: Option<&'a MethodFits>,
    /// The channel's rate unit (report units of the tangents' read-off).
    pub unit: &'a RateUnit,
    /// sigma^2 in the channel's unit times this is sigma^2 in the drawn unit.
    pub k2: f64,
    /// The rate unit the curve is drawn in.
    pub shown_unit: &'static str,
}

/// How the plot is drawn.
pub struct PlotStyle<'a> {
    pub quantity: Quantity,
    pub method: FitMethod,
    pub max_error: f64,
    pub tau_range: Option<(f64, f64)>,
    pub intervals: bool,
    pub terms: bool,
    pub tangents: bool,
    /// The curve the terms and tangents belong to.
    pub decorated: Option<CurveId>,
    pub y_label: String,
    /// Plots with the same link group share their x axis.
    pub link: &'a str,
    /// Back to the default bounds this frame.
    pub reset: bool,
}

impl PlotStyle<'_> {
    /// The drawn y of a variance: log10 sigma^2, or log10 sigma.
    pub fn y(&self, avar: f64) -> f64 {
        match self.quantity {
            Quantity::Variance => avar.log10(),
            Quantity::Deviation => 0.5 * avar.log10(),
        }
    }
}

/// Width of the y axes (points), the same for the curves and residual plots so that their
/// tau axes line up.
pub const Y_AXIS_WIDTH: f32 = 64.0;

/// The log10 tau range every plot of `curves` starts from: the points, a margin each side.
pub fn x_bounds(curves: &[PlotCurve<'_>]) -> Option<(f64, f64)> {
    let (lo, hi) = curves
        .iter()
        .flat_map(|c| c.curve.points.iter().map(|p| p.tau_s.log10()))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    (lo < hi).then_some((lo - 0.3, hi + 0.3))
}
