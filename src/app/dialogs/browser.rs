//! The file dialogs: the desktop's own (rfd, on a thread of its own: [`super::desktop`]),
//! and an in-app file browser where the desktop has none (decided from what is installed,
//! never from how soon the dialog returned), said once in the status line.

use std::path::PathBuf;

use super::desktop::{Kind, Outcome, Pending, Request, waiting_ui};
use crate::app::model::command::Command;

/// What a chosen save path is for.
#[derive(Debug, Clone, PartialEq)]
pub enum SaveFor {
    Table,
    Curves,
    Spectrum,
    Plot,
    Report,
    ImuConfig,
    Session,
    UnitFile(Box<crate::app::model::import_spec::ImportSpec>),
}

impl SaveFor {
    fn command(self, path: PathBuf) -> Command {
        match self {
            Self::Table => {
                let markdown = path
                    .extension()
                    .is_some_and(|e| e.eq_ignore_ascii_case("md"));
                Command::ExportTable { path, markdown }
            }
            Self::Curves => Command::ExportCurves(path),
            Self::Spectrum => Command::ExportSpectrum(path),
            Self::Plot => Command::ExportPlot(path),
            Self::Report => Command::ExportReport(path),
            Self::ImuConfig => Command::ExportImuConfig(path),
            Self::Session => Command::SaveSession(path),
            Self::UnitFile(spec) => Command::SaveUnitFile { spec: *spec, path },
        }
    }
}

/// The in-app browser's state.
enum Mode {
    /// Files to open; with `follow`, the one recording to follow.
    Open {
        selected: Vec<PathBuf>,
        follow: bool,
    },
    Save {
        name: String,
        purpose: SaveFor,
    },
}

impl Mode {
    /// The command for what the desktop's dialog gave (`paths` not empty).
    fn command(self, mut paths: Vec<PathBuf>) -> Command {
        match self {
            Self::Open { follow: true, .. } => Command::FollowFile(paths.remove(0)),
            Self::Open { .. } => Command::Open(paths),
            Self::Save { purpose, .. } => purpose.command(paths.remove(0)),
        }
    }
}

/// A folder's entries (folders first, then files, each by name), read once per visit.
#[derive(Default)]
struct Listing {
    dir: PathBuf,
    entries: Vec<(bool, PathBuf)>,
    error: Option<String>,
}

impl Listing {
    fn read(dir: PathBuf) -> Self {
        match std::fs::read_dir(&dir) {
            Ok(rd) => {
                let mut entries: Vec<(bool, PathBuf)> = rd
                    .filter_map(Result::ok)
                    .map(|e| (e.path().is_dir(), e.path()))
                    .collect();
                entries.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
                Self {
                    dir,
                    entries,
                    error: None,
                }
            }
            Err(e) => Self {
                error: Some(format!("{}: {e}", dir.display())),
                dir,
                entries: Vec::new(),
            },
        }
    }
}

#[derive(Default)]
pub struct FileBrowser {
    mode: Option<Mode>,
    listing: Listing,
    /// The folder field's text (typed: applied on Enter).
    dir_text: String,
    /// A save path that exists, waiting for "Replace".
    confirm: Option<PathBuf>,
    /// The desktop's dialog asked for, with the browser's mode should there be none, and
    /// its answer to wait for once asked (by `ui`, which has the context to repaint).
    asked: Option<(Request, Mode, Option<Pending>)>,
    /// The browser was said in the status line.
    said: bool,
    /// Allan Studio's own dialog was chosen over a desktop dialog that did not come (for
    /// the rest of the session).
    own: bool,
    pub notice: Option<String>,
}

impl FileBrowser {
    fn start(&mut self, mode: Mode) {
        let dir = if self.listing.dir.as_os_str().is_empty() {
            std::env::current_dir().unwrap_or_else(|_| PathBuf::from("/"))
        } else {
            self.listing.dir.clone()
        };
        self.go(dir);
        self.confirm = None;
        self.mode = Some(mode);
    }

