//! What the subcommands share: argument parsing and writing their output.

/// A clap value parser from a type's `FromStr`.
pub fn parse_from_str<T: std::str::FromStr>(s: &str) -> Result<T, String>
where
    T::Err: std::fmt::Display,
{
    s.parse::<T>().map_err(|e| e.to_string())
}

/// The five noise levels as flags (`simulate`'s noise, `plan`'s expected levels).
#[derive(Debug, Clone, Copy, clap::Args)]
pub struct Levels {
    /// Quantization noise Q (u).
    #[arg(long, default_value_t = 0.0)]
    pub q: f64,
    /// White noise N (u/sqrt(s)).
    #[arg(long, default_value_t = 0.0)]
    pub n: f64,
    /// Bias instability B (u/s).
    #[arg(long, default_value_t = 0.0)]
    pub b: f64,
    /// Rate random walk K (u/s^1.5).
    #[arg(long, default_value_t = 0.0)]
    pub k: f64,
    /// Rate ramp R (u/s^2).
    #[arg(long, default_value_t = 0.0)]
    pub r: f64,
}

impl Levels {
    pub fn spec(&self) -> allan_core::sim::NoiseSpec {
        allan_core::sim::NoiseSpec {
            q: self.q,
            n: self.n,
            b: self.b,
            k: self.k,
            r: self.r,
        }
    }
}

/// Writes `bytes` to `path` (atomically, never over one of `inputs`) or to stdout.
pub fn emit(
    bytes: &[u8],
    path: Option<&std::path::Path>,
    inputs: &[std::path::PathBuf],
) -> anyhow::Result<()> {
    if let Some(p) = path {
        Ok(allan_report::write_atomic(p, bytes, inputs)?)
    } else {
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        out.write_all(bytes)?;
        out.flush()?;
        Ok(())
    }
}

/// A `--topic` given for a file that is not a ROS bag.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}: --topic is for ROS bags (.bag, .db3, .mcap)", path.display())]
pub struct TopicNotABag {
    /// The file.
    pub path: std::path::PathBuf,
}

/// How `path` is read: a ROS bag (`topic`, or its only Imu topic) when it is one, else
/// `binary` or text; `--topic` on a file that is not a bag is refused.
pub fn input_format(
    path: &std::path::Path,
    topic: Option<&str>,
    binary: Option<allan_core::load::BinaryFormat>,
) -> Result<allan_core::load::Format, TopicNotABag> {
    use allan_core::load::Format;
    if allan_core::load::bag::is_bag(path) {
        return Ok(Format::Bag {
            topic: topic.map(str::to_owned),
        });
    }
    if topic.is_some() {
        return Err(TopicNotABag {
            path: path.to_path_buf(),
        });
    }
    Ok(binary.map_or(Format::Text, Format::Binary))
}
