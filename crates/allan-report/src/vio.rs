//! IMU noise parameters for visual-inertial estimators, from the MPO fits of the six axes:
//! Kalibr `imu.yaml`, the `OpenVINS` `kalibr_imu_chain.yaml` block, VINS-Mono/Fusion and
//! ORB-SLAM3 keys. All take continuous-time values: the noise density is the white-noise
//! coefficient N (u/sqrt(s) is u/s/sqrt(Hz)), the random walk the rate random walk K
//! (u/s^1.5 is u/s^2/sqrt(Hz)), in SI units: rad/s/sqrt(Hz), rad/s^2/sqrt(Hz),
//! m/s^2/sqrt(Hz), m/s^3/sqrt(Hz).

use std::fmt::Write;

use allan_core::fit::{FitOptions, coefficient_quantile, fit_curve};
use allan_core::{AllanVariance, Term};

/// The estimator the block is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Target {
    /// Kalibr's `imu.yaml`.
    Kalibr,
    /// The IMU block of `OpenVINS`' `kalibr_imu_chain.yaml`.
    OpenVins,
    /// The IMU keys of a VINS-Mono / VINS-Fusion config.
    Vins,
    /// The `IMU.*` keys of an ORB-SLAM3 settings file.
    OrbSlam3,
}

impl Target {
    /// Every target, in the order Kalibr, `OpenVINS`, VINS, ORB-SLAM3.
    pub const ALL: [Self; 4] = [Self::Kalibr, Self::OpenVins, Self::Vins, Self::OrbSlam3];

    /// The target as people read it, e.g. "Kalibr imu.yaml".
    pub fn label(self) -> &'static str {
        match self {
            Self::Kalibr => "Kalibr imu.yaml",
            Self::OpenVins => "OpenVINS kalibr_imu_chain.yaml",
            Self::Vins => "VINS-Mono/Fusion",
            Self::OrbSlam3 => "ORB-SLAM3",
        }
    }

    /// The usual file name.
    pub fn file_name(self) -> &'static str {
        match self {
            Self::Kalibr => "imu.yaml",
            Self::OpenVins => "kalibr_imu_chain.yaml",
            Self::Vins => "vins_imu.yaml",
            Self::OrbSlam3 => "orbslam3_imu.yaml",
        }
    }
}

/// How the three axes of a sensor become one value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Axes {
    /// The largest of the three (the estimator then never trusts an axis too much).
    Worst,
    /// The mean of the three.
    Mean,
}

/// A coefficient of one axis: fitted, or an upper bound where the fit set it to zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Coefficient {
    /// The fit's coefficient (> 0).
    Fitted(f64),
    /// Not resolved; the bound and where it comes from.
    Bound(f64, &'static str),
}

impl Coefficient {
    /// The number written: the fitted value or the bound.
    pub fn value(self) -> f64 {
        match self {
            Self::Fitted(v) | Self::Bound(v, _) => v,
        }
    }

    fn text(self) -> String {
        match self {
            Self::Fitted(v) => format!("{v:.4e}"),
            Self::Bound(v, how) => format!("< {v:.4e} ({how})"),
        }
    }
}

/// One axis: N, K and (for reference) B, in SI units of its sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisNoise {
    /// White-noise coefficient N, the noise density (rad/s/sqrt(Hz) or m/s^2/sqrt(Hz)).
    pub n: f64,
    /// Rate random walk K (rad/s^2/sqrt(Hz) or m/s^3/sqrt(Hz)), or its upper bound.
    pub k: Coefficient,
    /// Bias instability B (rad/s or m/s^2), for the comments only; `None` where not resolved.
    pub b: Option<f64>,
}

/// What the block is made from.
#[derive(Debug, Clone, PartialEq)]
pub struct ImuNoise {
    /// The IMU topic written (`rostopic`, `imu_topic`); `None` writes `/imu0`.
    pub topic: Option<String>,
    /// The IMU's sample rate (Hz), written as `update_rate` or `IMU.Frequency`.
    pub rate_hz: f64,
    /// The recordings (and which fits of them), for the header comment.
    pub sources: Vec<String>,
    /// Where the rate comes from, for its comment (e.g. `from the header stamps`).
    pub rate_from: String,
    /// The fit method the values are of (`MPO`).
    pub method: &'static str,
    /// What produced the values, as comment lines at the head (the window's provenance).
    pub provenance: Vec<String>,
    /// gyro x y z, then accel x y z.
    pub axes: [AxisNoise; 6],
}

const AXIS: [&str; 3] = ["x", "y", "z"];

