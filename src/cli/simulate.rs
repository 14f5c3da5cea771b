//! `allan-studio simulate`: a seeded run of the noise terms as CSV.

use std::path::PathBuf;

use allan_core::sim::{NoiseSpec, quantize, simulate};
use anyhow::bail;
use clap::Args;

#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Sample interval (s).
    #[arg(long, default_value_t = 0.004)]
    dt: f64,
    /// Number of samples.
    #[arg(long, default_value_t = 1 << 18)]
    samples: usize,
    /// Quantization noise Q (u).
    #[arg(long, default_value_t = 0.0)]
    q: f64,
    /// White noise N (u/sqrt(s)).
    #[arg(long, default_value_t = 0.0)]
    n: f64,
    /// Bias instability B (u/s).
    #[arg(long, default_value_t = 0.0)]
    b: f64,
    /// Rate random walk K (u/s^1.5).
    #[arg(long, default_value_t = 0.0)]
    k: f64,
    /// Rate ramp R (u/s^2).
    #[arg(long, default_value_t = 0.0)]
    r: f64,
    /// Constant rate added to every sample (u/s), e.g. the Earth rate seen by a gyro.
    #[arg(long, default_value_t = 0.0)]
    bias: f64,
    /// Output integer codes of this weight (u per code) instead of real increments.
    #[arg(long)]
    code: Option<f64>,
    /// Seed of the random generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Column name in the header.
    #[arg(long, default_value = "x")]
    name: String,
    /// Write there instead of stdout.
    #[arg(long, short)]
    output: Option<PathBuf>,
}

pub fn run(a: &SimulateArgs) -> anyhow::Result<()> {
    if !(a.dt.is_finite() && a.dt > 0.0) {
        bail!("--dt {} must be a number > 0", a.dt);
    }
    if a.samples < 2 {
        bail!("--samples {} must be at least 2", a.samples);
    }
    for (flag, v) in [("q", a.q), ("n", a.n), ("b", a.b), ("k", a.k), ("r", a.r)] {
        if !(v.is_finite() && v >= 0.0) {
            bail!("--{flag} {v} must be a number >= 0");
        }
    }
    let spec = NoiseSpec {
        q: a.q,
        n: a.n,
        b: a.b,
        k: a.k,
        r: a.r,
    };
    if !a.bias.is_finite() {
        bail!("--bias {} must be a finite number", a.bias);
    }
    let mut inc = simulate(&spec, a.dt, a.samples, a.seed);
    inc.iter_mut().for_each(|x| *x += a.bias * a.dt);
    let mut out = String::with_capacity(a.samples * 12);
    out.push_str(&a.name);
    out.push('\n');
    match a.code {
        Some(code) if code.is_finite() && code > 0.0 => {
            for c in quantize(&inc, code, a.seed ^ 0x5eed) {
                out.push_str(&c.to_string());
                out.push('\n');
            }
        }
        Some(code) => bail!("--code {code} must be a number > 0"),
        None => {
            for v in inc {
                out.push_str(&format!("{v:e}\n"));
            }
        }
    }
    super::args::emit(&out, a.output.as_deref(), &[])
}
