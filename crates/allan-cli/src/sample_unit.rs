//! `allan-studio sample-unit DIR`: writes the bundled synthetic strapdown unit — four
//! pendulum accelerometers and four fibre-optic gyros, integer code increments at 250 Hz,
//! two runs — with noise levels from the paper's Tables 2 and 3 (docs/method.md §5) and its
//! datasheet limits, and the `unit.toml` that describes it.

use std::io::Write;
use std::path::PathBuf;

use allan_core::sim::{NoiseSpec, quantize, simulate};
use anyhow::Context;
use clap::Args;

#[derive(Debug, Args)]
pub struct SampleUnitArgs {
    /// Folder to write `unit.toml`, `run1.csv.gz` and `run2.csv.gz` into.
    dir: PathBuf,
    /// Length of each run (minutes).
    #[arg(long, default_value_t = 90.0)]
    minutes: f64,
}

const DT: f64 = 0.004;

/// One simulated channel: noise in SI (u = m/s or deg), constant rate, code weight.
struct Channel {
    name: &'static str,
    gyro: bool,
    spec: NoiseSpec,
    rate: f64,
    code: f64,
}

fn channels() -> Vec<Channel> {
    // Accelerometers: the paper's quantization noise Q (m/s) as a white output error, and
    // bias instability B (m/s^2); output codes of Q/4 add (Q/4)/sqrt(12), 0.5 % of Q^2
    // (a code as coarse as Q sqrt(12) would quantise a near-constant rate into a sawtooth,
    // not white noise); MA4 is vertical (sees g).
    let accel = |name, q: f64, b: f64, rate| Channel {
        name,
        gyro: false,
        spec: NoiseSpec {
            q,
            n: 1e-7,
            b,
            k: 0.0,
            r: 0.0,
        },
        rate,
        code: q / 4.0,
    };
    // Gyros: N in deg/sqrt(h) and B in deg/h from the paper; codes of 1e-8 deg; the Earth
    // rate at 55 deg latitude.
    let fog = |name, n_deg_sqrt_h: f64, b_deg_h: f64| Channel {
        name,
        gyro: true,
        spec: NoiseSpec {
            q: 0.0,
            n: n_deg_sqrt_h / 60.0,
            b: b_deg_h / 3600.0,
            k: 0.0,
            r: 0.0,
        },
        rate: 15.041 / 3600.0 * 0.819,
        code: 1e-8,
    };
    vec![
        accel("MA1", 0.81e-6, 0.16e-6, 2e-3),
        accel("MA2", 1.74e-6, 0.15e-6, -1e-3),
        accel("MA3", 0.54e-6, 0.15e-6, 5e-4),
        accel("MA4", 2.40e-6, 0.14e-6, 9.815),
        fog("FOG1", 0.02e-3, 0.71e-3),
        fog("FOG2", 0.01e-3, 0.72e-3),
        fog("FOG3", 0.01e-3, 0.65e-3),
        fog("FOG4", 0.01e-3, 0.91e-3),
    ]
}

pub fn run(a: &SampleUnitArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        a.minutes.is_finite() && a.minutes >= 1.0,
        "--minutes {} must be at least 1",
        a.minutes
    );
    std::fs::create_dir_all(&a.dir)
        .with_context(|| format!("{}: cannot create", a.dir.display()))?;
    let len = (a.minutes * 60.0 / DT) as usize;
    let chans = channels();
    for run in 1..=2u64 {
        let codes: Vec<Vec<i64>> = chans
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let seed = 1000 * run + i as u64;
                let mut inc = simulate(&c.spec, DT, len, seed);
                for x in &mut inc {
                    *x += c.rate * DT;
                }
                quantize(&inc, c.code, seed)
            })
            .collect();
        let mut text = String::with_capacity(len * chans.len() * 6);
        text.push_str(&chans.iter().map(|c| c.name).collect::<Vec<_>>().join(","));
        text.push('\n');
        for k in 0..len {
            for (i, col) in codes.iter().enumerate() {
                if i > 0 {
                    text.push(',');
                }
                text.push_str(&col[k].to_string());
            }
            text.push('\n');
        }
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
        gz.write_all(text.as_bytes())?;
        allan_report::write_atomic(&a.dir.join(format!("run{run}.csv.gz")), &gz.finish()?, &[])?;
    }
    let mut toml = format!(
        "# Synthetic strapdown unit, written by `allan-studio sample-unit` ({} min runs at 250 Hz).\n\
         # Noise levels from the paper's Tables 2 and 3; limits from its datasheet columns.\n\
         name = \"Synthetic BINS (4 accelerometers, 4 FOGs)\"\ndt = {DT}\nruns = [\"run1.csv.gz\", \"run2.csv.gz\"]\n",
        a.minutes
    );
    for c in &chans {
        let (kind, limits) = if c.gyro {
            ("gyro", "{ B = 30e-3, N = 5e-3 }")
        } else {
            ("accelerometer", "{ B = 400e-6, Q = 0.24e-6 }")
        };
        toml.push_str(&format!(
            "\n[[channel]]\nname = \"{}\"\nkind = \"{kind}\"\ncolumn = \"{}\"\nscale = {:e}\nlimits = {limits}\n",
            c.name, c.name, c.code
        ));
    }
    allan_report::write_atomic(&a.dir.join("unit.toml"), toml.as_bytes(), &[])?;
    Ok(())
}
