//! ROS bags as input, without ROS: ROS 1 `.bag`, ROS 2 `SQLite` (`.db3`, or its folder with
//! `metadata.yaml`) and MCAP (`.mcap`, or its folder). A `sensor_msgs/Imu` topic gives six
//! rate channels, `gyro_x gyro_y gyro_z` (rad/s) and `accel_x accel_y accel_z` (m/s^2); the
//! sample interval comes from the header stamps (the record times when the stamps are all
//! zero) with the checks of a time column; repeated stamps are dropped and counted.

mod containers;
pub mod imu;
mod mcap_reader;

use std::path::{Path, PathBuf};

use super::error::LoadError;
use super::time::{interval, survey_times};
use super::types::{Column, Table, gaps_of};
use containers::Topic;

/// The channels of an IMU topic, in this order.
pub const CHANNELS: [&str; 6] = [
    "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z",
];

/// A topic of a bag: its type, message count and the record times of its first and last
/// message (ns).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicInfo {
    /// The topic's name, e.g. `/imu/data`.
    pub name: String,
    /// Message type as the bag writes it (`sensor_msgs/Imu` in ROS 1, `sensor_msgs/msg/Imu`
    /// in ROS 2).
    pub msg_type: String,
    /// Messages on the topic.
    pub count: u64,
    /// Record time of the first message, ns since the epoch.
    pub first_ns: i64,
    /// Record time of the last message, ns since the epoch.
    pub last_ns: i64,
}

impl TopicInfo {
    /// Time from the first message to the last (s).
    pub fn duration_s(&self) -> f64 {
        (self.last_ns - self.first_ns) as f64 * 1e-9
    }

    /// Messages per second over that time.
    pub fn rate_hz(&self) -> Option<f64> {
        let d = self.duration_s();
        (self.count > 1 && d > 0.0).then(|| (self.count - 1) as f64 / d)
    }

    /// Whether it carries `sensor_msgs/Imu`.
    pub fn is_imu(&self) -> bool {
        is_imu_type(&self.msg_type)
    }
}

fn is_imu_type(t: &str) -> bool {
    t == "sensor_msgs/Imu" || t == "sensor_msgs/msg/Imu"
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Ros1,
    Sqlite,
    Mcap,
}

fn kind_of(path: &Path) -> Option<Kind> {
    let ext = path.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "bag" => Some(Kind::Ros1),
        "db3" => Some(Kind::Sqlite),
        "mcap" => Some(Kind::Mcap),
        _ => None,
    }
}

/// The files of a bag: the file itself, or the `.db3`/`.mcap` files of a ROS 2 bag folder
/// (one with `metadata.yaml`), in name order.
fn files(path: &Path) -> Result<Vec<(PathBuf, Kind)>, LoadError> {
    if !path.is_dir() {
        return Ok(kind_of(path)
            .map(|k| (path.to_path_buf(), k))
            .into_iter()
            .collect());
    }
    let io = |source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut out: Vec<(PathBuf, Kind)> = std::fs::read_dir(path)
        .map_err(io)?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter_map(|p| kind_of(&p).filter(|k| *k != Kind::Ros1).map(|k| (p, k)))
        .collect();
    out.sort_by(|a, b| a.0.cmp(&b.0));
    if out.is_empty() {
        return Err(bag_error(
            path,
            None,
            "a ROS 2 bag folder without a .db3 or .mcap file",
        ));
    }
    Ok(out)
}

/// Whether `path` is read as a bag: a `.bag`, `.db3` or `.mcap` file, or a folder holding a
/// `metadata.yaml`.
pub fn is_bag(path: &Path) -> bool {
    if path.is_dir() {
        path.join("metadata.yaml").is_file()
    } else {
        kind_of(path).is_some()
    }
}

fn bag_error(path: &Path, topic: Option<&str>, reason: impl Into<String>) -> LoadError {
    LoadError::Bag {
        path: path.to_path_buf(),
        topic: topic.map(str::to_owned),
        reason: reason.into(),
    }
}

