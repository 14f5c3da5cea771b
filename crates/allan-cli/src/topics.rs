//! `allan-studio topics BAG`: the topics of a ROS bag with their type, message count, rate
//! and duration (from the record times), the `sensor_msgs/Imu` ones marked.

use std::fmt::Write;
use std::path::PathBuf;

use allan_core::load::bag::topics;
use clap::Args;

#[derive(Debug, Args)]
pub struct TopicsArgs {
    /// A ROS 1 bag (.bag), ROS 2 bag (.db3, .mcap, or its folder).
    bag: PathBuf,
}

pub fn run(a: &TopicsArgs) -> anyhow::Result<()> {
    let list = topics(&a.bag)?;
    if list.is_empty() {
        anyhow::bail!("{}: the bag holds no messages", a.bag.display());
    }
    let width = list.iter().map(|t| t.name.len()).max().unwrap_or(5).max(5);
    let twidth = list
        .iter()
        .map(|t| t.msg_type.len())
        .max()
        .unwrap_or(4)
        .max(4);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:width$}  {:twidth$}  {:>9}  {:>9}  {:>10}",
        "topic", "type", "messages", "rate (Hz)", "duration (s)"
    );
    for t in &list {
        let _ = writeln!(
            s,
            "{:width$}  {:twidth$}  {:>9}  {:>9}  {:>10.3}{}",
            t.name,
            t.msg_type,
            t.count,
            t.rate_hz().map_or("-".to_owned(), |r| format!("{r:.2}")),
            t.duration_s(),
            if t.is_imu() { "  <- IMU" } else { "" },
        );
    }
    print!("{s}");
    Ok(())
}
