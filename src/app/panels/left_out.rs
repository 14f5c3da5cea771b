//! The points the fits left out as band-limited, counted and named beside a unit's table:
//! `band-limited points left out: G2 (2 per run, tau ≤ 0.02 s)`, each curve's taus on hover.

use allan_core::fit::{FitMethod, LeftOut, left_out};
use egui::RichText;

use crate::app::model::source::Source;

/// Per channel with any: its name, the band-limited points of each run (taus, s).
pub fn band_limited(s: &Source, method: FitMethod) -> Vec<(String, Vec<Vec<f64>>)> {
    (0..s.channels())
        .filter_map(|c| {
            let runs: Vec<Vec<f64>> = (0..s.runs())
                .map(|r| {
                    let (Some(curve), Some(fits)) = (s.curve(r, c), s.fits(r, c)) else {
                        return Vec::new();
                    };
                    let Some(fit) = fits.get(method) else {
                        return Vec::new();
                    };
                    curve
                        .points
                        .iter()
                        .zip(left_out(curve, fit, &fits.options))
                        .filter(|(_, w)| *w == Some(LeftOut::BandLimited))
                        .map(|(p, _)| p.tau_s)
                        .collect()
                })
                .collect();
            runs.iter()
                .any(|r| !r.is_empty())
                .then(|| (s.unit.spec.channels[c].name.clone(), runs))
        })
        .collect()
}

/// The note on the state line of `s` for the fits of `method` (the one drawn and judged).
pub fn ui(ui: &mut egui::Ui, s: &Source, method: FitMethod) {
    let found = band_limited(s, method);
    if found.is_empty() {
        return;
    }
    let short: Vec<String> = found
        .iter()
        .map(|(name, runs)| {
            let most = runs.iter().map(Vec::len).max().unwrap_or(0);
            let longest = runs.iter().flatten().copied().fold(0.0f64, f64::max);
            format!(
                "{name} ({most} point{}, τ ≤ {longest:.3} s)",
                if most == 1 { "" } else { "s" }
            )
        })
        .collect();
    let mut tip = String::from(
        "Short-tau points a sensor's filter pulls below the fit, left out of it (drawn \
         hollow); Fit panel: untick \"leave out band-limited points\" to fit them.\n",
    );
    for (name, runs) in &found {
        for (r, taus) in runs.iter().enumerate() {
            let t: Vec<String> = taus.iter().map(|t| format!("{t}")).collect();
            tip.push_str(&format!(
                "\n{name}, {}: {}",
                s.run_name(r),
                if t.is_empty() {
                    "none".to_owned()
                } else {
                    format!("τ = {} s", t.join(", "))
                }
            ));
        }
    }
    crate::app::widgets::elided(
        ui,
        RichText::new(format!(
            "· band-limited points left out: {}",
            short.join(", ")
        ))
        .weak(),
    )
    .on_hover_text(tip);
}

/// The channels whose outlier step replaced more than 1 % of a run's samples: named on the
/// state line in the warning colour (the Raw view shows where), so that a contaminated
/// run's numbers never read as clean.
pub fn contamination_ui(ui: &mut egui::Ui, s: &Source) {
    let mut named: Vec<String> = Vec::new();
    let mut tip = String::new();
    for run in 0..s.runs() {
        for channel in 0..s.channels() {
            let Some(w) = s
                .curve(run, channel)
                .and_then(|c| c.preprocess.as_ref()?.outliers.as_ref()?.contamination())
            else {
                continue;
            };
            let name = &s.unit.spec.channels[channel].name;
            if !named.contains(name) {
                named.push(name.clone());
            }
            tip.push_str(&format!("{name}, {}: {w}\n", s.run_name(run)));
        }
    }
    if named.is_empty() {
        return;
    }
    crate::app::widgets::elided(
        ui,
        RichText::new(format!(
            "· contamination: {} (over 1 % replaced as outliers)",
            named.join(", ")
        ))
        .color(ui.visuals().warn_fg_color),
    )
    .on_hover_text(tip.trim_end());
}