/// Reads every message of the bag at `path` in record order, handing those of the topics
/// `wanted` says yes to to `visit`; the topics with their counts and times.
fn scan(
    path: &Path,
    wanted: &dyn Fn(&Topic) -> bool,
    visit: &mut containers::Visit<'_>,
) -> Result<Vec<TopicInfo>, LoadError> {
    let mut infos: Vec<TopicInfo> = Vec::new();
    for (file, kind) in files(path)? {
        let mut each = |t: &Topic, time_ns: i64, data: &[u8]| {
            match infos.iter_mut().find(|i| i.name == t.name) {
                Some(i) => {
                    i.count += 1;
                    i.first_ns = i.first_ns.min(time_ns);
                    i.last_ns = i.last_ns.max(time_ns);
                }
                None => infos.push(TopicInfo {
                    name: t.name.clone(),
                    msg_type: t.msg_type.clone(),
                    count: 1,
                    first_ns: time_ns,
                    last_ns: time_ns,
                }),
            }
            if wanted(t) {
                visit(t, time_ns, data)
            } else {
                Ok(())
            }
        };
        let result = match kind {
            Kind::Ros1 => containers::ros1(&file, &mut each),
            Kind::Sqlite => containers::sqlite(&file, &mut each),
            Kind::Mcap => mcap_reader::mcap(&file, &mut each),
        };
        result.map_err(|reason| bag_error(&file, None, reason))?;
    }
    Ok(infos)
}

/// The topics of the bag at `path`, in the order they first appear.
pub fn topics(path: &Path) -> Result<Vec<TopicInfo>, LoadError> {
    // (`load` checks the kind of file itself; the listing comes here directly.)
    super::check_kind(path)?;
    scan(path, &|_| false, &mut |_, _, _| Ok(()))
}

