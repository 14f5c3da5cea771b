//! The window's IMU config export: the noise block of a visual-inertial estimator from the
//! chosen unit's three gyro and three accelerometer channels (their first run's curves, the
//! same MPO fit and bounds as `imu-config`), converted from the channels' units to SI.

use std::sync::Arc;

use allan_core::AllanVariance;
use allan_core::fit::FitOptions;
use allan_core::units::{RateUnit, SensorKind};

use crate::app::model::Model;
use crate::app::model::jobs::Render;
use crate::export::vio::{AxisNoise, Coefficient, ImuNoise, axis_noise, config_text};

/// Multiplies a coefficient of a rate in `unit` into SI (rad/s or m/s^2 based).
fn si_factor(unit: &RateUnit) -> f64 {
    match unit.sensor {
        // A gyro unit's base is deg/s.
        SensorKind::Gyro => unit.to_base.to_radians(),
        SensorKind::Accelerometer => unit.to_base,
    }
}

/// The config text of the chosen curve's unit (else the first), as the settings say: the
/// checks here, the fits and their bootstrap bounds in the returned work (the worker's).
pub fn imu_config_render(model: &Model) -> Result<Render, String> {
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
    // Each axis: its curve, the factor to SI and its name for messages.
    let axes: Vec<(Arc<AllanVariance>, f64, String)> = g
        .into_iter()
        .chain(a)
        .map(|c| {
            let curve = s.analysed(0, c)?.clone();
            let name = format!("{} {}", s.name(), chans[c].name);
            Ok((curve, si_factor(&chans[c].unit), name))
        })
        .collect::<Result<_, String>>()?;
    let topic = match &s.unit.spec.format {
        allan_core::load::Format::Bag { topic } => topic.clone(),
        _ => None,
    };
    let rate_hz = 1.0 / axes[0].0.dt_s;
    let sources = vec![s.run_name(0)];
    let v = model.settings.vio;
    Ok(Box::new(move || {
        use rayon::prelude::*;
        // The six axes' fits and bootstraps in parallel; results in order.
        let noise: Vec<AxisNoise> = axes
            .par_iter()
            .map(|(curve, k, name)| {
                let n = axis_noise(curve, &FitOptions::default(), 100)
                    .map_err(|e| format!("{name}: {e}"))?;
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
        let noise = ImuNoise {
            topic,
            rate_hz,
            sources,
            axes: noise.try_into().map_err(|_| "six axes".to_owned())?,
        };
        let program = format!("Allan Studio {}", env!("CARGO_PKG_VERSION"));
        Ok(config_text(&noise, v.target, v.axes, v.inflate, &program)
            .0
            .into_bytes())
    }))
}
