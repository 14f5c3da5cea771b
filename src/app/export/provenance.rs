//! What produced a source's numbers, gathered for its exports from what the source holds:
//! its table's own key (the analysis its curves were made with, the fit and bootstrap of
//! its fits), its import's interval, the steps in its curves' logs and the points each fit
//! left out. Rendered on the worker (the files are hashed there).

use crate::app::model::Model;
use crate::app::model::import_spec::Interval;
use crate::app::model::source::Source;
use allan_report::provenance::{IntervalSource, Provenance};

/// The description of `s`'s table and curves, or why there is none yet.
pub fn of_source(s: &Source) -> Result<Provenance, String> {
    let (report, key) = match &s.report {
        Some((Ok(r), k)) => (r, k),
        Some((Err(e), _)) => return Err(format!("{}: {e}", s.name())),
        None => return Err(format!("{}: the table is still being computed", s.name())),
    };
    let curves = s.all_curves()?;
    // A followed recording's fits stand while its curves grow: when a curve has points its
    // fit never saw, the numbers are not one analysis (the next update fits them).
    for (run, row) in report.fits.iter().enumerate() {
        for (channel, fits) in row.iter().enumerate() {
            let points = curves[run][channel].points.len();
            if fits.iter().any(|f| f.fit.used.len() != points) {
                return Err(format!(
                    "{}: the fit of {} {} is of a shorter record than its curve (the recording \
                     grows): export after its next update, or stop following",
                    s.name(),
                    s.unit.spec.channels[channel].name,
                    s.run_name(run)
                ));
            }
        }
    }
    // An import's interval is what its dialog said, never "the unit file".
    let interval = s.import.as_ref().map(|i| match i.interval {
        Interval::Dt(_) => IntervalSource::Typed,
        Interval::SettingsDefault(_) => IntervalSource::WindowDefault,
        Interval::TimeColumn | Interval::Missing => IntervalSource::TimeColumn { fallback_s: None },
    });
    let mut p = Provenance::of_report(
        report,
        &curves,
        key.analysis.options(),
        key.fit,
        key.bootstrap,
        interval,
    );
    p.read_at = Some(s.read_at);
    if s.steps.as_read {
        p.steps.insert(
            0,
            "preprocess: the unit file's steps left out (the runs as read)".into(),
        );
    }
    Ok(p)
}

/// The provenance of each source of `sources` with its name, or the first reason one has
/// none.
pub fn of_sources<'a>(
    sources: impl IntoIterator<Item = &'a Source>,
) -> Result<Vec<(String, Provenance)>, String> {
    sources
        .into_iter()
        .map(|s| Ok((s.name().to_owned(), of_source(s)?)))
        .collect()
}

/// Every line of every source's provenance (prefixed by its unit's name when there are
/// several), the files hashed: run on the worker.
pub fn lines(all: &[(String, Provenance)]) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    for (name, p) in all {
        let lines = p.lines().map_err(|e| e.to_string())?;
        if all.len() > 1 {
            out.extend(lines.into_iter().map(|l| format!("{name}: {l}")));
        } else {
            out.extend(lines);
        }
    }
    Ok(out)
}

/// The sources of the curves shown (each once, in order).
pub fn shown_sources(model: &Model) -> Vec<&Source> {
    model
        .sources
        .iter()
        .filter(|s| s.shown().next().is_some())
        .collect()
}