/// The names of `infos` with their types, for messages.
fn listing(infos: &[TopicInfo]) -> String {
    if infos.is_empty() {
        return "none".into();
    }
    infos
        .iter()
        .map(|i| format!("{} ({})", i.name, i.msg_type))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The IMU samples of `topic` (or of the bag's only Imu topic): header stamps and record
/// times (ns), rates, specific forces.
fn imu_samples(
    path: &Path,
    topic: Option<&str>,
) -> Result<(String, Vec<imu::ImuSample>, Vec<i64>), LoadError> {
    let mut by_topic: Vec<(String, Vec<imu::ImuSample>, Vec<i64>)> = Vec::new();
    let want = |t: &Topic| topic.map_or(is_imu_type(&t.msg_type), |w| t.name == w);
    let infos = scan(path, &want, &mut |t, time_ns, data| {
        if !is_imu_type(&t.msg_type) {
            return Ok(());
        }
        let i = if let Some(i) = by_topic.iter().position(|b| b.0 == t.name) {
            i
        } else {
            by_topic.push((t.name.clone(), Vec::new(), Vec::new()));
            by_topic.len() - 1
        };
        let n = by_topic[i].1.len() + 1;
        let s = if t.ros1 {
            imu::ros1(data)
        } else {
            imu::cdr(data)
        }
        .map_err(|e| format!("topic {}: message {n}: {e}", t.name))?;
        by_topic[i].1.push(s);
        by_topic[i].2.push(time_ns);
        Ok(())
    })?;
    let imu_topics: Vec<&TopicInfo> = infos.iter().filter(|i| i.is_imu()).collect();
    let name = match topic {
        Some(w) => {
            let Some(info) = infos.iter().find(|i| i.name == w) else {
                return Err(bag_error(
                    path,
                    Some(w),
                    format!("no such topic (the bag has: {})", listing(&infos)),
                ));
            };
            if !info.is_imu() {
                return Err(bag_error(
                    path,
                    Some(w),
                    format!("is {}, not sensor_msgs/Imu", info.msg_type),
                ));
            }
            w.to_owned()
        }
        None => match imu_topics.as_slice() {
            [one] => one.name.clone(),
            [] => {
                return Err(bag_error(
                    path,
                    None,
                    format!(
                        "no sensor_msgs/Imu topic (the bag has: {})",
                        listing(&infos)
                    ),
                ));
            }
            several => {
                let names: Vec<&str> = several.iter().map(|i| i.name.as_str()).collect();
                return Err(bag_error(
                    path,
                    None,
                    format!(
                        "{} sensor_msgs/Imu topics ({}): choose one with --topic",
                        several.len(),
                        names.join(", ")
                    ),
                ));
            }
        },
    };
    let (_, samples, record) = by_topic.into_iter().find(|b| b.0 == name).unwrap_or((
        name.clone(),
        Vec::new(),
        Vec::new(),
    ));
    Ok((name, samples, record))
}

/// The six channels of the IMU topic `topic` (or the only one) of the bag at `path`, those
/// named in `columns` (names or 1-based numbers; empty: all), with the interval of the header
/// stamps. `ignore_gaps` reads on over dropped messages (counted in the notes).
pub fn read(
    path: &Path,
    topic: Option<&str>,
    columns: &[String],
    ignore_gaps: bool,
) -> Result<Table, LoadError> {
    let (name, samples, record) = imu_samples(path, topic)?;
    let err = |reason: String| bag_error(path, Some(&name), reason);
    if samples.len() < 2 {
        return Err(err(format!(
            "{} messages: too few to analyse",
            samples.len()
        )));
    }
    let stamped = samples.iter().any(|s| s.stamp_ns != 0);
    let times_ns: Vec<i64> = if stamped {
        samples.iter().map(|s| s.stamp_ns).collect()
    } else {
        record
    };
    // Repeated stamps: the later message is dropped (a driver resending), counted.
    let mut keep = vec![true; samples.len()];
    let mut duplicates = 0usize;
    for i in 1..samples.len() {
        if times_ns[i] == times_ns[i - 1] {
            keep[i] = false;
            duplicates += 1;
        }
    }
    let kept: Vec<usize> = (0..samples.len()).filter(|&i| keep[i]).collect();
    let t0 = times_ns[kept[0]];
    let times: Vec<f64> = kept
        .iter()
        .map(|&i| (times_ns[i] - t0) as f64 * 1e-9)
        .collect();
    let index: Vec<u64> = kept.iter().map(|&i| i as u64 + 1).collect();
    let clock = if stamped {
        "header stamps"
    } else {
        "record times (the header stamps are zero)"
    };
    let Some(s) = survey_times(&times, &index) else {
        return Err(err("fewer than two distinct stamps".into()));
    };
    if let Some(&m) = s.backwards.first() {
        return Err(err(format!("message {m}: the {clock} go backwards")));
    }
    let mut notes = Vec::new();
    if duplicates > 0 {
        notes.push(format!(
            "{duplicates} messages with a repeated stamp left out"
        ));
    }
    let dropped: f64 = s
        .gaps
        .iter()
        .map(|&(_, step)| (step / s.dt_s).round() - 1.0)
        .sum();
    if let Some(&(m, step)) = s.gaps.first() {
        if !ignore_gaps {
            return Err(err(format!(
                "message {m}: a gap of {:.3} ms in the {clock} where the interval is {:.3} ms ({} gaps, about {dropped} messages dropped; split or fill the gaps, or ignore them, to read on)",
                step * 1e3,
                s.dt_s * 1e3,
                s.gaps.len()
            )));
        }
        notes.push(format!(
            "{} gaps, about {dropped} messages dropped",
            s.gaps.len()
        ));
    }
    let (dt_s, jitter) = interval(&times, &s);
    let pick = |k: usize| -> Vec<f64> {
        kept.iter()
            .map(|&i| {
                if k < 3 {
                    samples[i].gyro[k]
                } else {
                    samples[i].accel[k - 3]
                }
            })
            .collect()
    };
    let mut chosen = Vec::new();
    if columns.is_empty() {
        chosen.extend(0..6);
    }
    for c in columns {
        let k = CHANNELS
            .iter()
            .position(|n| n == c)
            .or_else(|| {
                c.parse::<usize>()
                    .ok()
                    .filter(|&n| (1..=6).contains(&n))
                    .map(|n| n - 1)
            })
            .ok_or_else(|| LoadError::NoColumn {
                path: path.to_path_buf(),
                wanted: c.clone(),
                available: CHANNELS.join(", "),
            })?;
        chosen.push(k);
    }
    for (i, v) in samples.iter().enumerate().filter(|(i, _)| keep[*i]) {
        if !(v.gyro.iter().chain(&v.accel).all(|x| x.is_finite())) {
            return Err(err(format!(
                "message {}: a value that is not a finite number",
                i + 1
            )));
        }
    }
    Ok(Table {
        path: path.to_path_buf(),
        columns: chosen
            .into_iter()
            .map(|k| Column {
                name: CHANNELS[k].to_owned(),
                values: pick(k),
            })
            .collect(),
        dt_s: Some(dt_s),
        time_column: Some(format!("{name} {clock}")),
        time_jitter: Some(jitter),
        notes,
        topic: Some(name),
        gaps: gaps_of(&times, dt_s),
        temperature: None,
    })
}
