//! The command line's tests in one binary (one link of the application): analyze,
//! report, plan, spectrum, imu-config, sample-unit and the figures, each against its own
//! reference (published values, files written by other programs, simulations).

#[path = "../common/mod.rs"]
mod common;

mod bags;
mod cli_bounded;
mod cli_plan;
mod cli_readouts;
mod cli_report;
mod commands;
mod dynamic;
mod figures;
mod follow;
mod gaps;
mod imu_config;
mod layout;
mod model;
mod preprocess;
mod sample_unit;
