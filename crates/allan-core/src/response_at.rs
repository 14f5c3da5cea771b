//! A curve's model between its points: each estimator's response interpolated to any tau
//! (the responses themselves are `response.rs`'s, computed at each point by `analysis`).

use crate::analysis::AllanVariance;
use crate::model::Coefficients;

impl AllanVariance {
    /// The estimator's response to each term at any `tau` (for drawing its model between
    /// the points): interpolated on log-log axes between the nearest points below and above
    /// (linearly where a response is 0), the nearest point's outside the curve.
    pub fn response_at(&self, tau_s: f64) -> [f64; 5] {
        let pts = &self.points;
        let sorted = pts.windows(2).all(|w| w[0].tau_s <= w[1].tau_s);
        // The nearest points below and above (the grids are ascending; any other order is
        // searched through).
        let (below, above) = if sorted {
            let k = pts.partition_point(|p| p.tau_s <= tau_s);
            let below = k.checked_sub(1).map(|i| &pts[i]);
            let above = pts[k.saturating_sub(1)..].iter().find(|p| p.tau_s >= tau_s);
            (below, above)
        } else {
            (
                pts.iter()
                    .filter(|p| p.tau_s <= tau_s)
                    .max_by(|a, b| a.tau_s.total_cmp(&b.tau_s)),
                pts.iter()
                    .filter(|p| p.tau_s >= tau_s)
                    .min_by(|a, b| a.tau_s.total_cmp(&b.tau_s)),
            )
        };
        match (below, above) {
            (Some(a), Some(b)) if b.tau_s > a.tau_s => {
                let f = (tau_s / a.tau_s).ln() / (b.tau_s / a.tau_s).ln();
                std::array::from_fn(|n| {
                    let (ra, rb) = (a.response[n], b.response[n]);
                    if ra == rb {
                        ra
                    } else if ra > 0.0 && rb > 0.0 {
                        (ra.ln() + f * (rb.ln() - ra.ln())).exp()
                    } else {
                        ra + f * (rb - ra)
                    }
                })
            }
            (Some(p), _) | (None, Some(p)) => p.response,
            (None, None) => [1.0; 5],
        }
    }

    /// What the curve's estimator expects at `tau` of the polynomial `coefficients`.
    pub fn model(&self, coefficients: &Coefficients, tau_s: f64) -> f64 {
        coefficients.model_with(tau_s, &self.response_at(tau_s))
    }
}