    fn go(&mut self, dir: PathBuf) {
        self.dir_text = dir.display().to_string();
        self.listing = Listing::read(dir);
    }

    /// Files to open, from the desktop's dialog or (when there is none) the browser.
    pub fn open(&mut self) {
        // The files asked for first (the dialog shows its first filter), then all.
        let exts = ["toml", "csv", "txt", "dat", "gz", "json"];
        let filters = [("unit, data or session", &exts[..]), ("all files", &["*"])];
        let mode = Mode::Open {
            selected: Vec::new(),
            follow: false,
        };
        self.ask(
            Kind::OpenMany,
            "Open unit files, data files or a session",
            &filters,
            mode,
        );
    }

    /// A recording to follow as it grows (one file), the same way.
    pub fn follow(&mut self) {
        let filters = [
            ("text data", &["csv", "txt", "dat"][..]),
            ("all files", &["*"]),
        ];
        let mode = Mode::Open {
            selected: Vec::new(),
            follow: true,
        };
        let title = "Follow a recording a logger is still writing";
        self.ask(Kind::OpenOne, title, &filters, mode);
    }

    /// A file to write, for `purpose`.
    pub fn save(&mut self, title: &str, filters: &[(&str, &str)], name: &str, purpose: SaveFor) {
        let filters: Vec<(&str, &[&str])> = filters
            .iter()
            .map(|(n, e)| (*n, std::slice::from_ref(e)))
            .collect();
        let mode = Mode::Save {
            name: name.to_owned(),
            purpose,
        };
        self.ask(Kind::Save(name.into()), title, &filters, mode);
    }

    fn ask(&mut self, kind: Kind, title: &str, filters: &[(&str, &[&str])], mode: Mode) {
        if self.mode.is_some() || self.asked.is_some() {
            self.notice = Some("A file dialog is open already".into());
            return;
        }
        let filters = filters
            .iter()
            .map(|(n, e)| ((*n).into(), e.iter().map(|e| (*e).into()).collect()))
            .collect();
        let dir = Some(self.listing.dir.clone()).filter(|d| !d.as_os_str().is_empty());
        let request = Request {
            kind,
            title: title.into(),
            filters,
            dir,
        };
        self.asked = Some((request, mode, None));
    }

    /// The desktop's answer, once in; the browser when the desktop has none.
    fn desktop(&mut self, ctx: &egui::Context, out: &mut Vec<Command>) {
        let Some((request, mode, pending)) = self.asked.take() else {
            return;
        };
        if self.own {
            self.start(mode);
            return;
        }
        let pending = pending.unwrap_or_else(|| Pending::ask(request.clone(), ctx));
        match pending.poll() {
            None => {
                // The desktop's dialog may never come (a portal that hangs, a guess that
                // was wrong): say that it is awaited, and offer the own one instead.
                if waiting_ui(ctx, &request.title) {
                    self.own = true;
                    self.notice = Some(
                        "The desktop's file dialog did not come: using Allan Studio's own for this session"
                            .into(),
                    );
                    self.start(mode);
                } else {
                    self.asked = Some((request, mode, Some(pending)));
                }
            }
            Some(Outcome::Chosen(paths)) => {
                if let Some(d) = paths[0].parent() {
                    self.listing.dir = d.to_path_buf();
                }
                out.push(mode.command(paths));
            }
            Some(Outcome::Cancelled) => {}
            Some(Outcome::NoDesktopDialog) => {
                if !std::mem::replace(&mut self.said, true) {
                    self.notice = Some(
                        "The desktop shows no file dialog here (no portal or zenity): \
                         using Allan Studio's own"
                            .into(),
                    );
                }
                self.start(mode);
            }
        }
    }

