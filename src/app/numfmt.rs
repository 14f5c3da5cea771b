//! How numbers are printed: readouts with four significant digits, and the table's rows
//! in one scale per row (`10^-6 m/s`, as the paper's tables) rounded to their uncertainty.

/// A value for readouts: 4 significant digits, exponent form when needed.
pub fn number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-2..1e4).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

/// The notation of one table row: every number divided by `10^exponent` (a multiple of 3,
/// so the largest lies in 1 .. 1000) and printed with the same number of decimals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RowScale {
    pub exponent: i32,
    pub decimals: usize,
}

impl RowScale {
    /// The scale for values of about `reference` (the largest magnitude in the row),
    /// rounded to the uncertainty `u` (two significant digits of it) or, without one, to
    /// three significant digits of `value`.
    pub fn new(reference: f64, value: f64, u: Option<f64>) -> Self {
        let exponent = if reference > 0.0 && reference.is_finite() {
            3 * (reference.log10().floor() as i32).div_euclid(3)
        } else {
            0
        };
        let scaled = |x: f64| x.abs() / 10f64.powi(exponent);
        let decimals = match u.filter(|&u| u > 0.0 && u.is_finite()) {
            Some(u) => 1 - scaled(u).log10().floor() as i32,
            None if value != 0.0 && value.is_finite() => 2 - scaled(value).log10().floor() as i32,
            None => 2,
        };
        Self {
            exponent,
            decimals: decimals.clamp(0, 6) as usize,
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
    fn readouts() {
        assert_eq!(number(0.012345), "0.01235");
        assert_eq!(number(2.5e-7), "2.500e-7");
        assert_eq!(number(1234.0), "1234");
    }

    #[test]
    fn rows_share_a_scale_and_round_to_their_uncertainty() {
        // 2.3456e-7 ± 1.23e-8 m/s: in 10^-9 m/s, u = 12 (two digits), so no decimals.
        let s = RowScale::new(2.4e-7, 2.3456e-7, Some(1.23e-8));
        assert_eq!(s.exponent, -9);
        assert_eq!(s.format(2.3456e-7), "235");
        assert_eq!(s.format(1.23e-8), "12");
        assert_eq!(s.unit("m/s"), "10^-9 m/s");
        // 0.0123 ± 0.00042 deg/h: in 10^-3 deg/h, u = 0.42, so two decimals.
        let s = RowScale::new(0.03, 0.0123, Some(0.00042));
        assert_eq!(
            (s.exponent, s.format(0.0123), s.format(0.00042)),
            (-3, "12.30".into(), "0.42".into())
        );
        // No uncertainty: three significant digits of the value.
        let s = RowScale::new(5.0, 0.8766, None);
        assert_eq!((s.exponent, s.format(0.8766)), (0, "0.877".into()));
        assert_eq!(s.unit("deg/h"), "deg/h");
    }
}
