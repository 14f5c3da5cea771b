//! The readings beside a fit in `analyze --format json`: `readouts` (N on the -1/2 line at
//! 1 s, K on the +1/2 line at 3 s, the deviation's minimum, its tau, and B from it) and
//! `tangents` (each fitted term's IEEE 952 read-off), in the channel's units, null where
//! undefined ([`allan_core::readout`]).

use std::collections::BTreeMap;

use allan_core::readout::{readouts as read, tangent};
use allan_core::{AllanVariance, Fit};
use serde::Serialize;

#[derive(Serialize)]
pub struct JsonReadouts {
    #[serde(rename = "N_at_1s")]
    n_at_1s: Option<f64>,
    #[serde(rename = "K_at_3s")]
    k_at_3s: Option<f64>,
    adev_min: Option<f64>,
    tau_adev_min: Option<f64>,
    #[serde(rename = "B_from_min")]
    b_from_min: Option<f64>,
}

pub fn readouts(curve: &AllanVariance, fit: &Fit, max_error: f64) -> JsonReadouts {
    let r = read(curve, fit, max_error);
    JsonReadouts {
        n_at_1s: r.n_at_1s,
        k_at_3s: r.k_at_3s,
        adev_min: r.adev_min,
        tau_adev_min: r.tau_adev_min_s,
        b_from_min: r.b_from_min,
    }
}

pub fn tangents(curve: &AllanVariance, fit: &Fit, max_error: f64) -> BTreeMap<String, Option<f64>> {
    fit.terms
        .iter()
        .map(|t| {
            let c = tangent(curve, fit, t, max_error).map(|tg| tg.coefficient);
            (t.to_string(), c)
        })
        .collect()
}
