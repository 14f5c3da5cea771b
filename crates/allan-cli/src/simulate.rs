//! `allan-studio simulate`: a seeded run of the noise terms as CSV: one channel, or several
//! (`--channel NAME:n=...,b=...,bias=...`), as increments, codes or rate samples, with a time
//! column when asked.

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
    #[command(flatten)]
    levels: crate::args::Levels,
    /// Constant rate added to every sample (u/s), e.g. the Earth rate seen by a gyro.
    #[arg(long, default_value_t = 0.0)]
    bias: f64,
    /// Output integer codes of this weight (u per code) instead of real increments.
    #[arg(long)]
    code: Option<f64>,
    /// Seed of the random generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Column name in the header (one channel).
    #[arg(long, default_value = "x")]
    name: String,
    /// A channel of its own, `NAME[:key=value,...]` with keys q n b k r bias code (the
    /// flags above are the defaults); repeat for several columns, e.g.
    /// `--channel gx:n=5e-3,bias=4e-3 --channel az:n=8e-5,bias=-1`.
    #[arg(long = "channel", value_name = "SPEC")]
    channels: Vec<String>,
    /// Write rate samples (u/s) instead of increments per sample.
    #[arg(long)]
    rate: bool,
    /// Add a first column `time` (s).
    #[arg(long)]
    time: bool,
    /// Write there instead of stdout.
    #[arg(long, short)]
    output: Option<PathBuf>,
}

/// One simulated column: its name, noise, bias and code weight.
struct Channel {
    name: String,
    spec: NoiseSpec,
    bias: f64,
    code: Option<f64>,
}

/// `NAME[:key=value,...]` over the defaults of `a`.
fn parse_channel(text: &str, a: &SimulateArgs) -> anyhow::Result<Channel> {
    let (name, keys) = text.split_once(':').unwrap_or((text, ""));
    let mut c = Channel {
        name: name.trim().to_owned(),
        spec: a.levels.spec(),
        bias: a.bias,
        code: a.code,
    };
    if c.name.is_empty() {
        bail!("--channel '{text}': the name is empty");
    }
    for kv in keys.split(',').filter(|k| !k.trim().is_empty()) {
        let (k, v) = kv
            .split_once('=')
            .ok_or_else(|| anyhow::anyhow!("--channel '{text}': '{kv}' is not key=value"))?;
        let v: f64 = v
            .trim()
            .parse()
            .map_err(|_| anyhow::anyhow!("--channel '{text}': '{v}' is not a number"))?;
        match k.trim() {
            "q" => c.spec.q = v,
            "n" => c.spec.n = v,
            "b" => c.spec.b = v,
            "k" => c.spec.k = v,
            "r" => c.spec.r = v,
            "bias" => c.bias = v,
            "code" => c.code = Some(v),
            other => bail!("--channel '{text}': unknown key '{other}' (q n b k r bias code)"),
        }
    }
    let s = &c.spec;
    for (flag, v) in [("q", s.q), ("n", s.n), ("b", s.b), ("k", s.k), ("r", s.r)] {
        if !(v.is_finite() && v >= 0.0) {
            bail!("{}: {flag} = {v} must be a number >= 0", c.name);
        }
    }
    if !c.bias.is_finite() {
        bail!("{}: bias = {} must be a finite number", c.name, c.bias);
    }
    if let Some(code) = c.code
        && !(code.is_finite() && code > 0.0)
    {
        bail!("{}: code = {code} must be a number > 0", c.name);
    }
    Ok(c)
}

pub fn run(a: &SimulateArgs) -> anyhow::Result<()> {
    if !(a.dt.is_finite() && a.dt > 0.0) {
        bail!("--dt {} must be a number > 0", a.dt);
    }
    if a.samples < 2 {
        bail!("--samples {} must be at least 2", a.samples);
    }
    let specs = if a.channels.is_empty() {
        vec![a.name.clone()]
    } else {
        a.channels.clone()
    };
    let channels = specs
        .iter()
        .map(|t| parse_channel(t, a))
        .collect::<anyhow::Result<Vec<_>>>()?;
    if a.rate && channels.iter().any(|c| c.code.is_some()) {
        bail!("--rate writes rate samples; codes (--code, code=) are increments");
    }
    // Each channel's column of text, seeded apart.
    let columns: Vec<Vec<String>> = channels
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let seed = a.seed.wrapping_add(i as u64 * 0x9e37_79b9);
            let mut inc = simulate(&c.spec, a.dt, a.samples, seed);
            for x in &mut inc {
                *x += c.bias * a.dt;
            }
            match c.code {
                Some(code) => quantize(&inc, code, seed ^ 0x5eed)
                    .iter()
                    .map(ToString::to_string)
                    .collect(),
                None if a.rate => inc.iter().map(|v| format!("{:.6e}", v / a.dt)).collect(),
                None => inc.iter().map(|v| format!("{v:e}")).collect(),
            }
        })
        .collect();
    let mut names: Vec<&str> = channels.iter().map(|c| c.name.as_str()).collect();
    if a.time {
        names.insert(0, "time");
    }
    let mut w = csv::Writer::from_writer(Vec::with_capacity(a.samples * 12 * names.len()));
    w.write_record(&names)?;
    let mut row = Vec::with_capacity(names.len());
    for i in 0..a.samples {
        row.clear();
        if a.time {
            row.push(format!("{}", (i as f64 * a.dt * 1e9).round() / 1e9));
        }
        row.extend(columns.iter().map(|c| c[i].clone()));
        w.write_record(&row)?;
    }
    let out = String::from_utf8(w.into_inner()?)?;
    crate::args::emit(out.as_bytes(), a.output.as_deref(), &[])
}
