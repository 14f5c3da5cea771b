//! Command-line subcommands.

mod dynamic;
mod imu_config;
mod report;
mod sample_unit;
mod simulate;

// The subcommands and pieces that need no window live in `allan-cli` (shared with the
// Python package).
use allan_cli::{analyze, args, output, plan, preprocess_args, spectrum, topics};

use clap::{Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(
    name = "allan-studio",
    version,
    about = "Allan-variance noise analysis of gyros and accelerometers"
)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Data files or unit files (.toml) to open in the window; none opens the bundled
    /// sample unit.
    pub files: Vec<std::path::PathBuf>,
    /// A recording a logger is still writing, to follow in the window: the import dialog
    /// opens on it, then its curves, fits, spectrum and table update as rows arrive.
    #[arg(long, value_name = "PATH")]
    pub follow: Option<std::path::PathBuf>,
    /// Writes a PNG of the window once the analysis is shown, then exits (smoke tests,
    /// README figures).
    #[arg(long, value_name = "PATH")]
    pub screenshot: Option<std::path::PathBuf>,
    /// Prints to stderr when, after launch, the window first drew itself, the first shown
    /// curve with its fit, every shown curve with its fit, and the report table.
    #[arg(long)]
    pub timing: bool,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Allan variance of each channel with the fitted noise polynomial (Q N B K R).
    Analyze(analyze::AnalyzeArgs),
    /// Report of a unit (TOML): each characteristic per channel, averaged over runs, MPO
    /// beside LS, against the datasheet limits.
    Report(report::ReportArgs),
    /// Writes the synthetic sample unit (4 accelerometers, 4 FOGs, two runs) into a folder.
    SampleUnit(sample_unit::SampleUnitArgs),
    /// Simulated run of the five noise terms, written as CSV (increments per sample).
    Simulate(simulate::SimulateArgs),
    /// How long to record for target uncertainties of the coefficients (e.g. B within 10 %,
    /// K within 20 %), and the uncertainty a record of a given length gives.
    Plan(plan::PlanArgs),
    /// The Welch PSD of each channel's rate with the white level read where it is flat (the
    /// same options as analyze; --format json or csv).
    Spectrum(spectrum::SpectrumArgs),
    /// Whether a run is stationary: the Allan deviation over a sliding window (a time x tau
    /// map) and the run's two halves compared (the same options as analyze; json or csv).
    Dynamic(dynamic::DynamicArgs),
    /// The topics of a ROS bag: type, messages, rate, duration.
    Topics(topics::TopicsArgs),
    /// The IMU noise block of a VIO config (Kalibr, `OpenVINS`, VINS, ORB-SLAM3) from the MPO
    /// fits of the six axes of ROS bags.
    ImuConfig(imu_config::ImuConfigArgs),
}

/// Runs a subcommand.
pub fn run(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Analyze(args) => analyze::run(&args),
        Command::Report(args) => report::run(&args),
        Command::SampleUnit(args) => sample_unit::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Plan(args) => plan::run(&args),
        Command::Topics(args) => topics::run(&args),
        Command::Spectrum(args) => spectrum::run(&args),
        Command::Dynamic(args) => dynamic::run(&args),
        Command::ImuConfig(args) => imu_config::run(&args),
    }
}
