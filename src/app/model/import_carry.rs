//! The user's choices carried over a re-read of the files (a new separator, decimal comma
//! or header): everything is guessed again from the new previews, then every choice the
//! user made that still applies is put back. A choice is a value that differs from what
//! was guessed for the old previews; a column's choices go to the column of the same
//! header name, else to the one at the same position when the files still have as many
//! columns.

use crate::app::model::import_spec::{ImportColumn, ImportSpec, Interval};

/// For each column of `new` (channel columns, in order), the column of `old` it continues;
/// `old_names` and `new_names` are every column of the files, the time column included
/// (positions are counted in those).
pub fn column_map(
    old: &[ImportColumn],
    old_names: &[String],
    new: &[ImportColumn],
    new_names: &[String],
) -> Vec<Option<usize>> {
    let position = |names: &[String], column: &str| names.iter().position(|n| n == column);
    new.iter()
        .map(|n| {
            old.iter().position(|o| o.column == n.column).or_else(|| {
                if old_names.len() != new_names.len() {
                    return None;
                }
                let at = position(new_names, &n.column)?;
                // The old column there, unless it was matched by name to another one.
                old.iter().position(|o| {
                    position(old_names, &o.column) == Some(at)
                        && !new.iter().any(|m| m.column == o.column)
                })
            })
        })
        .collect()
}

/// `fresh` (the guess from the new previews) with the user's choices of `current` put back:
/// the unit name, a typed interval (a time column only while the files still have one, the
/// default of Settings only while they have none), the input kind, and per column (by
/// `map`, from [`column_map`]) used, name, sensor kind, scale, unit and limits.
/// `guessed` is the guess `current` started from.
pub fn carry(
    current: &ImportSpec,
    guessed: &ImportSpec,
    mut fresh: ImportSpec,
    map: &[Option<usize>],
) -> ImportSpec {
    fresh.name = current.name.clone();
    fresh.text = current.text.clone();
    fresh.preprocess = current.preprocess.clone();
    fresh.interval = match (current.interval, fresh.interval) {
        (Interval::Dt(dt), _) => Interval::Dt(dt),
        (Interval::SettingsDefault(dt), Interval::Missing) => Interval::SettingsDefault(dt),
        (_, f) => f,
    };
    if current.input != guessed.input {
        fresh.input = current.input;
    }
    for (c, from) in fresh.columns.iter_mut().zip(map) {
        let Some(old) = from.and_then(|j| current.columns.get(j)) else {
            continue;
        };
        let was = guessed.columns.iter().find(|g| g.column == old.column);
        let chose =
            |same: fn(&ImportColumn, &ImportColumn) -> bool| was.is_none_or(|g| !same(g, old));
        if chose(|a, b| a.used == b.used) {
            c.used = old.used;
        }
        if chose(|a, b| a.name == b.name) {
            c.name = old.name.clone();
        }
        if chose(|a, b| a.sensor == b.sensor) {
            c.sensor = old.sensor;
        }
        if chose(|a, b| a.scale == b.scale) {
            c.scale = old.scale;
        }
        if chose(|a, b| a.unit == b.unit) {
            c.unit = old.unit;
        }
        if chose(|a, b| a.limits == b.limits) {
            c.limits = old.limits;
        }
        // A unit chosen for a column whose kind was guessed anew names the kind.
        if c.unit.sensor() != c.sensor {
            c.sensor = c.unit.sensor();
        }
    }
    fresh
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::model::settings::Rate;
    use allan_core::SampleKind;
    use allan_core::units::SensorKind;

    fn column(name: &str) -> ImportColumn {
        ImportColumn {
            column: name.into(),
            used: true,
            name: name.into(),
            sensor: SensorKind::Gyro,
            scale: 1.0,
            unit: Rate::DegPerS,
            limits: [None; 5],
        }
    }

    fn spec(columns: &[&str], interval: Interval) -> ImportSpec {
        ImportSpec {
            files: vec!["run.csv".into()],
            name: "run".into(),
            text: Default::default(),
            interval,
            input: SampleKind::Rate,
            columns: columns.iter().map(|c| column(c)).collect(),
            preprocess: Default::default(),
        }
    }

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn columns_by_name_then_position() {
        let old = spec(&["gx", "gy"], Interval::TimeColumn).columns;
        let new = spec(&["gy", "column 3"], Interval::Missing).columns;
        let map = column_map(
            &old,
            &names(&["time", "gx", "gy"]),
            &new,
            &names(&["column 1", "column 2", "column 3"]),
        );
        // gy by name; column 3 sits where gy was, but gy is taken, so nothing.
        assert_eq!(map, [Some(1), None]);
        let new = spec(&["column 2", "column 3"], Interval::Missing).columns;
        let map = column_map(
            &old,
            &names(&["time", "gx", "gy"]),
            &new,
            &names(&["column 1", "column 2", "column 3"]),
        );
        assert_eq!(map, [Some(0), Some(1)]);
        // Another number of columns: by name only.
        let map = column_map(&old, &names(&["time", "gx", "gy"]), &new, &names(&["a"]));
        assert_eq!(map, [None, None]);
    }

    #[test]
    fn choices_stay_and_guesses_follow_the_new_read() {
        let guessed = spec(&["gx", "gy"], Interval::Missing);
        let mut current = guessed.clone();
        current.interval = Interval::Dt(0.02);
        current.columns[0].name = "X".into();
        current.columns[0].scale = 2.0;
        current.columns[1].limits[1] = Some(0.15);
        let mut fresh = spec(&["gx", "gy"], Interval::Missing);
        fresh.columns[1].name = "gy2".into();
        fresh.columns[1].unit = Rate::RadPerS;
        let out = carry(&current, &guessed, fresh, &[Some(0), Some(1)]);
        assert_eq!(out.interval, Interval::Dt(0.02));
        assert_eq!(
            (out.columns[0].name.as_str(), out.columns[0].scale),
            ("X", 2.0)
        );
        assert_eq!(out.columns[1].limits[1], Some(0.15));
        // Not chosen: guessed again.
        assert_eq!(out.columns[1].name, "gy2");
        assert_eq!(out.columns[1].unit, Rate::RadPerS);
        // The default of Settings does not outlive the files' lack of a time column.
        current.interval = Interval::SettingsDefault(0.004);
        let fresh = spec(&["gx", "gy"], Interval::TimeColumn);
        let out = carry(&current, &guessed, fresh, &[Some(0), Some(1)]);
        assert_eq!(out.interval, Interval::TimeColumn);
    }
}