/// One sensor's N or K (`pick`) over its axes as `axes` says, and the comment that shows
/// the per-axis values and which was taken.
fn combine(v: &[AxisNoise], pick: impl Fn(&AxisNoise) -> Coefficient, axes: Axes) -> (f64, String) {
    let values: Vec<Coefficient> = v.iter().map(&pick).collect();
    let per_axis: Vec<String> = values
        .iter()
        .zip(AXIS)
        .map(|(c, a)| format!("{a} {}", c.text()))
        .collect();
    let (value, which) = match axes {
        Axes::Worst => {
            let (i, c) = values
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.value().total_cmp(&b.1.value()))
                .expect("three axes");
            (c.value(), format!("worst axis ({}) taken", AXIS[i]))
        }
        Axes::Mean => (
            values.iter().map(|c| c.value()).sum::<f64>() / 3.0,
            "mean of the axes taken".to_owned(),
        ),
    };
    (value, format!("{}; {which}", per_axis.join(", ")))
}

/// Why an axis gives no noise for a VIO config.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AxisNoiseError {
    /// The curve could not be fitted (or refitted for the bootstrap).
    #[error(transparent)]
    Fit(#[from] allan_core::fit::FitError),
    /// The fit gives no positive white noise N.
    #[error("the white noise N is not resolved")]
    NoWhiteNoise,
    /// The fit gives no K and no point of the curve bounds it.
    #[error("K is not resolved and no point bounds it")]
    NoRandomWalkBound,
}

/// N, K and B of one axis's curve (SI units), K bounded where the fit sets it to zero: the
/// bootstrap's 95 % quantile, else the +1/2 tangent (IEEE 952's slope read-off).
pub fn axis_noise(
    curve: &AllanVariance,
    fit: &FitOptions,
    bootstrap: usize,
) -> Result<AxisNoise, AxisNoiseError> {
    let f = fit_curve(curve, fit)?;
    let get = |t: Term| f.coefficients.get(t).filter(|v| *v > 0.0);
    let n = get(Term::N).ok_or(AxisNoiseError::NoWhiteNoise)?;
    let k = if let Some(k) = get(Term::K) {
        Coefficient::Fitted(k)
    } else {
        let q = if bootstrap > 0 {
            coefficient_quantile(curve, fit, bootstrap, 0x5eed, 0.95)?[Term::K.index()]
        } else {
            None
        };
        if let Some(b) = q.filter(|v| *v > 0.0) {
            Coefficient::Bound(b, "95 % of the bootstrap refits")
        } else {
            let t = allan_core::readout::upper_bound(curve, &f, Term::K, fit.max_error)
                .ok_or(AxisNoiseError::NoRandomWalkBound)?;
            Coefficient::Bound(t.coefficient, "the +1/2 tangent")
        }
    };
    Ok(AxisNoise {
        n,
        k,
        b: get(Term::B),
    })
}

/// `v` in full precision (it reads back to the same float64) as a float for YAML 1.1
/// readers too (`PyYAML`, which Kalibr uses, takes `1e-3` for a string): a mantissa with a
/// point and an exponent with its sign, e.g. `9.3359e-5`, `2.0e+0`.
pub fn yaml_float(v: f64) -> String {
    let s = format!("{v:e}");
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    let mantissa = if mantissa.contains('.') {
        mantissa.to_owned()
    } else {
        format!("{mantissa}.0")
    };
    let exponent = if exponent.starts_with('-') {
        exponent.to_owned()
    } else {
        format!("+{exponent}")
    };
    format!("{mantissa}e{exponent}")
}

/// One value of the block: key, value, unit and its comment lines.
struct Entry {
    key: &'static str,
    value: f64,
    unit: &'static str,
    what: String,
}

