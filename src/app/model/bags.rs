//! ROS bags opened in the window: the topic lists come back from the worker and become the
//! bag dialog's request; a bag that cannot be read, or holds no Imu topic, is listed.

use std::path::PathBuf;

use allan_core::load::bag::TopicInfo;

/// Bags waiting for the user's choice of topic.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BagRequest {
    pub id: u64,
    pub paths: Vec<PathBuf>,
    /// The topics of each bag, in the order of `paths`.
    pub topics: Vec<Vec<TopicInfo>>,
}

impl BagRequest {
    /// The Imu topics any bag has, in order of first appearance.
    pub fn imu_topics(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for t in self.topics.iter().flatten().filter(|t| t.is_imu()) {
            if !out.contains(&t.name) {
                out.push(t.name.clone());
            }
        }
        out
    }

    /// The bags that lack the Imu topic `topic`.
    pub fn lacking(&self, topic: &str) -> Vec<String> {
        self.paths
            .iter()
            .zip(&self.topics)
            .filter(|(_, ts)| !ts.iter().any(|t| t.is_imu() && t.name == topic))
            .map(|(p, _)| file_name(p))
            .collect()
    }
}

pub fn file_name(p: &std::path::Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// The request of the bags of `paths` whose lists `lists` hold an Imu topic; the others'
/// reasons go to `errors`. `None` when no bag is left.
pub fn request(
    id: u64,
    paths: Vec<PathBuf>,
    lists: allan_worker::PerFile<Vec<TopicInfo>>,
    errors: &mut Vec<String>,
) -> Option<BagRequest> {
    let mut keep = (Vec::new(), Vec::new());
    for (path, list) in paths.into_iter().zip(lists) {
        match list {
            Ok(t) if t.iter().any(TopicInfo::is_imu) => {
                keep.0.push(path);
                keep.1.push(t);
            }
            Ok(t) => {
                let names: Vec<String> = t
                    .iter()
                    .map(|t| format!("{} ({})", t.name, t.msg_type))
                    .collect();
                errors.push(format!(
                    "Could not open {}: no sensor_msgs/Imu topic (the bag has: {})",
                    path.display(),
                    if names.is_empty() {
                        "none".into()
                    } else {
                        names.join(", ")
                    }
                ));
            }
            Err(e) => errors.push(format!("Could not open: {e}")),
        }
    }
    (!keep.0.is_empty()).then_some(BagRequest {
        id,
        paths: keep.0,
        topics: keep.1,
    })
}
