//! The window's IMU config export: the noise block of a visual-inertial estimator from the
//! chosen unit's three gyro and three accelerometer channels (their first run's curves, the
//! same MPO fit and bounds as `imu-config`), converted from the channels' units to SI.

use std::path::Path;

use allan_core::fit::FitOptions;
use allan_core::units::{RateUnit, SensorKind};

use super::export::write;
use super::model::Model;
use crate::export::vio::{AxisNoise, Coefficient, ImuNoise, axis_noise, config_text};

/// Multiplies a coefficient of a rate in `unit` into SI (rad/s or m/s^2 based).
fn si_factor(unit: &RateUnit) -> f64 {
    match unit.sensor {
        // A gyro unit's base is deg/s.
        SensorKind::Gyro => unit.to_base.to_radians(),
        SensorKind::Accelerometer => unit.to_base,
    }
}

/// The config text of the chosen curve's unit (else the first), as the settings say.
fn config(model: &Model) -> Result<String, String> {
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
    let v = &model.settings.vio;
    let mut axes = Vec::new();
    for c in g.into_iter().chain(a) {
        let k = si_factor(&chans[c].unit);
        let n = axis_noise(s.analysed(0, c)?, &FitOptions::default(), 100)
            .map_err(|e| format!("{} {}: {e}", s.name(), chans[c].name))?;
        axes.push(AxisNoise {
            n: n.n * k,
            k: match n.k {
                Coefficient::Fitted(x) => Coefficient::Fitted(x * k),
                Coefficient::Bound(x, how) => Coefficient::Bound(x * k, how),
            },
            b: n.b.map(|b| b * k),
        });
    }
    let noise = ImuNoise {
        topic: match &s.unit.spec.format {
            allan_core::load::Format::Bag { topic } => topic.clone(),
            _ => None,
        },
        rate_hz: 1.0 / s.analysed(0, 0)?.dt_s,
        sources: vec![s.run_name(0)],
        axes: axes.try_into().map_err(|_| "six axes".to_string())?,
    };
    let program = format!("Allan Studio {}", env!("CARGO_PKG_VERSION"));
    Ok(config_text(&noise, v.target, v.axes, v.inflate, &program).0)
}

/// Writes the IMU config to `path`.
pub fn write_imu_config(model: &Model, path: &Path) -> Result<(), String> {
    write(path, config(model)?.as_bytes(), &model.inputs())
}
