//! What a variance plot is drawn from: the curves (with their colour and drawn unit) and
//! the style (quantity, method, bound, what is shown).

use allan_core::AllanVariance;
use allan_core::fit::FitMethod;
use allan_core::units::RateUnit;
use egui::Color32;

use crate::app::model::keys::CurveId;
use crate::app::model::settings::other_method;
use crate::app::model::source::MethodFits;
use allan_report::figure::Plotted;
use allan_report::figure::{CurveInput, Panel, PanelStyle};

/// One curve as drawn.
pub struct PlotCurve<'a> {
    /// The run drawn; `None` for a channel's mean over its runs (not fitted, not chosen).
    pub id: Option<CurveId>,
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
    pub quantity: Plotted,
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
    /// Limits typed by the user, applied this frame (the plot keeps them until a pan,
    /// zoom, reset or new data extent).
    pub set_limits: Option<crate::app::plot::limits::AxisLimits>,
}

impl PlotStyle<'_> {
    /// The drawn y of a variance: log10 sigma^2, or log10 sigma.
    pub fn y(&self, avar: f64) -> f64 {
        self.quantity.y(avar)
    }
}

/// Width of the y axes (points), the same for the curves and residual plots so that their
/// tau axes line up.
pub const Y_AXIS_WIDTH: f32 = 64.0;

/// The plot model of `curves` drawn as `style` says: the same one the print figures draw.
pub fn panel(curves: &[PlotCurve<'_>], style: &PlotStyle<'_>) -> Panel {
    let methods = [style.method, other_method(style.method)];
    let inputs: Vec<CurveInput<'_>> = curves
        .iter()
        .map(|c| CurveInput {
            name: c.name.clone(),
            rgb: [c.color.r(), c.color.g(), c.color.b()],
            curve: c.curve,
            fits: methods.map(|m| c.fits.and_then(|f| f.get(m))),
            unit: c.unit,
            k2: c.k2,
        })
        .collect();
    Panel::build(
        &inputs,
        &PanelStyle {
            quantity: style.quantity,
            max_error: style.max_error,
            intervals: style.intervals,
            terms: style.terms,
            tangents: style.tangents,
            decorated: curves
                .iter()
                .position(|c| c.id.is_some() && c.id == style.decorated),
        },
    )
}
