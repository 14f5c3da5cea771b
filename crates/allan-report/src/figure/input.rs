//! What a plot is drawn from: the plotted quantity, each curve with its fits and unit,
//! and what is drawn of them.

use allan_core::AllanVariance;
use allan_core::fit::Fit;
use allan_core::units::RateUnit;
use serde::{Deserialize, Serialize};

/// The plotted quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Plotted {
    /// Allan variance sigma^2, slopes -2 .. +2.
    Variance,
    /// Allan deviation sigma, slopes -1 .. +1.
    Deviation,
}

impl Plotted {
    /// The drawn y of a variance: log10 sigma^2, or log10 sigma.
    pub fn y(self, avar: f64) -> f64 {
        self.slope_factor() * avar.log10()
    }

    /// Drawn slope per variance slope: 1 for sigma^2, 1/2 for sigma.
    pub fn slope_factor(self) -> f64 {
        match self {
            Self::Variance => 1.0,
            Self::Deviation => 0.5,
        }
    }

    /// The y-axis title for curves drawn in the rate units `units` (one title per unit).
    pub fn axis_title(self, units: &[&str]) -> String {
        let mut units: Vec<&str> = units.to_vec();
        units.sort_unstable();
        units.dedup();
        match self {
            Self::Variance if units.len() == 1 => format!("σ² (({})²)", units[0]),
            Self::Variance => {
                let squared: Vec<String> = units.iter().map(|u| format!("({u})²")).collect();
                format!("σ² ({})", squared.join(", "))
            }
            Self::Deviation => format!("σ ({})", units.join(", ")),
        }
    }
}

/// One curve to draw.
pub struct CurveInput<'a> {
    /// The curve's name in the legend.
    pub name: String,
    /// Its colour, sRGB.
    pub rgb: [u8; 3],
    /// The curve.
    pub curve: &'a AllanVariance,
    /// The fits of the drawn method and of the method beside it (its residuals only).
    pub fits: [Option<&'a Fit>; 2],
    /// The channel's rate unit (report units of the tangents' read-off).
    pub unit: &'a RateUnit,
    /// sigma^2 in the channel's unit times this is sigma^2 in the drawn unit.
    pub k2: f64,
}

/// What is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PanelStyle {
    /// Variance or deviation, and so the y axis.
    pub quantity: Plotted,
    /// Eq. (1) bound of the points the tangents may touch (and, without a fit, are used).
    pub max_error: f64,
    /// Whether the confidence intervals are drawn.
    pub intervals: bool,
    /// Whether the decorated curve's term lines are drawn.
    pub terms: bool,
    /// Whether the decorated curve's tangents are drawn.
    pub tangents: bool,
    /// The index of the curve whose term lines and tangents are drawn.
    pub decorated: Option<usize>,
}
