//! The five-term noise polynomial, docs/method.md eq. (2):
//!
//! `p^2(tau) = R^2 tau^2 / 2 + K^2 tau / 3 + B^2 (2 ln 2 / pi) + N^2 / tau + 3 Q^2 / tau^2`
//!
//! written as `sum_n C_n tau^n` (n = -2..2) with `C_-2 = 3 Q^2`, `C_-1 = N^2`,
//! `C_0 = (2 ln 2 / pi) B^2`, `C_1 = K^2 / 3`, `C_2 = R^2 / 2` (IEEE Std 952 Annex C).

use std::fmt;
use std::str::FromStr;

/// One noise term of the polynomial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Term {
    /// Quantization noise, slope -2 of sigma^2.
    Q,
    /// White noise of the increments (angle / velocity random walk), slope -1.
    N,
    /// Flicker noise (bias instability), slope 0.
    B,
    /// Rate random walk, slope +1.
    K,
    /// Rate ramp, slope +2.
    R,
}

impl Term {
    /// The five terms in the order of the exponent, Q (-2) to R (+2).
    pub const ALL: [Self; 5] = [Self::Q, Self::N, Self::B, Self::K, Self::R];

    /// Exponent of tau in the polynomial (the slope of sigma^2 on log-log axes).
    pub fn exponent(self) -> i32 {
        self.index() as i32 - 2
    }

    /// Position in [`Term::ALL`], 0 (Q) to 4 (R): the index of arrays of five per term.
    pub fn index(self) -> usize {
        self as usize
    }

    /// The term's letter, `Q`, `N`, `B`, `K` or `R`.
    pub fn letter(self) -> char {
        ['Q', 'N', 'B', 'K', 'R'][self.index()]
    }

    /// The noise's name in words, e.g. "rate random walk".
    pub fn name(self) -> &'static str {
        match self {
            Self::Q => "quantization noise",
            Self::N => "random walk (white noise)",
            Self::B => "bias instability (flicker)",
            Self::K => "rate random walk",
            Self::R => "rate ramp",
        }
    }

    /// `C_n / coefficient^2`: 3, 1, 2 ln 2 / pi, 1/3, 1/2.
    pub fn weight(self) -> f64 {
        match self {
            Self::Q => 3.0,
            Self::N => 1.0,
            Self::B => 2.0 * std::f64::consts::LN_2 / std::f64::consts::PI,
            Self::K => 1.0 / 3.0,
            Self::R => 0.5,
        }
    }

    /// This term alone, `C_n tau^n`, for a coefficient value.
    pub fn value(self, coefficient: f64, tau_s: f64) -> f64 {
        self.weight() * coefficient * coefficient * tau_s.powi(self.exponent())
    }

    /// Coefficient from the polynomial coefficient `C_n >= 0`.
    pub fn from_poly(self, c: f64) -> f64 {
        (c.max(0.0) / self.weight()).sqrt()
    }
}

impl fmt::Display for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.letter())
    }
}

/// A subset of the five terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(try_from = "String", into = "String")]
pub struct TermSet(u8);

impl TryFrom<String> for TermSet {
    type Error = crate::ParseError;
    fn try_from(s: String) -> Result<Self, crate::ParseError> {
        s.parse()
    }
}

impl From<TermSet> for String {
    fn from(t: TermSet) -> Self {
        t.to_string()
    }
}

impl TermSet {
    /// All five terms.
    pub const ALL: Self = Self(0b11111);
    /// No term.
    pub const EMPTY: Self = Self(0);

    /// Whether `t` is in the set.
    pub fn contains(self, t: Term) -> bool {
        self.0 & (1 << t.index()) != 0
    }
    /// The set with `t` added.
    pub fn with(self, t: Term) -> Self {
        Self(self.0 | (1 << t.index()))
    }
    /// The set without `t`.
    pub fn without(self, t: Term) -> Self {
        Self(self.0 & !(1 << t.index()))
    }
    /// The terms of the set in the order of [`Term::ALL`].
    pub fn iter(self) -> impl Iterator<Item = Term> {
        Term::ALL.into_iter().filter(move |&t| self.contains(t))
    }
    /// Number of terms in the set (0 to 5).
    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }
    /// Whether the set holds no term.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
}

