//! Units of the noise coefficients (docs/method.md §3) and their conversion to report units.
//!
//! For a rate in u/s and tau in s the coefficients come out as Q in u, N in u/sqrt(s),
//! B in u/s, K in u/s^1.5 and R in u/s^2. All five are linear in the rate, so a rate in
//! another unit converts by one factor; the report units then differ per sensor:
//!
//! | term | gyro (rate in deg/s) | accelerometer (rate in m/s^2) |
//! |---|---|---|
//! | Q | arcsec (x 3600) | m/s |
//! | N | deg/sqrt(h) (x 60) | m/s/sqrt(h) (x 60) |
//! | B | deg/h (x 3600) | m/s^2 |
//! | K | deg/h/sqrt(h) (x 216 000) | m/s^2/sqrt(h) (x 60) |
//! | R | deg/h^2 (x 3600^2) | m/s^2/h (x 3600) |

use std::fmt;
use std::str::FromStr;

use crate::model::Term;

/// What the channel measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SensorKind {
    /// A gyro: base rate deg/s; coefficients reported in arcsec, deg/sqrt(h), deg/h, ...
    Gyro,
    /// An accelerometer: base rate (specific force) m/s^2; coefficients reported in m/s,
    /// m/s/sqrt(h), m/s^2, ...
    Accelerometer,
}

impl SensorKind {
    /// The kind's name as unit files, tables and the window write it (`"gyro"`,
    /// `"accelerometer"`; serde's spelling).
    pub fn name(self) -> &'static str {
        match self {
            Self::Gyro => "gyro",
            Self::Accelerometer => "accelerometer",
        }
    }
}

impl std::fmt::Display for SensorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A physical rate unit: the sensor kind and the factor to its base rate (deg/s for a gyro,
/// m/s^2 for an accelerometer).
#[derive(Debug, Clone, PartialEq)]
pub struct RateUnit {
    /// The sensor kind the unit belongs to.
    pub sensor: SensorKind,
    /// Base rate units (deg/s, or m/s^2) per one of this unit: 1/3600 for `deg/h`, 9.80665
    /// for `g`.
    pub to_base: f64,
    /// The unit as written (trimmed), what reports print.
    pub label: String,
}

const G0: f64 = 9.806_65;

impl FromStr for RateUnit {
    type Err = crate::ParseError;
    /// `deg/s`, `deg/h`, `rad/s`, `arcsec/s`, `mrad/s`, `m/s^2`, `g`, `mg`, `ug`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let label = s.trim().to_owned();
        let (sensor, to_base) = match label.to_ascii_lowercase().replace("**", "^").as_str() {
            "deg/s" => (SensorKind::Gyro, 1.0),
            "deg/h" => (SensorKind::Gyro, 1.0 / 3600.0),
            "rad/s" => (SensorKind::Gyro, 180.0 / std::f64::consts::PI),
            "mrad/s" => (SensorKind::Gyro, 0.18 / std::f64::consts::PI),
            "arcsec/s" => (SensorKind::Gyro, 1.0 / 3600.0),
            "m/s^2" | "m/s2" => (SensorKind::Accelerometer, 1.0),
            "g" => (SensorKind::Accelerometer, G0),
            "mg" => (SensorKind::Accelerometer, G0 * 1e-3),
            "ug" | "µg" => (SensorKind::Accelerometer, G0 * 1e-6),
            _ => {
                return Err(crate::ParseError::new(
                    crate::Parsed::RateUnit,
                    s,
                    format!(
                        "unknown rate unit '{s}' (expected deg/s, deg/h, rad/s, mrad/s, arcsec/s, m/s^2, g, mg or ug)"
                    ),
                ));
            }
        };
        Ok(Self {
            sensor,
            to_base,
            label,
        })
    }
}

impl fmt::Display for RateUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.label)
    }
}

/// A value with its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// The number, in `unit`.
    pub value: f64,
    /// The unit's label, e.g. `deg/sqrt(h)`.
    pub unit: &'static str,
}

