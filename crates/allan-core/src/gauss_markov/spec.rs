//! A noise model: some of the five terms of the polynomial and up to three Gauss-Markov
//! terms, written `N+GM`, `Q+N+2GM+K`.

use std::fmt;
use std::str::FromStr;

use crate::model::{Term, TermSet};
use crate::parse_error::{ParseError, Parsed};

/// The terms of a noise model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelSpec {
    /// The polynomial's terms in the model.
    pub terms: TermSet,
    /// How many Gauss-Markov terms (0 to [`ModelSpec::MAX_GM`]).
    pub gauss_markov: usize,
}

impl ModelSpec {
    /// The most Gauss-Markov terms a model has.
    pub const MAX_GM: usize = 3;
}

impl fmt::Display for ModelSpec {
    /// The terms in the order Q N B K R, then the Gauss-Markov terms: `N+K+2GM`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts: Vec<String> = self.terms.iter().map(|t| t.letter().to_string()).collect();
        match self.gauss_markov {
            0 => {}
            1 => parts.push("GM".into()),
            n => parts.push(format!("{n}GM")),
        }
        f.write_str(&parts.join("+"))
    }
}

impl FromStr for ModelSpec {
    type Err = ParseError;

    /// Terms joined by `+`: the letters Q N B K R, and `GM` or `kGM` (k = 1..3) for
    /// Gauss-Markov terms, e.g. `N+GM`, `N+2GM+K`. Each term at most once.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = |why: String| {
            ParseError::new(
                Parsed::Model,
                s,
                format!(
                    "model '{s}': {why} (terms joined by '+': Q, N, B, K, R and GM or 2GM, 3GM, e.g. N+GM+K)"
                ),
            )
        };
        let mut spec = Self {
            terms: TermSet::EMPTY,
            gauss_markov: 0,
        };
        for part in s.split('+').map(str::trim) {
            let upper = part.to_ascii_uppercase();
            if let Some(count) = upper.strip_suffix("GM") {
                let n = if count.is_empty() {
                    1
                } else {
                    count
                        .parse::<usize>()
                        .ok()
                        .filter(|n| (1..=Self::MAX_GM).contains(n))
                        .ok_or_else(|| bad(format!("'{part}': 1 to 3 Gauss-Markov terms")))?
                };
                if spec.gauss_markov > 0 {
                    return Err(bad("the Gauss-Markov terms are given twice".into()));
                }
                spec.gauss_markov = n;
                continue;
            }
            let term = match upper.as_str() {
                "Q" => Term::Q,
                "N" => Term::N,
                "B" => Term::B,
                "K" => Term::K,
                "R" => Term::R,
                "" => return Err(bad("an empty term".into())),
                _ => return Err(bad(format!("no term '{part}'"))),
            };
            if spec.terms.contains(term) {
                return Err(bad(format!("{} is given twice", term.letter())));
            }
            spec.terms = spec.terms.with(term);
        }
        if spec.terms.is_empty() && spec.gauss_markov == 0 {
            return Err(bad("no term".into()));
        }
        Ok(spec)
    }
}

#[cfg(test)]
mod tests {
    use super::ModelSpec;

    #[test]
    fn specs_read_and_write_back() {
        for (text, canonical) in [
            ("N+GM", "N+GM"),
            ("n+2gm+K", "N+K+2GM"),
            ("3GM", "3GM"),
            ("K+Q+N", "Q+N+K"),
        ] {
            let spec: ModelSpec = text.parse().unwrap();
            assert_eq!(spec.to_string(), canonical);
            assert_eq!(canonical.parse::<ModelSpec>().unwrap(), spec);
        }
        for bad in ["", "N+", "N+N", "4GM", "GM+2GM", "X", "N+0GM"] {
            assert!(bad.parse::<ModelSpec>().is_err(), "{bad}");
        }
    }
}