impl Default for TermSet {
    fn default() -> Self {
        Self::ALL
    }
}

impl fmt::Display for TermSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for t in self.iter() {
            write!(f, "{}", t.letter())?;
        }
        Ok(())
    }
}

impl FromStr for TermSet {
    type Err = crate::ParseError;
    /// Letters of `QNBKR` in any order and case, e.g. `QNB`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let error = |message| crate::ParseError::new(crate::Parsed::TermSet, s, message);
        let mut set = Self::EMPTY;
        for ch in s.trim().chars() {
            let t = Term::ALL
                .into_iter()
                .find(|t| t.letter() == ch.to_ascii_uppercase())
                .ok_or_else(|| {
                    error(format!(
                        "'{ch}' in '{s}' is not a noise term (use letters of QNBKR)"
                    ))
                })?;
            if set.contains(t) {
                return Err(error(format!("term {t} appears twice in '{s}'")));
            }
            set = set.with(t);
        }
        if set.is_empty() {
            return Err(error("no noise term given (use letters of QNBKR)".into()));
        }
        Ok(set)
    }
}

/// Coefficients Q N B K R in the units of a rate in u/s: Q in u, N in u/sqrt(s), B in u/s,
/// K in u/s^1.5, R in u/s^2. `None` is a term switched off; `Some(0.0)` a term that was
/// fitted and came out zero.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coefficients(pub [Option<f64>; 5]);

impl Coefficients {
    /// Coefficient of `t` (`None` when the term is off).
    pub fn get(&self, t: Term) -> Option<f64> {
        self.0[t.index()]
    }
    /// Sets the coefficient of `t` (`None` switches it off).
    pub fn set(&mut self, t: Term, v: Option<f64>) {
        self.0[t.index()] = v;
    }
    /// The polynomial `p^2(tau)` (what the overlapping Allan variance expects).
    pub fn model(&self, tau_s: f64) -> f64 {
        self.model_with(tau_s, &[1.0; 5])
    }
    /// What an estimator whose response to each term is `response` expects at `tau`:
    /// `sum_n C_n tau^n response[n]` ([`crate::response`]).
    pub fn model_with(&self, tau_s: f64, response: &[f64; 5]) -> f64 {
        Term::ALL
            .iter()
            .filter_map(|&t| self.get(t).map(|c| t.value(c, tau_s) * response[t.index()]))
            .sum()
    }
    /// The terms that are switched on.
    pub fn terms(&self) -> TermSet {
        Term::ALL
            .into_iter()
            .filter(|&t| self.get(t).is_some())
            .fold(TermSet::EMPTY, TermSet::with)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomial_matches_eq2() {
        let (q, n, b, k, r) = (0.3, 0.2, 0.05, 0.01, 0.002);
        let c = Coefficients([Some(q), Some(n), Some(b), Some(k), Some(r)]);
        let tau: f64 = 7.5;
        let expected = r * r * tau * tau / 2.0
            + k * k * tau / 3.0
            + b * b * 2.0 * 2f64.ln() / std::f64::consts::PI
            + n * n / tau
            + 3.0 * q * q / (tau * tau);
        assert!((c.model(tau) - expected).abs() < 1e-15 * expected);
        for t in Term::ALL {
            let v = c.get(t).unwrap();
            assert!((t.from_poly(t.weight() * v * v) - v).abs() < 1e-15);
        }
    }

    #[test]
    fn term_sets() {
        let s: TermSet = "qnb".parse().unwrap();
        assert_eq!(s.to_string(), "QNB");
        assert_eq!(s.len(), 3);
        assert!("QQ".parse::<TermSet>().is_err());
        assert!("QX".parse::<TermSet>().is_err());
        assert!("".parse::<TermSet>().is_err());
    }
}
