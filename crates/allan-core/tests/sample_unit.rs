//! The bundled sample unit (`sample_data/bins`, 4 accelerometers and 4 FOGs, two 90 min
//! runs at 250 Hz): its MPO fits do not move on a last-bit change of the curves.

use std::sync::OnceLock;

use allan_core::fit::{estimable, fit_points_with, fit_selection};
use allan_core::prepare::{ChannelSamples, analyze_channel_samples};
use allan_core::report::load_run;
use allan_core::spectrum::{Psd, segment_for, welch};
use allan_core::units::SensorKind;
use allan_core::{AllanVariance, AnalysisOptions, FitMethod, FitOptions};
use rand::{Rng, SeedableRng};

/// One channel of one run: its name, curve and, for a gyro, the Welch PSD of its rate.
pub struct Channel {
    pub run: usize,
    pub name: String,
    pub curve: AllanVariance,
    pub psd: Option<Psd>,
    /// Rate unit to deg/s.
    pub to_deg_s: f64,
}

/// Every channel of every run, analysed once for all the tests of this file.
pub fn sample_unit() -> &'static [Channel] {
    static UNIT: OnceLock<Vec<Channel>> = OnceLock::new();
    UNIT.get_or_init(|| {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../sample_data/bins/unit.toml");
        let unit = allan_core::unit::read_unit(&path).unwrap();
        let mut out = Vec::new();
        for run in 0..unit.runs.len() {
            let samples = load_run(&unit, run, None).unwrap();
            for (ch, spec) in unit.channels.iter().enumerate() {
                let gyro = spec.sensor == SensorKind::Gyro;
                let c = ChannelSamples {
                    values: samples.columns[ch].clone(),
                    dt_s: samples.dt_s,
                    kind: unit.input,
                    scale: spec.scale,
                    gaps: &samples.gaps,
                    temperature: samples.temperature.as_ref(),
                };
                let options = AnalysisOptions::default();
                let (curve, rate) =
                    analyze_channel_samples(c, &unit.steps(run), &options, gyro).unwrap();
                let psd = rate.map(|r| welch(&r, curve.dt_s, segment_for(r.len())).unwrap());
                out.push(Channel {
                    run,
                    name: spec.name.clone(),
                    curve,
                    psd,
                    to_deg_s: spec.unit.to_base,
                });
            }
        }
        out
    })
}

/// Each fitted variance times `1 + 1e-15 e_k` (`e_k` uniform in -1..1, seeded): the MPO
/// coefficients of every channel move by at most 1e-11 relative (measured: 1.3e-12 at
/// most; MA2's run 1 went from Q N B R to Q N B, N 4.7 % lower, before the fit's rule
/// for tied optima).
#[test]
fn mpo_fits_do_not_move_on_a_last_bit_change() {
    let options = FitOptions::default();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(34);
    for ch in sample_unit() {
        let used = fit_selection(&ch.curve, &options).unwrap();
        let pts: Vec<_> = ch.curve.points.iter().zip(&used).filter(|p| *p.1).collect();
        let tau: Vec<f64> = pts.iter().map(|p| p.0.tau_s).collect();
        let avar: Vec<f64> = pts.iter().map(|p| p.0.avar).collect();
        let resp: Vec<[f64; 5]> = pts.iter().map(|p| p.0.response).collect();
        let terms = estimable(&ch.curve, &used, options.terms);
        let fit = |v: &[f64]| fit_points_with(&tau, v, &resp, FitMethod::Mpo, terms).unwrap();
        let (base, base_objective) = fit(&avar);
        let mut worst = 0.0f64;
        for _ in 0..6 {
            let moved: Vec<f64> = avar
                .iter()
                .map(|v| v * (1.0 + 1e-15 * rng.random_range(-1.0..1.0f64)))
                .collect();
            let (c, objective) = fit(&moved);
            assert!((objective / base_objective - 1.0).abs() < 1e-9);
            for (a, b) in base.0.iter().zip(&c.0) {
                let (a, b) = (a.unwrap(), b.unwrap());
                assert_eq!(
                    a == 0.0,
                    b == 0.0,
                    "run {} {}: {base:?} vs {c:?}",
                    ch.run,
                    ch.name
                );
                if a > 0.0 {
                    worst = worst.max((b / a - 1.0).abs());
                }
            }
        }
        println!("run {} {}: moved by {worst:.2e}", ch.run + 1, ch.name);
        assert!(
            worst < 1e-11,
            "run {} {}: moved by {worst:e}",
            ch.run + 1,
            ch.name
        );
    }
}

/// The spectrum's white level (Welch, read over the flat band) and the MPO fit's N agree
/// within 2 % for every gyro of every run; FOG1's run 1 read 3.8 % low over one log bin
/// (0.55-0.69 Hz) before the stretch was the longest flat one.
#[test]
fn the_spectrum_and_the_fit_give_the_same_white_noise() {
    use allan_core::spectrum::read_white;
    for ch in sample_unit() {
        let Some(psd) = &ch.psd else { continue };
        let fit = allan_core::fit_curve(&ch.curve, &FitOptions::default()).unwrap();
        let fit_n = fit.coefficients.get(allan_core::Term::N).unwrap();
        let w = read_white(psd, &fit.coefficients, ch.curve.dt_s).unwrap();
        let dph = 3600.0 * ch.to_deg_s;
        println!(
            "run {} {}: spectrum N {:.4e}, fit N {:.4e} deg/h/sqrt(Hz), over {:.3}..{:.2} Hz",
            ch.run + 1,
            ch.name,
            w.n() * dph,
            fit_n * dph,
            w.lo_hz,
            w.hi_hz
        );
        assert!(
            (w.n() / fit_n - 1.0).abs() < 0.02,
            "run {} {}: {w:?} vs {fit_n}",
            ch.run + 1,
            ch.name
        );
        if ch.run == 0 && ch.name == "FOG1" {
            // Its band, where the fitted N leads tenfold, runs from 0.55 to 100 Hz.
            assert!(w.hi_hz / w.lo_hz > 10.0, "{w:?}");
            // README's figure is this one (five digits).
            let readme = std::fs::read_to_string(
                std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md"),
            )
            .unwrap();
            let claim = format!(
                "(FOG1 run1: {:.4e} deg/h/√Hz against the fit's {:.4e})",
                w.n() * dph,
                fit_n * dph
            );
            assert!(
                readme.replace("\n   ", " ").contains(&claim),
                "README should say {claim}"
            );
        }
    }
}
