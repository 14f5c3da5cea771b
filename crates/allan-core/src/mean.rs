//! The uncertainty of a mean of a characteristic over the runs of a unit.

/// The uncertainty of a mean over runs, GUM-style: the within-run part from each run's
/// bootstrap, `u_w = sqrt(sum u_i^2) / n`, and the between-run part from the scatter of
/// the runs (Type A), `s / sqrt(n)`. The scatter already holds the within-run noise
/// (`s^2 / n` estimates the whole variance of the mean), so the combined standard
/// uncertainty is `u = sqrt(u_w^2 + e^2)` with the excess `e^2 = max(0, s^2 / n - u_w^2)`
/// that real differences between runs add: `u = max(u_w, s / sqrt(n))`. The 68.27 %
/// interval is `k u`, `k` Student's t for `n - 1` degrees of freedom where the scatter
/// dominates, for the bootstrap's replicates less one where the within-run part does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanUncertainty {
    /// Within-run standard uncertainty of the mean, `u_w`.
    pub within: f64,
    /// Between-run standard uncertainty of the mean, `s / sqrt(n)` (`None` for one run).
    pub between: Option<f64>,
    /// Combined standard uncertainty `u`.
    pub combined: f64,
    /// Coverage factor `k` of the 68.27 % interval.
    pub coverage_factor: f64,
    /// Which part dominates `u`.
    pub dominant: Dominant,
}

/// The larger part of an uncertainty of a mean over runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dominant {
    /// The fits' own statistical uncertainty (bootstrap).
    WithinRun,
    /// The runs differ by more than their fits' uncertainty explains.
    BetweenRuns,
}

impl Dominant {
    /// As tables print it: `within-run` or `between runs`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::WithinRun => "within-run",
            Self::BetweenRuns => "between runs",
        }
    }
}

impl MeanUncertainty {
    /// From the runs' values and their bootstrap standard uncertainties (`replicates`
    /// refits each). `None` when a value or an uncertainty is not a number.
    pub fn new(values: &[f64], within_run: &[f64], replicates: usize) -> Option<Self> {
        let n = values.len();
        if n == 0
            || n != within_run.len()
            || values.iter().chain(within_run).any(|v| !v.is_finite())
        {
            return None;
        }
        let nf = n as f64;
        let within = within_run.iter().map(|u| u * u).sum::<f64>().sqrt() / nf;
        let between = (n > 1).then(|| spread(values) / nf.sqrt());
        let (combined, dominant, dof) = match between {
            Some(b) if b > within => (b, Dominant::BetweenRuns, nf - 1.0),
            _ => (
                within,
                Dominant::WithinRun,
                (replicates as f64 - 1.0).max(1.0),
            ),
        };
        Some(Self {
            within,
            between,
            combined,
            coverage_factor: coverage_factor(dof),
            dominant,
        })
    }

    /// Half-width of the 68.27 % interval, `k u`.
    pub fn half_width(&self) -> f64 {
        self.coverage_factor * self.combined
    }
}

/// Student's t quantile for a central 68.27 % interval with `dof` degrees of freedom.
pub fn coverage_factor(dof: f64) -> f64 {
    coverage_factor_at(dof, crate::confidence::ONE_SIGMA)
}

/// Student's t quantile for a central interval of confidence `level` with `dof` degrees of
/// freedom (1 where `dof` is not positive).
pub fn coverage_factor_at(dof: f64, level: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    let p = 0.5 + level / 2.0;
    StudentsT::new(0.0, 1.0, dof).map_or(1.0, |t| t.inverse_cdf(p))
}

/// Sample standard deviation (0 for fewer than two values).
pub(crate) fn spread(values: &[f64]) -> f64 {
    let n = values.len() as f64;
    if values.len() < 2 {
        return 0.0;
    }
    let mean = values.iter().sum::<f64>() / n;
    (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}
