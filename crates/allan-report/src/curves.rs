//! The curve data as CSV: every point of every curve with its interval, eq. (1) error,
//! whether the fit used it, and the residual of each method. Numbers are written in full
//! (the shortest text that reads back to the same f64).

use allan_core::AllanVariance;
use allan_core::fit::{Fit, FitMethod};

/// One curve to write: its unit, channel, run and rate unit, and its fits.
pub struct CurveRows<'a> {
    /// The unit's name (`unit` column).
    pub unit: &'a str,
    /// The channel's name (`channel` column).
    pub channel: &'a str,
    /// The run, as its file is named (`run` column).
    pub run: &'a str,
    /// The channel's rate unit (`rate_unit` column): the unit of sigma is this.
    pub rate_unit: &'a str,
    /// The curve whose points become rows.
    pub curve: &'a AllanVariance,
    /// Its fits: the first decides the `used` column; each gives the residual column of its
    /// method.
    pub fits: Vec<&'a Fit>,
}

/// The CSV text of `curves`, after `settings` as `# ` lines.
pub fn curves_csv(curves: &[CurveRows<'_>], settings: &[String]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut head: Vec<String> = [
        "unit",
        "channel",
        "run",
        "rate_unit",
        "tau_s",
        "m",
        "sigma2",
        "sigma",
        "sigma2_low",
        "sigma2_high",
        "rel_error",
        "used",
    ]
    .map(String::from)
    .to_vec();
    head.extend(FitMethod::ALL.map(|m| format!("residual_{m}")));
    w.write_record(&head).expect("CSV into memory");
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
    for c in curves {
        for (i, p) in c.curve.points.iter().enumerate() {
            let used = c.fits.first().and_then(|f| f.used.get(i).copied());
            let mut row = vec![
                c.unit.to_owned(),
                c.channel.to_owned(),
                c.run.to_owned(),
                c.rate_unit.to_owned(),
                p.tau_s.to_string(),
                p.m.to_string(),
                p.avar.to_string(),
                p.avar.sqrt().to_string(),
                opt(p.ci.map(|c| c.0)),
                opt(p.ci.map(|c| c.1)),
                p.rel_error.to_string(),
                used.map_or(String::new(), |u| u.to_string()),
            ];
            for m in FitMethod::ALL {
                let r = c
                    .fits
                    .iter()
                    .find(|f| f.method == m)
                    .and_then(|f| f.residuals.get(i).copied().flatten());
                row.push(opt(r));
            }
            w.write_record(&row).expect("CSV into memory");
        }
    }
    let body = String::from_utf8(w.into_inner().expect("CSV into memory")).expect("UTF-8");
    super::with_comments(settings, &body)
}
