//! The crate graph of `docs/layout.md`, checked on the `Cargo.toml`s: each crate of the
//! workspace depends (normal and build dependencies; dev-dependencies are free) only on
//! the crates its row allows, so the engine never pulls in a window, the reports never
//! the command line, and so on.

use std::collections::BTreeSet;
use std::path::Path;

/// The GUI crates `egui` stands for in the table's "never" column.
const GUI: [&str; 5] = ["egui", "eframe", "egui_plot", "egui_extras", "rfd"];

/// One row of the crate table of `docs/layout.md`: the crate's path, the workspace crates
/// it may import and the outside crates it must not.
struct Row {
    path: String,
    allowed: Vec<String>,
    forbidden: Vec<String>,
}

/// The crate table of `docs/layout.md` (`| crate | path | what | may import (ours) | never |`):
/// the document is the one statement of the graph, and this reads it.
fn graph() -> Vec<Row> {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/layout.md"))
            .unwrap();
    let list = |cell: &str| -> Vec<String> {
        cell.split(',')
            .map(|w| w.trim().trim_matches('`').to_owned())
            .filter(|w| !w.is_empty() && w != "—")
            .collect()
    };
    let rows: Vec<Row> = text
        .lines()
        .skip_while(|l| !l.starts_with("| crate | path |"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split(" | ").collect();
            assert_eq!(cells.len(), 5, "a row of five cells: {l}");
            let first = list(cells[1]).remove(0);
            // The root crate's row names its folders (`src/`, ...).
            let path = if first.starts_with("crates/") {
                first
            } else {
                ".".to_owned()
            };
            let allowed = list(cells[3])
                .iter()
                .map(|c| format!("allan-{c}"))
                .collect();
            let forbidden = list(cells[4])
                .into_iter()
                .flat_map(|c| {
                    if c == "egui" {
                        GUI.map(str::to_owned).to_vec()
                    } else {
                        vec![c]
                    }
                })
                .collect();
            Row {
                path,
                allowed,
                forbidden,
            }
        })
        .collect();
    assert!(rows.len() >= 6, "the crate table of docs/layout.md");
    rows
}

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
    let graph = graph();
    let listed: BTreeSet<&str> = graph.iter().map(|g| g.path.as_str()).collect();
    assert_eq!(
        members, listed,
        "every member has its row in docs/layout.md"
    );
    let ours: BTreeSet<String> = graph
        .iter()
        .filter(|g| g.path != ".")
        .map(|g| g.path.trim_start_matches("crates/").to_owned())
        .collect();
    let mut wrong = Vec::new();
    for Row {
        path,
        allowed,
        forbidden,
    } in &graph
    {
        for dep in dependencies(&root.join(path).join("Cargo.toml")) {
            if ours.contains(&dep) && !allowed.contains(&dep) {
                wrong.push(format!("{path} imports {dep}"));
            }
            if forbidden.contains(&dep) {
                wrong.push(format!("{path} depends on {dep}"));
            }
        }
    }
    assert!(wrong.is_empty(), "against docs/layout.md: {wrong:?}");
}

#[test]
fn the_table_reads_as_written() {
    // The engine may import none of ours and never a GUI crate; the CLI may import the
    // engine and the reports.
    let graph = graph();
    let row = |p: &str| graph.iter().find(|r| r.path == p).unwrap();
    let core = row("crates/allan-core");
    assert!(core.allowed.is_empty() && core.forbidden.contains(&"eframe".to_owned()));
    assert_eq!(
        row("crates/allan-cli").allowed,
        ["allan-core", "allan-report"]
    );
    assert!(row(".").forbidden.contains(&"pyo3".to_owned()));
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
