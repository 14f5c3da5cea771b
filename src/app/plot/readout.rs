//! The hover readout of the variance plots: the nearest measured point wins (never a
//! line), with its tau, averaging factor, value and interval in the drawn unit, eq. (1)
//! error and the drawn fit's residual.

use egui_plot::{PlotPoint, PlotTransform};

use crate::app::plot::drawn::{PlotCurve, PlotStyle};
use allan_report::figure::Plotted;
use allan_report::figure::number;

/// Shows the nearest measured point (within 24 px of the pointer) of any curve: tau, m,
/// the value, its interval, the eq. (1) error and the residual of the drawn fit.
pub fn hover_readout(
    r: &egui::Response,
    t: &PlotTransform,
    curves: &[PlotCurve<'_>],
    style: &PlotStyle<'_>,
) {
    let Some(pointer) = r.hover_pos() else { return };
    let nearest = curves
        .iter()
        .flat_map(|c| {
            c.curve
                .points
                .iter()
                .enumerate()
                .map(move |(i, p)| (c, i, p))
        })
        .map(|(c, i, p)| {
            let s = t.position_from_point(&PlotPoint::new(p.tau_s.log10(), style.y(p.avar * c.k2)));
            (s.distance(pointer), s, c, i, p)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let Some((_, at, c, i, p)) = nearest.filter(|n| n.0 < 24.0) else {
        return;
    };
    r.ctx
        .layer_painter(egui::LayerId::new(egui::Order::Tooltip, r.id.with("ring")))
        .circle_stroke(at, 6.0, egui::Stroke::new(2.0, c.color));
    let u = c.shown_unit;
    let mut s = format!("{}\nτ = {} s (m = {})\n", c.name, number(p.tau_s), p.m);
    match style.quantity {
        Plotted::Variance => s += &format!("σ² = {} ({u})²", number(p.avar * c.k2)),
        Plotted::Deviation => s += &format!("σ = {} {u}", number((p.avar * c.k2).sqrt())),
    }
    if let Some((lo, hi)) = p.ci {
        s += &match style.quantity {
            Plotted::Variance => format!(
                "\ninterval {} .. {} ({u})²",
                number(lo * c.k2),
                number(hi * c.k2)
            ),
            Plotted::Deviation => format!(
                "\ninterval {} .. {} {u}",
                number((lo * c.k2).sqrt()),
                number((hi * c.k2).sqrt())
            ),
        };
    }
    if c.id.is_none() {
        // A mean over runs: its interval holds the runs' noise and their scatter.
        s += &format!(
            "\n(interval: the wider of χ² with EDF {:.0} and the runs' scatter)",
            p.edf.unwrap_or(f64::NAN)
        );
    } else {
        s += &format!("\neq. (1) error {:.1} %", 100.0 * p.rel_error);
    }
    if let Some(res) = c
        .fits
        .and_then(|f| f.get(style.method))
        .and_then(|f| f.residuals.get(i).copied().flatten())
    {
        s += &format!(
            "\nresidual ln σ² − ln p² ({}) {res:+.3}",
            style.method.label()
        );
    }
    egui::Tooltip::always_open(
        r.ctx.clone(),
        r.layer_id,
        r.id.with("readout"),
        egui::PopupAnchor::Pointer,
    )
    .show(|ui| ui.label(s));
}
