//! The crate graph of `docs/layout.md`, checked on the `Cargo.toml`s: each crate of the
//! workspace depends (normal and build dependencies; dev-dependencies are free) only on
//! the crates its row allows, so the engine never pulls in a window, the reports never
//! the command line, and so on.

use std::collections::BTreeSet;
use std::path::Path;

/// Each crate's path, the workspace crates it may import, and the outside crates it must not.
const GRAPH: [(&str, &[&str], &[&str]); 6] = [
    ("crates/allan-core", &[], GUI_CLI_PY),
    ("crates/allan-worker", &["allan-core"], GUI_CLI_PY),
    ("crates/allan-report", &["allan-core"], GUI_PY),
    ("crates/allan-cli", &["allan-core", "allan-report"], GUI_PY),
    (
        "crates/allan-py",
        &["allan-core", "allan-report", "allan-cli"],
        GUI,
    ),
    (
        ".",
        &["allan-core", "allan-worker", "allan-report", "allan-cli"],
        &["pyo3", "plotters"],
    ),
];
const GUI: &[&str] = &["egui", "eframe", "egui_plot", "egui_extras", "rfd"];
const GUI_PY: &[&str] = &["egui", "eframe", "egui_plot", "egui_extras", "rfd", "pyo3"];
const GUI_CLI_PY: &[&str] = &[
    "egui",
    "eframe",
    "egui_plot",
    "egui_extras",
    "rfd",
    "pyo3",
    "clap",
    "plotters",
];

fn dependencies(manifest: &Path) -> BTreeSet<String> {
    let text = std::fs::read_to_string(manifest).unwrap();
    let doc: toml::Table = text.parse().unwrap();
    ["dependencies", "build-dependencies"]
        .iter()
        .filter_map(|k| doc.get(*k).and_then(toml::Value::as_table))
        .flat_map(|t| t.keys().cloned())
        .collect()
}

#[test]
fn every_crate_imports_only_what_its_row_allows() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let workspace: toml::Table = std::fs::read_to_string(root.join("Cargo.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let members: BTreeSet<&str> = workspace["workspace"]["members"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    let listed: BTreeSet<&str> = GRAPH.iter().map(|g| g.0).collect();
    assert_eq!(
        members, listed,
        "every member has its row in docs/layout.md and here"
    );
    let ours: BTreeSet<String> = GRAPH
        .iter()
        .filter(|g| g.0 != ".")
        .map(|g| g.0.trim_start_matches("crates/").to_owned())
        .collect();
    let mut wrong = Vec::new();
    for (path, allowed, forbidden) in GRAPH {
        for dep in dependencies(&root.join(path).join("Cargo.toml")) {
            if ours.contains(&dep) && !allowed.contains(&dep.as_str()) {
                wrong.push(format!("{path} imports {dep}"));
            }
            if forbidden.contains(&dep.as_str()) {
                wrong.push(format!("{path} depends on {dep}"));
            }
        }
    }
    assert!(wrong.is_empty(), "against docs/layout.md: {wrong:?}");
}

#[test]
fn the_check_sees_a_forbidden_import() {
    // The reader finds the engine's own dependencies, so a forbidden one would be seen.
    let core =
        dependencies(&Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/allan-core/Cargo.toml"));
    assert!(
        core.contains("statrs") && core.contains("rustfft"),
        "{core:?}"
    );
}
