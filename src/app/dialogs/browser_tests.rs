//! The in-app browser (the desktop's dialog is not driven here: it may be a real one).

use super::*;
use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

/// The in-app browser saving as `name` in `dir`, with the commands it gave.
fn saving(dir: PathBuf, name: &str) -> Harness<'static, (FileBrowser, Vec<Command>)> {
    let mut browser = FileBrowser::default();
    browser.go(dir);
    browser.start(Mode::Save {
        name: name.into(),
        purpose: SaveFor::Curves,
    });
    Harness::builder().with_size([800.0, 600.0]).build_ui_state(
        |ui, (b, out): &mut (FileBrowser, Vec<Command>)| out.extend(b.ui(ui.ctx())),
        (browser, Vec::new()),
    )
}

#[test]
fn save_over_an_existing_file_asks_first() {
    let dir = tempfile::tempdir().unwrap();
    let existing = dir.path().join("curves.csv");
    std::fs::write(&existing, "kept").unwrap();
    let mut h = saving(dir.path().to_path_buf(), "curves.csv");
    h.run();
    h.get_by_label("Save").click();
    h.run();
    // Nothing written yet: the browser asks.
    assert!(h.state().1.is_empty());
    h.get_by_label("curves.csv exists.");
    h.get_by_label("Replace").click();
    h.run();
    assert_eq!(h.state().1, vec![Command::ExportCurves(existing.clone())]);
    assert_eq!(std::fs::read_to_string(&existing).unwrap(), "kept");
    // A new name saves at once.
    let mut h = saving(dir.path().to_path_buf(), "new.csv");
    h.run();
    h.get_by_label("Save").click();
    h.run();
    assert_eq!(
        h.state().1,
        vec![Command::ExportCurves(dir.path().join("new.csv"))]
    );
}

#[test]
fn the_folder_is_read_once_per_visit_and_can_be_typed() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    std::fs::write(dir.path().join("a.csv"), "").unwrap();
    let mut h = saving(dir.path().to_path_buf(), "x.csv");
    h.run();
    h.get_by_label("a.csv");
    // A file made after the visit is not listed until the folder is read again.
    std::fs::write(dir.path().join("b.csv"), "").unwrap();
    h.run();
    assert!(h.query_by_label("b.csv").is_none());
    h.get_by_label("reload").click();
    h.run();
    h.get_by_label("b.csv");
    // The folder typed and Enter: the browser goes there.
    let sub = dir.path().join("sub");
    h.get_by_role_and_label(Role::TextInput, "folder").focus();
    h.step();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.key_press(egui::Key::Backspace);
    h.get_by_role_and_label(Role::TextInput, "folder")
        .type_text(&sub.display().to_string());
    h.step();
    h.key_press(egui::Key::Enter);
    h.run();
    assert_eq!(h.state().0.listing.dir, sub);
    assert!(h.query_by_label("a.csv").is_none());
}
