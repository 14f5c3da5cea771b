//! The window's IMU config export: the noise block of a visual-inertial estimator from the
//! chosen unit's three gyro and three accelerometer channels, made from the very fits of
//! the results table (its method, terms, bound and band-limited points): the mean over the
//! runs, or the chosen curve's run (the settings say which, and so does the file),
//! converted from the channels' units to SI, with the table's provenance at its head.

use allan_core::Term;
use allan_core::fit::Fit;
use allan_core::report::Report;
use allan_core::units::{RateUnit, SensorKind};

use crate::app::export::provenance;
use crate::app::model::Model;
use crate::app::model::jobs::Render;
use crate::app::model::settings::VioRuns;
use crate::app::model::source::Source;
use allan_report::vio::{AxisNoise, Coefficient, ImuNoise, config_text};

/// Multiplies a coefficient of a rate in `unit` into SI (rad/s or m/s^2 based).
fn si_factor(unit: &RateUnit) -> f64 {
    match unit.sensor {
        // A gyro unit's base is deg/s.
        SensorKind::Gyro => unit.to_base.to_radians(),
        SensorKind::Accelerometer => unit.to_base,
    }
}

/// One axis's N, K and B (coefficient units of its channel) from the table's fits of the
/// runs `runs`: the mean where every run resolves the term; K not resolved in a run is
/// bounded by the largest of the runs' fitted K and +1/2 tangent bounds.
pub fn table_axis(
    s: &Source,
    report: &Report,
    channel: usize,
    runs: &[usize],
) -> Result<AxisNoise, String> {
    let name = &s.unit.spec.channels[channel].name;
    let fits: Vec<(usize, &Fit)> = runs
        .iter()
        .map(|&r| Ok((r, &report.fits[r][channel].first().ok_or("no fit")?.fit)))
        .collect::<Result<_, String>>()?;
    let got = |f: &Fit, t: Term| f.coefficients.get(t).filter(|v| *v > 0.0);
    let mean = |t: Term| -> Option<f64> {
        let v: Option<Vec<f64>> = fits.iter().map(|(_, f)| got(f, t)).collect();
        v.map(|v| v.iter().sum::<f64>() / v.len() as f64)
    };
    let n = mean(Term::N).ok_or_else(|| {
        format!("{name}: the white noise N is not resolved in every run: no noise density to write")
    })?;
    let k = if let Some(k) = mean(Term::K) {
        Coefficient::Fitted(k)
    } else {
        let max_error = s.report.as_ref().map_or(0.1, |(_, k)| k.fit.max_error);
        let mut bound = 0.0f64;
        for &(r, f) in &fits {
            let value = if let Some(k) = got(f, Term::K) {
                k
            } else {
                let curve = s.analysed(r, channel)?;
                allan_core::readout::upper_bound(curve, f, Term::K, max_error)
                    .ok_or_else(|| {
                        format!(
                            "{name}, {}: K is not resolved and no point bounds it",
                            s.run_name(r)
                        )
                    })?
                    .coefficient
            };
            bound = bound.max(value);
        }
        Coefficient::Bound(
            bound,
            "the largest over the runs of the fitted K and the +1/2 tangent bound",
        )
    };
    Ok(AxisNoise {
        n,
        k,
        b: mean(Term::B),
    })
}

/// The unit an IMU config is made of (the chosen curve's, else the first) with its three
/// gyro and three accelerometer channels, or why there is none.
pub fn imu_axes(model: &Model) -> Result<(&Source, Vec<usize>, Vec<usize>), String> {
    let s = model
        .chosen_source()
        .ok_or("nothing to export: open an IMU recording first")?;
    let chans = &s.unit.spec.channels;
    let of = |k: SensorKind| -> Vec<usize> {
        (0..chans.len()).filter(|&c| chans[c].sensor == k).collect()
    };
    let (g, a) = (of(SensorKind::Gyro), of(SensorKind::Accelerometer));
    if g.len() != 3 || a.len() != 3 {
        return Err(format!(
            "{}: an IMU config needs 3 gyro and 3 accelerometer channels; the unit has {} and {}",
            s.name(),
            g.len(),
            a.len()
        ));
    }
    Ok((s, g, a))
}

/// The config text of the chosen curve's unit (else the first), as the settings say.
pub fn imu_config_render(model: &Model) -> Result<Render, String> {
    let (s, g, a) = imu_axes(model)?;
    let chans = &s.unit.spec.channels;
    let report = s.complete_report()?;
    let v = model.settings.vio;
    let runs: Vec<usize> = match v.runs {
        VioRuns::Mean => (0..s.runs()).collect(),
        VioRuns::Chosen => vec![
            model
                .selected
                .filter(|c| c.source == s.id)
                .map_or(0, |c| c.run),
        ],
    };
    let method = report.methods.first().map_or("", |m| m.label());
    let names: Vec<String> = runs.iter().map(|&r| s.run_name(r)).collect();
    let mut sources = vec![match runs.len() {
        1 => format!(
            "{}: the {method} fits of run {} as in the results table",
            s.name(),
            names[0]
        ),
        n => format!(
            "{}: the mean over its {n} runs ({}) of the {method} fits, as in the results table",
            s.name(),
            names.join(", ")
        ),
    }];
    sources.push(
        "(each value the mean of the runs' fitted values; a run that leaves N unresolved is \
         refused, B is given where every run resolves it, an unresolved K is bounded)"
            .to_owned(),
    );
    let noise: Vec<AxisNoise> = g
        .into_iter()
        .chain(a)
        .map(|c| {
            let k = si_factor(&chans[c].unit);
            let n = table_axis(s, report, c, &runs)?;
            Ok(AxisNoise {
                n: n.n * k,
                k: match n.k {
                    Coefficient::Fitted(x) => Coefficient::Fitted(x * k),
                    Coefficient::Bound(x, how) => Coefficient::Bound(x * k, how),
                },
                b: n.b.map(|b| b * k),
            })
        })
        .collect::<Result<_, String>>()?;
    let topic = match &s.unit.spec.format {
        allan_core::load::Format::Bag { topic } => topic.clone(),
        _ => None,
    };
    let dts: Vec<f64> = runs.iter().map(|&r| s.unit.runs[r].dt_s).collect();
    let rate_hz = dts.len() as f64 / dts.iter().sum::<f64>();
    let provenance = provenance::of_source(s)?;
    let rate_from = provenance.interval_line();
    let noise = ImuNoise {
        topic,
        rate_hz,
        sources,
        rate_from,
        method: report.methods.first().map_or("MPO", |m| m.label()),
        provenance: Vec::new(),
        axes: noise.try_into().map_err(|_| "six axes".to_owned())?,
    };
    Ok(Box::new(move || {
        let noise = ImuNoise {
            provenance: provenance.lines().map_err(|e| e.to_string())?,
            ..noise
        };
        let program = format!("Allan Studio {}", env!("CARGO_PKG_VERSION"));
        Ok(config_text(&noise, v.target, v.axes, v.inflate, &program)
            .0
            .into_bytes())
    }))
}