/// The report unit of `term` for a sensor, and the factor from the base coefficient unit.
pub fn report_unit(sensor: SensorKind, term: Term) -> (&'static str, f64) {
    match (sensor, term) {
        (SensorKind::Gyro, Term::Q) => ("arcsec", 3600.0),
        (SensorKind::Gyro, Term::N) => ("deg/sqrt(h)", 60.0),
        (SensorKind::Gyro, Term::B) => ("deg/h", 3600.0),
        (SensorKind::Gyro, Term::K) => ("deg/h/sqrt(h)", 3600.0 * 60.0),
        (SensorKind::Gyro, Term::R) => ("deg/h^2", 3600.0 * 3600.0),
        (SensorKind::Accelerometer, Term::Q) => ("m/s", 1.0),
        (SensorKind::Accelerometer, Term::N) => ("m/s/sqrt(h)", 60.0),
        (SensorKind::Accelerometer, Term::B) => ("m/s^2", 1.0),
        (SensorKind::Accelerometer, Term::K) => ("m/s^2/sqrt(h)", 60.0),
        (SensorKind::Accelerometer, Term::R) => ("m/s^2/h", 3600.0),
    }
}

/// A coefficient for a rate in `unit`, in the report unit of its sensor.
pub fn to_report(unit: &RateUnit, term: Term, coefficient: f64) -> Quantity {
    let (label, factor) = report_unit(unit.sensor, term);
    Quantity {
        value: coefficient * unit.to_base * factor,
        unit: label,
    }
}

/// The unit of a coefficient for a rate labelled `rate` (e.g. `code/s` gives Q in `code`,
/// N in `code/sqrt(s)`). A label not ending in `/s` is kept whole: `(deg/h) s`.
pub fn coefficient_unit(term: Term, rate: &str) -> String {
    let suffix = match term {
        Term::Q => " s",
        Term::N => " sqrt(s)",
        Term::B => "",
        Term::K => "/sqrt(s)",
        Term::R => "/s",
    };
    match rate.strip_suffix("/s") {
        Some(u) => {
            let per = match term {
                Term::Q => "",
                Term::N => "/sqrt(s)",
                Term::B => "/s",
                Term::K => "/s^1.5",
                Term::R => "/s^2",
            };
            format!("{u}{per}")
        }
        None => format!("({rate}){suffix}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gyro_conversions() {
        let u: RateUnit = "deg/s".parse().unwrap();
        // 1 deg/sqrt(s) is 60 deg/sqrt(h); 1 deg/s is 3600 deg/h.
        assert_eq!(to_report(&u, Term::N, 1.0).value, 60.0);
        assert_eq!(
            to_report(&u, Term::B, 1.0),
            Quantity {
                value: 3600.0,
                unit: "deg/h"
            }
        );
        assert_eq!(to_report(&u, Term::Q, 1.0 / 3600.0).value, 1.0);
        // 1 rad/s of bias is 206 264.8 deg/h.
        let r: RateUnit = "rad/s".parse().unwrap();
        let b = to_report(&r, Term::B, 1.0).value;
        assert!((b - 180.0 / std::f64::consts::PI * 3600.0).abs() < 1e-9);
        let h: RateUnit = "deg/h".parse().unwrap();
        assert!((to_report(&h, Term::B, 0.01).value - 0.01).abs() < 1e-15);
    }

    #[test]
    fn accelerometer_conversions() {
        let g: RateUnit = "g".parse().unwrap();
        assert_eq!(g.sensor, SensorKind::Accelerometer);
        assert!((to_report(&g, Term::B, 1e-6).value - 9.80665e-6).abs() < 1e-18);
        let a: RateUnit = "m/s^2".parse().unwrap();
        assert_eq!(to_report(&a, Term::R, 1.0).unit, "m/s^2/h");
        assert!("furlong/fortnight".parse::<RateUnit>().is_err());
    }

    #[test]
    fn coefficient_units() {
        assert_eq!(coefficient_unit(Term::Q, "code/s"), "code");
        assert_eq!(coefficient_unit(Term::K, "deg/s"), "deg/s^1.5");
        assert_eq!(coefficient_unit(Term::N, "deg/h"), "(deg/h) sqrt(s)");
    }
}
