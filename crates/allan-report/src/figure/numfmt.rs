//! Readouts: four significant digits (the tables round by `crate::rounding`).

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readouts() {
        assert_eq!(number(0.012345), "0.01235");
        assert_eq!(number(2.5e-7), "2.500e-7");
        assert_eq!(number(1234.0), "1234");
    }
}
