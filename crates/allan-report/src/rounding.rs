//! Numbers as a metrologist writes them: a row's values in one power-of-ten scale of the
//! unit, each rounded to its uncertainty.

/// The notation of one table row: every number divided by `10^exponent` and printed with
/// the decimals of its uncertainty. The exponent is 0 (the plain unit) where the row's value
/// already reads between 0.1 and 999, else the multiple of 3 that puts it between 1 and 999
/// ("0.81" under "10^-6 m/s" becomes "810" under "10^-9 m/s"; a B of 37.4 deg/h reads 37.4
/// deg/h, never 0.0374 under 10^3 deg/h beside rows in plain deg/h).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RowScale {
    /// Power of ten the row's numbers are divided by (0 or a multiple of 3).
    pub exponent: i32,
    /// Decimals printed after the point (0 to 9).
    pub decimals: usize,
}

impl RowScale {
    /// The scale for values of about `reference` (the row's mean, or the largest in a row
    /// of several), rounded as [`RowScale::with_exponent`] says.
    pub fn new(reference: f64, value: f64, u: Option<f64>) -> Self {
        Self::with_exponent(Self::exponent_for_row(reference, u), value, u)
    }

    /// The row's exponent for values of about `reference` whose largest uncertainty is
    /// `largest_u`: [`RowScale::exponent_for`], raised by 3 while the uncertainty would
    /// need more than two digits before the point (`476 ± 874` reads `0.48 ± 0.87` under
    /// 10^3: two significant digits of u always, the value to the same place).
    pub fn exponent_for_row(reference: f64, largest_u: Option<f64>) -> i32 {
        let mut exponent = Self::exponent_for(reference);
        if let Some(u) = largest_u.filter(|u| u.is_finite() && *u > 0.0) {
            // Rounded to two significant digits as printed: 99.96 reads 100.
            while (u / 10f64.powi(exponent)) >= 99.5 {
                exponent += 3;
            }
        }
        exponent
    }

    /// The row's exponent for values of about `reference`: 0 when `|reference|` reads
    /// between 0.1 and 999 (as printed, to three significant digits), else the multiple of
    /// 3 that brings it between 1 and 999.
    pub fn exponent_for(reference: f64) -> i32 {
        let r = reference.abs();
        if !(r > 0.0 && r.is_finite()) || (0.1..999.5).contains(&r) {
            return 0;
        }
        // Rounded to three significant digits first, so 999.7e-6 reads 1.00 under 10^-3.
        let digits = r.log10().floor() as i32;
        let r = (r / 10f64.powi(digits - 2)).round() * 10f64.powi(digits - 2);
        3 * (r.log10() / 3.0).floor() as i32
    }

    /// Values in `10^exponent`, rounded to the uncertainty `u` (two significant digits of
    /// it, the value to the same decimal place: GUM practice) or, without one, to three
    /// significant digits of `value`.
    pub fn with_exponent(exponent: i32, value: f64, u: Option<f64>) -> Self {
        let scaled = |x: f64| x.abs() / 10f64.powi(exponent);
        let decimals = match u.filter(|&u| u > 0.0 && u.is_finite()) {
            Some(u) => {
                let d = 1 - scaled(u).log10().floor() as i32;
                // Two significant digits after rounding: 0.0996 reads 0.10, not 0.100.
                if (scaled(u) * 10f64.powi(d)).round() >= 100.0 {
                    d - 1
                } else {
                    d
                }
            }
            None if value != 0.0 && value.is_finite() => 2 - scaled(value).log10().floor() as i32,
            None => 2,
        };
        Self {
            exponent,
            decimals: decimals.clamp(0, 9) as usize,
        }
    }

    /// `v` divided by `10^exponent`, with `decimals` decimals.
    pub fn format(self, v: f64) -> String {
        let d = self.decimals;
        format!("{:.d$}", v / 10f64.powi(self.exponent))
    }

    /// One run's value: as [`RowScale::format`], but one that would keep fewer than two
    /// significant digits (far below the mean's uncertainty: 0 for 5.8e-4, 1 for 0.87)
    /// is given to two in the row's scale.
    pub fn format_run(self, v: f64) -> String {
        let s = self.format(v);
        let significant = s
            .trim_start_matches(['-', '0', '.'])
            .chars()
            .filter(char::is_ascii_digit)
            .count();
        if v == 0.0 || !v.is_finite() || significant >= 2 {
            return s;
        }
        let scaled = v / 10f64.powi(self.exponent);
        let d = (1 - scaled.abs().log10().floor() as i32).max(0) as usize;
        format!("{scaled:.d$}")
    }