/// The config text for `target` and the warnings (also written into it) for stderr.
pub fn config_text(
    noise: &ImuNoise,
    target: Target,
    axes: Axes,
    inflate: f64,
    program: &str,
) -> (String, Vec<String>) {
    let (gyro, accel) = noise.axes.split_at(3);
    let (gn, gn_c) = combine(gyro, |a| Coefficient::Fitted(a.n), axes);
    let (gk, gk_c) = combine(gyro, |a| a.k, axes);
    let (an, an_c) = combine(accel, |a| Coefficient::Fitted(a.n), axes);
    let (ak, ak_c) = combine(accel, |a| a.k, axes);
    let mut warnings = Vec::new();
    for (v, sensor) in [(gyro, "gyro"), (accel, "accel")] {
        for (a, axis) in v.iter().zip(AXIS) {
            if let Coefficient::Bound(b, how) = a.k {
                warnings.push(format!(
                    "{sensor} {axis}: the rate random walk K is not resolved (the fit set it to zero, or the run is too short for the +1/2 slope); the upper bound {b:.4e} ({how}) is written instead"
                ));
            }
        }
    }
    let entries = [
        (
            "accelerometer_noise_density",
            an,
            "m/s^2/sqrt(Hz)",
            "accel white noise N",
            an_c,
        ),
        (
            "accelerometer_random_walk",
            ak,
            "m/s^3/sqrt(Hz)",
            "accel rate random walk K",
            ak_c,
        ),
        (
            "gyroscope_noise_density",
            gn,
            "rad/s/sqrt(Hz)",
            "gyro white noise N",
            gn_c,
        ),
        (
            "gyroscope_random_walk",
            gk,
            "rad/s^2/sqrt(Hz)",
            "gyro rate random walk K",
            gk_c,
        ),
    ]
    .map(|(key, value, unit, name, axes)| Entry {
        key,
        value: value * inflate,
        unit,
        what: format!("{name}: {axes}"),
    });
    let key = |e: &Entry| -> &'static str {
        match (target, e.key) {
            (Target::Vins, "accelerometer_noise_density") => "acc_n",
            (Target::Vins, "accelerometer_random_walk") => "acc_w",
            (Target::Vins, "gyroscope_noise_density") => "gyr_n",
            (Target::Vins, "gyroscope_random_walk") => "gyr_w",
            (Target::OrbSlam3, "accelerometer_noise_density") => "IMU.NoiseAcc",
            (Target::OrbSlam3, "accelerometer_random_walk") => "IMU.AccWalk",
            (Target::OrbSlam3, "gyroscope_noise_density") => "IMU.NoiseGyro",
            (Target::OrbSlam3, "gyroscope_random_walk") => "IMU.GyroWalk",
            (_, k) => k,
        }
    };
    let mut s = String::new();
    if matches!(target, Target::OpenVins | Target::Vins | Target::OrbSlam3) {
        s.push_str("%YAML:1.0\n");
    }
    let _ = writeln!(
        s,
        "# {program}: IMU noise from the {} fit of the Allan variance of each axis",
        noise.method
    );
    let _ = writeln!(s, "# of {}", noise.sources.join(", "));
    for l in &noise.provenance {
        let _ = writeln!(s, "# {l}");
    }
    s.push_str("# Continuous-time values (noise density = N, random walk = K), SI units.\n");
    if inflate != 1.0 {
        let _ = writeln!(
            s,
            "# Every value below is inflated by {inflate} (the fitted values times {inflate})."
        );
    }
    for w in &warnings {
        let _ = writeln!(s, "# NOTE: {w}");
    }
    let b = |v: &[AxisNoise]| -> String {
        v.iter()
            .zip(AXIS)
            .map(|(a, x)| {
                a.b.map_or(format!("{x} not resolved"), |b| format!("{x} {b:.4e}"))
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let _ = writeln!(
        s,
        "# Bias instability B, for reference (not an input of this estimator): gyro {} rad/s, accel {} m/s^2",
        b(gyro),
        b(accel)
    );
    let indent = if target == Target::OpenVins { "  " } else { "" };
    if target == Target::OpenVins {
        s.push_str("imu0:\n  T_i_b:\n");
        for r in 0..4 {
            let row: Vec<&str> = (0..4).map(|c| if r == c { "1.0" } else { "0.0" }).collect();
            let _ = writeln!(s, "    - [{}]", row.join(", "));
        }
    }
    for e in &entries {
        let _ = writeln!(s, "{indent}# {} ({}, continuous-time)", e.what, e.unit);
        let _ = writeln!(s, "{indent}{}: {}", key(e), yaml_float(e.value));
    }
    let topic = noise.topic.as_deref().unwrap_or("/imu0");
    let rate = format!(
        "update_rate: {:.3}  # Hz, {}",
        noise.rate_hz, noise.rate_from
    );
    match target {
        Target::Kalibr => {
            let _ = writeln!(s, "rostopic: {topic}\n{rate}");
        }
        Target::OpenVins => {
            let _ = writeln!(
                s,
                "  model: calibrated\n  rostopic: {topic}\n  time_offset: 0.0\n  {rate}"
            );
        }
        Target::Vins => {
            let _ = writeln!(s, "imu_topic: \"{topic}\"");
        }
        Target::OrbSlam3 => {
            let _ = writeln!(
                s,
                "IMU.Frequency: {:.3}  # Hz, {}",
                noise.rate_hz, noise.rate_from
            );
        }
    }
    (s, warnings)
}

#[cfg(test)]
mod tests {
    use super::yaml_float;

    #[test]
    fn yaml_floats_keep_every_digit_and_read_as_floats() {
        for (v, text) in [
            (9.335914237834632e-5, "9.335914237834632e-5"),
            (2.0, "2.0e+0"),
            (150.0, "1.5e+2"),
            (1e-3, "1.0e-3"),
        ] {
            assert_eq!(yaml_float(v), text);
            assert_eq!(yaml_float(v).parse::<f64>().unwrap(), v);
        }
    }
}
