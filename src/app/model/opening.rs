//! What opening files asks for, without the model: paths sorted by what they are (unit
//! files, sessions, ROS bags, data files for the import dialog), the open job a set of
//! files needs, and the error panel's words for files that could not be opened.

use std::path::PathBuf;

use allan_core::load::bag::is_bag;
use allan_core::unit::{UnitSpec, imu_unit};

use crate::app::model::import_spec::ImportSpec;

/// What an open job opens.
pub enum Opening {
    UnitFile(PathBuf),
    /// Data files as the import dialog set them up (or ROS bags as an IMU unit).
    Import(Box<UnitSpec>),
}

/// Paths to open, sorted by what they are (absolute paths).
#[derive(Debug, Default, PartialEq, Eq)]
pub struct Sorted {
    /// Unit files (`.toml`): each opened as a unit.
    pub units: Vec<PathBuf>,
    /// Session files (`.json`): their settings and sources.
    pub sessions: Vec<PathBuf>,
    /// ROS bags: the runs of one IMU unit, through the bag dialog.
    pub bags: Vec<PathBuf>,
    /// Anything else: the runs of one unit, through the import dialog.
    pub data: Vec<PathBuf>,
}

/// Sorts `paths` by their extension (a ROS 2 bag folder by its `metadata.yaml`).
pub fn sort(paths: Vec<PathBuf>) -> Sorted {
    let mut out = Sorted::default();
    for p in paths
        .into_iter()
        .map(|p| std::path::absolute(&p).unwrap_or(p))
    {
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or_default();
        match ext {
            e if e.eq_ignore_ascii_case("toml") => out.units.push(p),
            e if e.eq_ignore_ascii_case("json") => out.sessions.push(p),
            _ if is_bag(&p) => out.bags.push(p),
            _ => out.data.push(p),
        }
    }
    out
}

/// ROS bags as the runs of one IMU unit: six channels of `topic`, else of each bag's
/// only Imu topic.
pub fn bags(paths: &[PathBuf], topic: Option<String>) -> Opening {
    Opening::Import(Box::new(imu_unit(paths, topic)))
}

/// The open job for `paths`: imported as `import` says, else bags as an IMU unit (a
/// session lists them as they were opened: they have no unit file), else a unit file.
pub fn of(paths: &[PathBuf], import: Option<&ImportSpec>) -> Result<Opening, String> {
    match import {
        Some(spec) => spec
            .unit()
            .map(|s| Opening::Import(Box::new(s)))
            .map_err(|e| format!("Could not open {}: {e}", names(paths))),
        None if !paths.is_empty() && paths.iter().all(|p| is_bag(p)) => Ok(bags(paths, None)),
        None => paths
            .first()
            .map(|p| Opening::UnitFile(p.clone()))
            .ok_or_else(|| "Could not open: no file given".to_owned()),
    }
}

/// The file names of `paths`, for messages.
pub fn names(paths: &[PathBuf]) -> String {
    paths
        .iter()
        .map(|p| p.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The error panel's line for files that could not be opened: load errors name their file
/// already; others get the files named here.
pub fn open_error(paths: &[PathBuf], e: &allan_worker::WorkerError) -> String {
    match e.file() {
        // The message names its file.
        Some(_) => format!("Could not open: {e}"),
        None => format!("Could not open {}: {e}", names(paths)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_sorted_by_what_they_are() {
        let dir = tempfile::tempdir().unwrap();
        let paths = ["u.TOML", "s.json", "run.bag", "a.csv", "b.bin"]
            .map(|n| dir.path().join(n))
            .to_vec();
        let s = sort(paths.clone());
        assert_eq!(s.units, vec![paths[0].clone()]);
        assert_eq!(s.sessions, vec![paths[1].clone()]);
        assert_eq!(s.bags, vec![paths[2].clone()]);
        assert_eq!(s.data, vec![paths[3].clone(), paths[4].clone()]);
        assert!(matches!(of(&paths[2..3], None), Ok(Opening::Import(_))));
        assert!(matches!(of(&paths[..1], None), Ok(Opening::UnitFile(p)) if p == paths[0]));
        assert!(of(&[], None).is_err());
    }
}
