//! The subcommand table: every subcommand and the function that runs it.

use clap::Subcommand;

use crate::{
    analyze, dynamic, follow, imu_config, plan, report, sample_unit, simulate, spectrum, topics,
};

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
        Command::Analyze(args) if args.follow.follow => follow::run(&args),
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
