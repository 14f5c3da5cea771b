//! `allan-studio plan`: how long to record for target uncertainties of the fitted
//! coefficients, from the EDF of the points the fit uses (`allan_core::plan`), and the
//! uncertainty a record of a given length gives.

use std::fmt::Write as _;

use allan_core::plan::{PlanOptions, duration, predicted_uncertainty, required_samples};
use allan_core::{Estimator, FitMethod, Term};
use anyhow::bail;
use clap::Args;

#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Sample interval (s).
    #[arg(long)]
    dt: f64,
    /// The expected levels (0: the term is absent).
    #[command(flatten)]
    levels: crate::args::Levels,
    /// A target: a term letter and its relative standard uncertainty, e.g. `B=0.1` (B
    /// within 10 %); repeat for several.
    #[arg(long = "target", value_parser = allan_core::plan::parse_target)]
    targets: Vec<(Term, f64)>,
    /// Also give the uncertainty of a record of this many samples (e.g. the run you have).
    #[arg(long)]
    samples: Option<usize>,
    /// Estimator the curve will be computed with.
    #[arg(long, default_value = "oavar", value_parser = crate::args::parse_from_str::<Estimator>)]
    estimator: Estimator,
    /// Fit method (its weighting of the points).
    #[arg(long, default_value = "mpo", value_parser = crate::args::parse_from_str::<FitMethod>)]
    method: FitMethod,
    /// Reliability bound of the points the fit uses.
    #[arg(long, default_value_t = 0.1)]
    max_error: f64,
}

pub fn run(a: &PlanArgs) -> anyhow::Result<()> {
    if a.targets.is_empty() && a.samples.is_none() {
        bail!("give --target TERM=U (e.g. --target B=0.1 --target K=0.2) and/or --samples N");
    }
    let s = a.levels.spec();
    let levels = allan_core::plan::levels([s.q, s.n, s.b, s.k, s.r])?;
    let opts = PlanOptions {
        dt_s: a.dt,
        estimator: a.estimator,
        max_error: a.max_error,
        method: a.method,
    };
    allan_core::plan::check(&opts)?;
    let mut out = String::new();
    let mut rows: Vec<(String, usize)> = Vec::new();
    if !a.targets.is_empty() {
        let n = required_samples(&levels, &a.targets, &opts)?;
        let wanted: Vec<String> = a
            .targets
            .iter()
            .map(|(t, u)| format!("{} within {:.0} %", t.letter(), 100.0 * u))
            .collect();
        let _ = writeln!(
            out,
            "{}: record at least {n} samples = {} at dt = {} s ({} estimator, {} fit, bound {})",
            wanted.join(", "),
            duration(n, a.dt),
            a.dt,
            a.estimator,
            a.method.label(),
            a.max_error
        );
        rows.push(("planned".into(), n));
    }
    if let Some(n) = a.samples {
        rows.push((format!("{n} samples"), n));
    }
    let _ = writeln!(
        out,
        "predicted relative standard uncertainty (from the EDF of the points the fit uses):"
    );
    for (label, n) in rows {
        let u = predicted_uncertainty(&levels, n, &opts);
        let cells: Vec<String> = Term::ALL
            .iter()
            .filter_map(|t| u[t.index()].map(|v| format!("{} {:.1} %", t.letter(), 100.0 * v)))
            .collect();
        let _ = writeln!(
            out,
            "  {label} ({}): {}",
            duration(n, a.dt),
            if cells.is_empty() {
                "no term resolved".to_owned()
            } else {
                cells.join("  ")
            }
        );
    }
    print!("{out}");
    Ok(())
}
