//! The bundled sample unit's MPO fits, their sensitivity to the last bits of the curve, and
//! the spectrum's white level against the fit's N (issue 34).
//!
//! `cargo run --release -p allan-core --example sample_unit_fits [unit.toml]`
//!
//! For every run and channel: the MPO coefficients (full precision, the units of the fit),
//! the largest relative change of a coefficient when each fitted variance is multiplied by
//! `1 + 1e-15 e_k` (`e_k` = ±1, seeded), and for gyros the white level of the spectrum
//! (Welch, as `allan-studio spectrum` reads it) beside the fit's N, in deg/h/sqrt(Hz).

use allan_core::fit::{fit_points_with, fit_selection};
use allan_core::prepare::{ChannelSamples, analyze_channel_samples};
use allan_core::report::load_run;
use allan_core::spectrum::{read_white, segment_for, welch};
use allan_core::units::SensorKind;
use allan_core::{AnalysisOptions, FitMethod, FitOptions, Term, fit_curve};
use rand::{Rng, SeedableRng};

fn main() {
    let path = std::env::args().nth(1).map_or_else(
        || {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../sample_data/bins/unit.toml")
        },
        std::path::PathBuf::from,
    );
    let unit = allan_core::unit::read_unit(&path).expect("unit");
    let options = FitOptions::default();
    for run in 0..unit.runs.len() {
        let samples = load_run(&unit, run, None).expect("run");
        for (ch, spec) in unit.channels.iter().enumerate() {
            let c = ChannelSamples {
                values: samples.columns[ch].clone(),
                dt_s: samples.dt_s,
                kind: unit.input,
                scale: spec.scale,
                gaps: &samples.gaps,
                temperature: samples.temperature.as_ref(),
            };
            let (curve, rate) =
                analyze_channel_samples(c, &unit.steps(run), &AnalysisOptions::default(), true)
                    .expect("analysis");
            let fit = fit_curve(&curve, &options).expect("fit");
            let coefs: Vec<String> = fit
                .coefficients
                .0
                .iter()
                .zip("QNBKR".chars())
                .map(|(c, l)| format!("{l}={}", c.map_or("-".into(), |v| format!("{v:.15e}"))))
                .collect();
            println!(
                "run{} {:5} MPO {} objective {:.15e}",
                run + 1,
                spec.name,
                coefs.join(" "),
                fit.objective
            );
            println!(
                "run{} {:5} moved by 1e-15: {:.3e}",
                run + 1,
                spec.name,
                perturbation(&curve, &options)
            );
            if spec.sensor == SensorKind::Gyro {
                let rate = rate.expect("one segment");
                let psd = welch(&rate, curve.dt_s, segment_for(rate.len())).expect("psd");
                let to_dph = spec.unit.to_base * 3600.0;
                let fit_n = fit.coefficients.get(Term::N).unwrap_or(f64::NAN);
                match read_white(&psd, &fit.coefficients, curve.dt_s) {
                    Some(w) => println!(
                        "run{} {:5} spectrum N {:.4e} fit N {:.4e} deg/h/sqrt(Hz), ratio {:+.2} %, \
                         over {:.3}..{:.3} Hz ({} bins)",
                        run + 1,
                        spec.name,
                        w.n() * to_dph,
                        fit_n * to_dph,
                        100.0 * (w.n() / fit_n - 1.0),
                        w.lo_hz,
                        w.hi_hz,
                        w.bins
                    ),
                    None => println!("run{} {:5} no white band", run + 1, spec.name),
                }
            }
        }
    }
}

/// The largest relative change of a coefficient over 8 perturbations of the fitted
/// variances by a relative 1e-15 (a coefficient that appears or vanishes counts as 1).
fn perturbation(curve: &allan_core::AllanVariance, options: &FitOptions) -> f64 {
    let used = fit_selection(curve, options).expect("selection");
    let pts: Vec<&allan_core::AllanPoint> = curve
        .points
        .iter()
        .zip(&used)
        .filter(|(_, u)| **u)
        .map(|(p, _)| p)
        .collect();
    let tau: Vec<f64> = pts.iter().map(|p| p.tau_s).collect();
    let avar: Vec<f64> = pts.iter().map(|p| p.avar).collect();
    let resp: Vec<[f64; 5]> = pts.iter().map(|p| p.response).collect();
    let terms = allan_core::fit::estimable(curve, &used, options.terms);
    let base = fit_points_with(&tau, &avar, &resp, FitMethod::Mpo, terms)
        .expect("fit")
        .0;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(34);
    let mut worst = 0.0f64;
    for _ in 0..8 {
        let moved: Vec<f64> = avar
            .iter()
            .map(|v| v * (1.0 + if rng.random::<bool>() { 1e-15 } else { -1e-15 }))
            .collect();
        let c = fit_points_with(&tau, &moved, &resp, FitMethod::Mpo, terms)
            .expect("fit")
            .0;
        for (a, b) in base.0.iter().zip(&c.0) {
            let d = match (a, b) {
                (Some(a), Some(b)) if *a == 0.0 && *b == 0.0 => 0.0,
                (Some(a), Some(b)) => ((b - a) / a.abs().max(b.abs())).abs(),
                _ => 0.0,
            };
            worst = worst.max(d);
        }
    }
    worst
}
