//! Numbers as a metrologist writes them: a row's values in one power-of-ten scale of the
//! unit, each rounded to its uncertainty.

/// The notation of one table row: every number divided by `10^exponent` (the multiple of 3
/// nearest the largest measured value's, so that it reads between about 0.03 and 30, as the
/// paper's tables print "0.81" under "10^-6 m/s") and printed with the decimals of its
/// uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RowScale {
    pub exponent: i32,
    pub decimals: usize,
}

impl RowScale {
    /// The scale for values of about `reference` (the largest measured magnitude in the
    /// row), rounded as [`RowScale::with_exponent`] says.
    pub fn new(reference: f64, value: f64, u: Option<f64>) -> Self {
        let exponent = if reference > 0.0 && reference.is_finite() {
            3 * (reference.log10() / 3.0).round() as i32
        } else {
            0
        };
        Self::with_exponent(exponent, value, u)
    }

    /// Values in `10^exponent`, rounded to the uncertainty `u` (two significant digits of
    /// it, the value to the same decimal place: GUM practice) or, without one, to three
    /// significant digits of `value`.
    pub fn with_exponent(exponent: i32, value: f64, u: Option<f64>) -> Self {
        let scaled = |x: f64| x.abs() / 10f64.powi(exponent);
        let decimals = match u.filter(|&u| u > 0.0 && u.is_finite()) {
            Some(u) => 1 - scaled(u).log10().floor() as i32,
            None if value != 0.0 && value.is_finite() => 2 - scaled(value).log10().floor() as i32,
            None => 2,
        };
        Self {
            exponent,
            decimals: decimals.clamp(0, 9) as usize,
        }
    }

    pub fn format(self, v: f64) -> String {
        let d = self.decimals;
        format!("{:.d$}", v / 10f64.powi(self.exponent))
    }

    /// A value given by the user (a limit): in the row's scale, without trailing zeros.
    pub fn format_short(self, v: f64) -> String {
        let s = self.format(v);
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }

    /// The unit with the scale: `10^-6 m/s`, or the unit alone.
    pub fn unit(self, unit: &str) -> String {
        if self.exponent == 0 {
            unit.to_string()
        } else {
            format!("10^{} {unit}", self.exponent)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn worked_cases() {
        // (value, uncertainty) in m/s -> as printed in 10^-6 m/s.
        let cases = [
            (8.1206e-7, Some(3.0332e-10), -6, "0.81206", "0.00030"),
            (1.6413e-7, Some(7.122e-9), -6, "0.1641", "0.0071"),
            (2.3456e-7, Some(1.23e-8), -6, "0.235", "0.012"),
            (0.0123, Some(0.00042), -3, "12.30", "0.42"),
            (2.4061e-6, Some(1.8e-9), -6, "2.4061", "0.0018"),
        ];
        for (v, u, exponent, value, unc) in cases {
            let s = RowScale::new(v, v, u);
            assert_eq!(s.exponent, exponent, "{v}");
            assert_eq!(
                (s.format(v).as_str(), s.format(u.unwrap()).as_str()),
                (value, unc)
            );
        }
        assert_eq!(
            RowScale::new(8.1206e-7, 8.1206e-7, None).unit("m/s"),
            "10^-6 m/s"
        );
        // No uncertainty: three significant digits of the value.
        let s = RowScale::new(0.5, 0.8766, None);
        assert_eq!((s.exponent, s.format(0.8766)), (0, "0.877".into()));
        assert_eq!(s.unit("deg/h"), "deg/h");
        // A limit in the row's scale, without trailing zeros.
        let s = RowScale::new(1.6413e-7, 1.6413e-7, Some(7.122e-9));
        assert_eq!(s.format_short(400e-6), "400");
    }
}
