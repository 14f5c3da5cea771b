//! The report tables, built from what is already computed: the curves' own fits (every
//! method, made once per curve for the drawing) and the bootstrap uncertainties computed
//! so far, kept per (run, channel, method). A table shows its values as soon as every
//! curve of its unit is fitted; the uncertainties follow from one bootstrap job that
//! computes only those still missing. Switching between two methods the table already
//! holds (MPO <-> LS) rebuilds it at once, without a job.

use std::collections::HashMap;

use allan_core::report::{ReportOptions, RunFit, report_from_fits};
use allan_worker::WorkerError;
use allan_worker::jobs::Bootstrap;

use crate::app::model::jobs::Jobs;
use crate::app::model::keys::{BootstrapKey, ReportKey};
use crate::app::model::settings::Settings;
use crate::app::model::source::{Source, Uncertainties};

/// The table of `s` from its fits and the uncertainties computed so far, once every curve
/// is analysed and fitted for the current settings (`fitting`: a fit of it still runs);
/// the missing uncertainties are asked of the worker, and the table says so meanwhile.
pub fn assemble(s: &mut Source, fitting: bool, jobs: &mut Jobs, settings: &Settings) {
    // The table is of the curves the unit has: its key (and so every export of it) says
    // their analysis, which is not yet the one in force while a re-analysis runs.
    let options = ReportOptions {
        analysis: s.analysis.options(),
        ..settings.report_options()
    };
    let key = table_key(s, settings);
    let boot = BootstrapKey::new(s.analysis, options.fit, options.bootstrap);
    // Every curve in (a unit still loading may be computing its spectra: the table does
    // not wait for them).
    if s.curves_in() < s.runs() * s.channels() || fitting {
        return;
    }
    if s.uncertainties.key != Some(boot) {
        s.uncertainties = Uncertainties {
            key: Some(boot),
            values: HashMap::new(),
        };
    }
    let mut fits: Vec<Vec<Vec<RunFit>>> = Vec::with_capacity(s.runs());
    let mut missing = Vec::new();
    for run in 0..s.runs() {
        let mut channels = Vec::with_capacity(s.channels());
        for channel in 0..s.channels() {
            let method_fits = match s.fits.get(&(run, channel)) {
                // Made with other options: its refit is on its way.
                Some(Ok(f)) if !f.made_with(&options.fit) => return,
                Some(Ok(f)) => f,
                Some(Err(e)) => {
                    let name = &s.unit.spec.channels[channel].name;
                    let e = format!("{} {name}: {e}", s.run_name(run));
                    s.report = Some((Err(e), key));
                    s.provisional = false;
                    return;
                }
                // Not fitted yet (its fit is about to be submitted).
                None => return,
            };
            let mut methods = Vec::with_capacity(options.methods.len());
            for &m in &options.methods {
                let Some(fit) = method_fits.get(m) else {
                    return;
                };
                let uncertainty = s.uncertainties.values.get(&(run, channel, m)).copied();
                if options.bootstrap > 0 && uncertainty.is_none() {
                    missing.push((run, channel, m));
                }
                methods.push(RunFit {
                    fit: fit.clone(),
                    uncertainty,
                });
            }
            channels.push(methods);
        }
        fits.push(channels);
    }
    let curve = |run, channel| s.curve(run, channel).cloned();
    let Some(curves) = (0..s.runs())
        .map(|run| {
            (0..s.channels())
                .map(|c| curve(run, c))
                .collect::<Option<Vec<_>>>()
        })
        .collect::<Option<Vec<_>>>()
    else {
        return;
    };
    let wanted: Vec<Bootstrap> = missing
        .into_iter()
        .map(|(run, channel, method)| Bootstrap {
            of: (run, channel, method),
            curve: curves[run][channel].clone(),
            label: format!(
                "{}: channel '{}'",
                s.unit.spec.runs[run].display(),
                s.unit.spec.channels[channel].name
            ),
        })
        .collect();
    let spec = settings.bias_judge.apply(&s.unit.spec);
    let report = report_from_fits(&spec, &curves, fits, &options);
    s.report = Some((Ok(report), key));
    s.provisional = !wanted.is_empty();
    if s.provisional {
        jobs.bootstrap(s.id, wanted, boot);
    }
}

/// A bootstrap job's result for `s`: kept if still for the current settings (then the
/// table is built again with it); an error is the table's.
pub fn on_uncertainties(
    s: &mut Source,
    key: BootstrapKey,
    result: Result<allan_worker::Uncertainties, WorkerError>,
    jobs: &mut Jobs,
    settings: &Settings,
) {
    if s.uncertainties.key != Some(key) {
        return;
    }
    match result {
        Ok(values) => {
            s.uncertainties.values.extend(values);
            assemble(s, false, jobs, settings);
        }
        Err(e) => {
            s.report = Some((Err(format!("bootstrap: {e}")), table_key(s, settings)));
            s.provisional = false;
        }
    }
}

/// The key of a table of `s` made now: the settings in force, for the analysis its curves
/// were made with.
fn table_key(s: &Source, settings: &Settings) -> ReportKey {
    ReportKey {
        analysis: s.analysis,
        ..ReportKey::of(settings)
    }
}