    pub fn ui(&mut self, ctx: &egui::Context) -> Vec<Command> {
        let mut out = Vec::new();
        self.desktop(ctx, &mut out);
        let Some(mode) = &mut self.mode else {
            return out;
        };
        let mut close = false;
        let title = match mode {
            Mode::Open { follow: true, .. } => "Follow a recording",
            Mode::Open { .. } => "Open files",
            Mode::Save { .. } => "Save as",
        };
        let mut go = None;
        let listing = &self.listing;
        egui::Window::new(title)
            .id(egui::Id::unique("file-browser"))
            .collapsible(false)
            .default_size([620.0, 480.0])
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    if ui.button("up").on_hover_text("The folder above").clicked() {
                        go = listing.dir.parent().map(PathBuf::from);
                    }
                    if ui
                        .button("reload")
                        .on_hover_text("Read the folder again")
                        .clicked()
                    {
                        go = Some(listing.dir.clone());
                    }
                    let l = ui.label("folder");
                    let field =
                        egui::TextEdit::singleline(&mut self.dir_text).desired_width(f32::INFINITY);
                    let r = ui.add(field).labelled_by(l.id);
                    if r.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                        go = Some(PathBuf::from(self.dir_text.trim()));
                    }
                });
                if let Some(e) = &listing.error {
                    ui.colored_label(ui.visuals().error_fg_color, e);
                }
                ui.separator();
                egui::ScrollArea::vertical()
                    .max_height(320.0)
                    .auto_shrink([false, false])
                    .show(ui, |ui| {
                        for (is_dir, p) in &listing.entries {
                            let name = p
                                .file_name()
                                .map_or(String::new(), |n| n.to_string_lossy().into_owned());
                            if *is_dir {
                                if ui.selectable_label(false, format!("{name}/")).clicked() {
                                    go = Some(p.clone());
                                }
                                continue;
                            }
                            match mode {
                                Mode::Open { selected, follow } => {
                                    let mut on = selected.contains(p);
                                    if ui.checkbox(&mut on, &name).changed() {
                                        if on {
                                            if *follow {
                                                selected.clear();
                                            }
                                            selected.push(p.clone());
                                        } else {
                                            selected.retain(|s| s != p);
                                        }
                                    }
                                }
                                Mode::Save { name: n, .. } => {
                                    if ui.selectable_label(*n == name, &name).clicked() {
                                        *n = name.clone();
                                        self.confirm = None;
                                    }
                                }
                            }
                        }
                    });
                ui.separator();
                ui.horizontal(|ui| match mode {
                    Mode::Open {
                        selected,
                        follow: true,
                    } => {
                        if ui
                            .add_enabled(selected.len() == 1, egui::Button::new("Follow"))
                            .clicked()
                        {
                            out.push(Command::FollowFile(selected.remove(0)));
                            close = true;
                        }
                    }
                    Mode::Open { selected, .. } => {
                        let label = match selected.len() {
                            1 => "Open 1 file".to_owned(),
                            n => format!("Open {n} files"),
                        };
                        if ui
                            .add_enabled(!selected.is_empty(), egui::Button::new(label))
                            .clicked()
                        {
                            out.push(Command::Open(std::mem::take(selected)));
                            close = true;
                        }
                    }
                    Mode::Save { name, purpose } => {
                        let l = ui.label("file name");
                        if ui.text_edit_singleline(name).labelled_by(l.id).changed() {
                            self.confirm = None;
                        }
                        let path = listing.dir.join(name.trim());
                        if let Some(c) = self.confirm.clone() {
                            ui.colored_label(
                                ui.visuals().warn_fg_color,
                                format!("{} exists.", name.trim()),
                            );
                            if ui.button("Replace").clicked() {
                                out.push(purpose.clone().command(c));
                                close = true;
                            }
                        } else if ui
                            .add_enabled(!name.trim().is_empty(), egui::Button::new("Save"))
                            .clicked()
                        {
                            // An existing file is replaced only when asked twice.
                            if path.exists() {
                                self.confirm = Some(path);
                            } else {
                                out.push(purpose.clone().command(path));
                                close = true;
                            }
                        }
                    }
                });
                if ui.button("Cancel").clicked() {
                    close = true;
                }
            });
        if let Some(d) = go {
            self.go(d);
        }
        if close {
            self.mode = None;
        }
        out
    }
}

#[cfg(test)]
#[path = "browser_tests.rs"]
mod tests;
