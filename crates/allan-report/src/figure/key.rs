//! The legends' key, the same in the window and the figures: each symbol and its meaning.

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
/// one beside it, `other` (whose residuals are hollow squares).
pub fn legend_key(method: &str, other: &str) -> [(Key, String); 7] {
    [
        (Key::Filled, format!("point used by the {method} fit")),
        (Key::Hollow, "left out (reliability bound, τ range)".into()),
        (Key::Bar, "confidence interval (68 %)".into()),
        (Key::Solid, format!("fitted polynomial ({method})")),
        (Key::Dashed, "each term of the fit, its slope".into()),
        (Key::Dotted, "tangent: slope read-off (≤)".into()),
        (
            Key::Squares,
            format!("residuals: {method} filled, {other} squares"),
        ),
    ]
}
