//! The legends' key, the same in the window and the figures: each symbol and its meaning.

use crate::preprocess_text::plain_digits;

/// A symbol of the legends' key (window and figures).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Key {
    /// A filled circle: a point the fit used.
    Filled,
    /// A hollow circle: a point left out (reliability bound, tau range).
    Hollow,
    /// A vertical bar: a confidence interval.
    Bar,
    /// A solid line: the fitted polynomial.
    Solid,
    /// A dashed line: one term of the fit.
    Dashed,
    /// A dotted line: a tangent (slope read-off, an upper bound).
    Dotted,
    /// Hollow squares: the residuals of the method beside the drawn one.
    Squares,
}

/// The legends' key: each symbol and what it means, for the drawn method `method` and the
/// one beside it, `other` (whose residuals are hollow squares), the intervals at
/// `confidence` (`None`: the level is not one).
pub fn legend_key(method: &str, other: &str, confidence: Option<f64>) -> [(Key, String); 7] {
    let interval = confidence.map_or_else(
        || "confidence interval".to_owned(),
        |c| format!("confidence interval ({} %)", plain_digits(100.0 * c, 3)),
    );
    [
        (Key::Filled, format!("point used by the {method} fit")),
        (Key::Hollow, "left out (reliability bound, τ range)".into()),
        (Key::Bar, interval),
        (Key::Solid, format!("fitted polynomial ({method})")),
        (Key::Dashed, "each term of the fit, its slope".into()),
        (Key::Dotted, "tangent: slope read-off (≤)".into()),
        (
            Key::Squares,
            format!("residuals: {method} filled, {other} squares"),
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interval_key_names_its_level() {
        let bar = |c| legend_key("MPO", "LS", c)[2].1.clone();
        assert_eq!(
            bar(Some(allan_core::confidence::ONE_SIGMA)),
            "confidence interval (68.3 %)"
        );
        assert_eq!(bar(Some(0.95)), "confidence interval (95 %)");
        assert_eq!(bar(None), "confidence interval");
    }
}