    /// A value given by the user (a limit): in the row's scale with its own significant
    /// digits (up to six, trailing zeros dropped), never 0 for a value that is not.
    pub fn format_short(self, v: f64) -> String {
        let scaled = v / 10f64.powi(self.exponent);
        if scaled == 0.0 || !scaled.is_finite() {
            return format!("{scaled}");
        }
        let d = (5 - scaled.abs().log10().floor() as i32).max(0) as usize;
        let s = format!("{scaled:.d$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    }

    /// The unit with the scale: `10^-6 m/s`, or the unit alone.
    pub fn unit(self, unit: &str) -> String {
        if self.exponent == 0 {
            unit.to_owned()
        } else {
            format!("10^{} {unit}", self.exponent)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_far_below_the_means_uncertainty_never_reads_zero() {
        // R of 12.5 ± 20 deg/h^2 (no decimals), a run's R of 5.751e-4.
        let s = RowScale::new(12.5, 12.5, Some(20.0));
        assert_eq!(s.format(5.751e-4), "0");
        assert_eq!(s.format_run(5.751e-4), "0.00058");
        assert_eq!(s.format_run(13.2), "13");
        assert_eq!(s.format(0.865), "1");
        assert_eq!(s.format_run(0.865), "0.86");
        assert_eq!(s.format_run(3.04), "3.0");
        assert_eq!(s.format_run(0.0), "0");
    }

    #[test]
    fn worked_cases() {
        // (value, uncertainty) in m/s -> as printed in the row's scale.
        let cases = [
            (8.1206e-7, Some(3.0332e-10), -9, "812.06", "0.30"),
            (1.6413e-7, Some(7.122e-9), -9, "164.1", "7.1"),
            (2.3456e-7, Some(1.23e-8), -9, "235", "12"),
            (0.0123, Some(0.00042), -3, "12.30", "0.42"),
            (2.4061e-6, Some(1.8e-9), -6, "2.4061", "0.0018"),
            // Issue 21: a B of 37.4 deg/h reads in plain deg/h, not 0.0374 under 10^3.
            (37.39, Some(0.95), 0, "37.39", "0.95"),
            (0.1, None, 0, "0.100", ""),
            (999.0, None, 0, "999", ""),
            (999.7e-6, None, -3, "1.000", ""),
            (240.0, Some(17.0), 0, "240", "17"),
            // Issue 34: the sample report's 476 ± 874 and 817 ± 1502: u with two digits.
            (476.0, Some(874.0), 3, "0.48", "0.87"),
            (817.0, Some(1502.0), 3, "0.8", "1.5"),
            (12.0, Some(99.6), 3, "0.01", "0.10"),
            (12.0, Some(99.4), 0, "12", "99"),
        ];
        for (v, u, exponent, value, unc) in cases {
            let s = RowScale::new(v, v, u);
            assert_eq!(s.exponent, exponent, "{v}");
            let read = v / 10f64.powi(s.exponent);
            assert!(
                (0.1..1000.0).contains(&read) || u.is_some_and(|u| u > v),
                "{v} reads {read}"
            );
            if let Some(u) = u {
                // Two significant digits of the uncertainty, whatever its size.
                let digits = s.format(u).trim_start_matches(['0', '.']).replace('.', "");
                assert_eq!(digits.len(), 2, "{u} reads {}", s.format(u));
            }
            assert_eq!(s.format(v), value);
            if let Some(u) = u {
                assert_eq!(s.format(u), unc);
            }
        }
        assert_eq!(
            RowScale::new(8.1206e-7, 8.1206e-7, None).unit("m/s"),
            "10^-9 m/s"
        );
        // No uncertainty: three significant digits of the value.
        let s = RowScale::new(0.5, 0.8766, None);
        assert_eq!((s.exponent, s.format(0.8766)), (0, "0.877".into()));
        assert_eq!(s.unit("deg/h"), "deg/h");
        // A limit in the row's scale with its own digits: 4e-4 m/s^2 beside a bias of
        // 0.16e-6 m/s^2 reads 400 (10^-9 scale: 400000), and in plain units 0.0004, not 0.
        let s = RowScale::new(1.6413e-7, 1.6413e-7, Some(7.122e-9));
        assert_eq!(s.format_short(400e-6), "400000");
        let plain = RowScale::new(0.5, 0.5, Some(0.01));
        assert_eq!(plain.format_short(4e-4), "0.0004");
        assert_eq!(plain.format_short(30.0), "30");
        assert_eq!(plain.format_short(2.45678), "2.45678");
    }
}
