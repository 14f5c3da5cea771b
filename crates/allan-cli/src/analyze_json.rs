//! The JSON of `analyze` (the stable contract, `docs/analyze.schema.json`), and the
//! `{"channels": [...]}` document `spectrum` and `dynamic` share.

use allan_core::units::report_unit;
use serde::Serialize;

use crate::result::{ChannelResult, coefficient_rows, rate_label};

/// `{"channels": [...]}`, pretty, with a final newline: the JSON of `analyze`, `spectrum`
/// and `dynamic`.
pub fn channels_json<T: Serialize>(channels: Vec<T>) -> serde_json::Result<String> {
    #[derive(Serialize)]
    struct JsonDoc<T> {
        channels: Vec<T>,
    }
    let mut s = serde_json::to_string_pretty(&JsonDoc { channels })?;
    s.push('\n');
    Ok(s)
}

#[derive(Serialize)]
struct JsonChannel<'a> {
    file: &'a str,
    name: &'a str,
    dt: f64,
    samples: usize,
    input: &'static str,
    estimator: &'static str,
    rate_unit: String,
    confidence: Option<f64>,
    tau: Vec<f64>,
    avar: Vec<f64>,
    terms_count: Vec<usize>,
    rel_error: Vec<f64>,
    alpha: Vec<Option<i32>>,
    edf: Vec<Option<f64>>,
    ci_low: Vec<Option<f64>>,
    ci_high: Vec<Option<f64>>,
    fit_used: Vec<bool>,
    /// The points left out of the fit as band-limited (the sensor's filter pulls them
    /// below it): true where one was.
    band_limited: Vec<bool>,
    /// Samples the rate was pre-averaged over at each point (1: the full data).
    averaged: Vec<usize>,
    fit: JsonFit,
    /// The classic readings beside the fit (channel units; null where undefined).
    readouts: crate::readout_json::JsonReadouts,
    /// The tangent read-off per fitted term (an upper bound; null where no point qualifies).
    tangents: std::collections::BTreeMap<String, Option<f64>>,
    /// What preprocessing did (only when asked for).
    #[serde(skip_serializing_if = "Option::is_none")]
    preprocess: Option<crate::preprocess_args::JsonPreprocess>,
    /// A followed recording's targets: where each stands now (only with --follow).
    #[serde(skip_serializing_if = "Option::is_none")]
    targets: Option<Vec<JsonTarget>>,
    /// The noise model fitted beside the polynomial (only with --model).
    #[serde(skip_serializing_if = "Option::is_none")]
    model: Option<crate::model_json::JsonModel>,
}

/// One target of a followed recording.
#[derive(Serialize)]
pub struct JsonTarget {
    term: String,
    /// The relative standard uncertainty wanted.
    target: f64,
    /// The uncertainty predicted for the record so far (null: the term is not resolved).
    uncertainty: Option<f64>,
    /// Seconds still to record (0: met; null: not resolved, or beyond the planner's 2^34
    /// samples).
    seconds_needed: Option<f64>,
    met: bool,
}

impl JsonTarget {
    pub fn new(s: &allan_core::plan::TargetStatus, dt_s: f64) -> Self {
        Self {
            term: s.term.to_string(),
            target: s.target,
            uncertainty: s.now,
            seconds_needed: s.samples_needed.map(|n| n as f64 * dt_s),
            met: s.met(),
        }
    }
}

/// The state of a followed recording at one update.
#[derive(Serialize)]
pub struct JsonFollow {
    pub file: String,
    /// `following`, or `final` for the last update (the batch analysis of the whole file).
    pub state: &'static str,
    /// Updates so far, this one included.
    pub update: u64,
    pub samples: usize,
    pub recorded_s: f64,
    pub bytes_read: u64,
    /// Why the file was followed again from its start since the last update.
    pub restarts: Vec<String>,
    /// Each channel's record length its fit was made on: a fit is made again only when a
    /// point it uses has moved by 0.1 % or the record grown by 1 % (the final update's fits
    /// are of the whole file).
    pub fit_samples: Vec<usize>,
}

#[derive(Serialize)]
struct JsonFit {
    method: &'static str,
    terms: String,
    objective: f64,
    coefficients: std::collections::BTreeMap<String, Option<f64>>,
    coefficient_units: std::collections::BTreeMap<String, String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    report: Option<std::collections::BTreeMap<String, JsonQuantity>>,
    residuals: Vec<Option<f64>>,
    /// The largest |ln residual| of the used points in their standard errors.
    misfit: f64,
    /// Whether that is beyond 3: the fitted curve misses its points.
    misses_points: bool,
    /// Terms asked for that the estimator cannot estimate (no coefficient).
    not_estimable: String,
}

#[derive(Serialize)]
struct JsonQuantity {
    value: Option<f64>,
    unit: &'static str,
}

pub fn json(results: &[ChannelResult]) -> serde_json::Result<String> {
    channels_json(json_channels(results, None))
}

/// The list `channels` of [`json`] as a value (the numbers the text would spell, without
/// the text: Python's `analyze`).
pub fn channels_value(results: &[ChannelResult]) -> serde_json::Result<serde_json::Value> {
    serde_json::to_value(json_channels(results, None))
}

/// One document on one line (the channels of [`json`]), with a followed recording's
/// targets (one list per channel) and state.
pub fn json_line(
    results: &[ChannelResult],
    follow: Option<(Vec<Vec<JsonTarget>>, JsonFollow)>,
) -> serde_json::Result<String> {
    #[derive(Serialize)]
    struct Line<'a> {
        channels: Vec<JsonChannel<'a>>,
        #[serde(skip_serializing_if = "Option::is_none")]
        follow: Option<JsonFollow>,
    }
    let (targets, follow) = follow.map_or((None, None), |(t, f)| (Some(t), Some(f)));
    let mut s = serde_json::to_string(&Line {
        channels: json_channels(results, targets),
        follow,
    })?;
    s.push('\n');
    Ok(s)
}

/// One channel's fit as its `analyze --format json` document has it: the fields of `fit`,
/// with the channel's `fit_used`, `readouts` and `tangents` beside them.
pub fn fit_json(r: &ChannelResult) -> serde_json::Result<serde_json::Value> {
    use serde::ser::Error;
    let channel = json_channels(std::slice::from_ref(r), None).remove(0);
    let serde_json::Value::Object(mut all) = serde_json::to_value(channel)? else {
        return Err(serde_json::Error::custom("a channel's JSON is an object"));
    };
    let Some(serde_json::Value::Object(mut fit)) = all.remove("fit") else {
        return Err(serde_json::Error::custom("a channel's JSON has its fit"));
    };
    for key in ["fit_used", "band_limited", "readouts", "tangents"] {
        if let Some(v) = all.remove(key) {
            fit.insert(key.to_owned(), v);
        }
    }
    Ok(serde_json::Value::Object(fit))
}

fn json_channels(
    results: &[ChannelResult],
    targets: Option<Vec<Vec<JsonTarget>>>,
) -> Vec<JsonChannel<'_>> {
    let mut targets = targets.map(Vec::into_iter);
    results
        .iter()
        .map(|r| {
            let unit = r.unit.as_ref();
            let rate = rate_label(unit);
            let pts = &r.curve.points;
            let rows = coefficient_rows(r);
            let coefficients = rows
                .iter()
                .map(|row| (row.term.to_string(), row.value))
                .collect();
            let coefficient_units = rows
                .iter()
                .map(|row| (row.term.to_string(), row.unit.clone()))
                .collect();
            let report = unit.map(|u| {
                rows.iter()
                    .map(|row| {
                        let (label, _) = report_unit(u.sensor, row.term);
                        let value = row.report.as_ref().map(|q| q.value);
                        (row.term.to_string(), JsonQuantity { value, unit: label })
                    })
                    .collect()
            });
            JsonChannel {
                file: &r.file,
                name: &r.name,
                dt: r.curve.dt_s,
                samples: r.samples,
                input: r.curve.kind.as_str(),
                estimator: r.curve.estimator.as_str(),
                rate_unit: rate,
                confidence: r.curve.confidence,
                tau: pts.iter().map(|p| p.tau_s).collect(),
                avar: pts.iter().map(|p| p.avar).collect(),
                terms_count: pts.iter().map(|p| p.terms).collect(),
                rel_error: pts.iter().map(|p| p.rel_error).collect(),
                alpha: pts.iter().map(|p| p.alpha).collect(),
                edf: pts.iter().map(|p| p.edf).collect(),
                ci_low: pts.iter().map(|p| p.ci.map(|c| c.0)).collect(),
                ci_high: pts.iter().map(|p| p.ci.map(|c| c.1)).collect(),
                fit_used: r.fit.used.clone(),
                band_limited: allan_core::fit::left_out(&r.curve, &r.fit, &r.fit_options)
                    .into_iter()
                    .map(|w| w == Some(allan_core::fit::LeftOut::BandLimited))
                    .collect(),
                averaged: pts.iter().map(|p| p.averaged).collect(),
                model: r
                    .model
                    .as_ref()
                    .map(|m| crate::model_json::JsonModel::of(r, m)),
                fit: JsonFit {
                    method: r.fit.method.as_str(),
                    terms: r.fit.terms.to_string(),
                    objective: r.fit.objective,
                    coefficients,
                    coefficient_units,
                    report,
                    residuals: r.fit.residuals.clone(),
                    misfit: r.fit.misfit,
                    misses_points: r.fit.misses_points(),
                    not_estimable: r.fit.not_estimable.to_string(),
                },
                readouts: crate::readout_json::readouts(&r.curve, &r.fit, r.fit_options.max_error),
                tangents: crate::readout_json::tangents(&r.curve, &r.fit, r.fit_options.max_error),
                preprocess: r.preprocess.as_ref().map(Into::into),
                targets: targets.as_mut().and_then(Iterator::next),
            }
        })
        .collect()
}
