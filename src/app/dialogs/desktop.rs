//! The desktop's own file dialog (rfd), run on a thread of its own: the window keeps
//! drawing while it is up, and its answer comes back on a channel polled each frame.
//!
//! rfd cannot say that it showed nothing: on Linux it asks the XDG desktop portal, then
//! runs zenity, and when neither is there it logs an error and returns `None`, as for a
//! cancel. So whether the desktop has a dialog is decided before asking, from what is
//! installed ([`available`]), never from how soon the answer came: a cancel is a cancel.
//! `ALLAN_STUDIO_FILE_DIALOG=app` (or `=desktop`) overrides the guess.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, TryRecvError};

/// What the desktop's dialog gave.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// One path or more (one for a save or a followed recording).
    Chosen(Vec<PathBuf>),
    Cancelled,
    /// No desktop dialog here (nothing installed shows one, or the setting says so).
    NoDesktopDialog,
}

/// Which dialog: files to open, one file to open, or a file to write with a suggested name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Kind {
    OpenMany,
    OpenOne,
    Save(String),
}

/// A dialog to show: its kind, title, filters (name and extensions, the first shown
/// first) and the folder it starts in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Request {
    pub kind: Kind,
    pub title: String,
    pub filters: Vec<(String, Vec<String>)>,
    pub dir: Option<PathBuf>,
}

impl Request {
    async fn show(self) -> Outcome {
        let mut d = rfd::AsyncFileDialog::new().set_title(&self.title);
        for (name, exts) in &self.filters {
            d = d.add_filter(name, exts);
        }
        if let Some(dir) = &self.dir {
            d = d.set_directory(dir);
        }
        let files = match self.kind {
            Kind::OpenMany => d.pick_files().await.unwrap_or_default(),
            Kind::OpenOne => d.pick_file().await.into_iter().collect(),
            Kind::Save(name) => d
                .set_file_name(name)
                .save_file()
                .await
                .into_iter()
                .collect(),
        };
        if files.is_empty() {
            Outcome::Cancelled
        } else {
            Outcome::Chosen(files.iter().map(|f| f.path().to_path_buf()).collect())
        }
    }
}

/// A dialog asked for; its [`Outcome`] once it closes.
pub struct Pending(Receiver<Outcome>);

impl Pending {
    /// The desktop's dialog for `request` on its own thread (the window repainted when it
    /// closes), or at once [`Outcome::NoDesktopDialog`] when [`available`] says none.
    pub fn ask(request: Request, ctx: &egui::Context) -> Self {
        let (tx, rx) = std::sync::mpsc::channel();
        if !available() {
            tx.send(Outcome::NoDesktopDialog).ok();
            return Self(rx);
        }
        let ctx = ctx.clone();
        // A thread that cannot start drops `tx`: `poll` then says no dialog.
        std::thread::Builder::new()
            .name("file dialog".into())
            .spawn(move || {
                tx.send(pollster::block_on(request.show())).ok();
                ctx.request_repaint();
            })
            .ok();
        Self(rx)
    }

    /// The outcome, once the dialog has closed.
    pub fn poll(&self) -> Option<Outcome> {
        match self.0.try_recv() {
            Ok(o) => Some(o),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(Outcome::NoDesktopDialog),
        }
    }
}

/// Whether the desktop shows a file dialog: on Linux and the BSDs, zenity on the `PATH`,
/// or a session bus with a desktop portal that has a file chooser (or a Flatpak sandbox,
/// which always has one); elsewhere always. `ALLAN_STUDIO_FILE_DIALOG` overrides it.
pub fn available() -> bool {
    match std::env::var("ALLAN_STUDIO_FILE_DIALOG").as_deref() {
        Ok("app") => return false,
        Ok("desktop") => return true,
        _ => {}
    }
    if cfg!(any(windows, target_os = "macos")) {
        return true;
    }
    let var = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty());
    let on_path =
        var("PATH").is_some_and(|p| std::env::split_paths(&p).any(|d| d.join("zenity").is_file()));
    let bus = var("DBUS_SESSION_BUS_ADDRESS").is_some()
        || var("XDG_RUNTIME_DIR").is_some_and(|d| Path::new(&d).join("bus").exists());
    on_path || Path::new("/.flatpak-info").exists() || (bus && portal_file_chooser())
}

/// A portal backend that says it implements the file chooser, in `XDG_DATA_DIRS`.
fn portal_file_chooser() -> bool {
    let dirs = std::env::var("XDG_DATA_DIRS")
        .ok()
        .filter(|d| !d.is_empty())
        .unwrap_or_else(|| "/usr/local/share:/usr/share".into());
    std::env::split_paths(&dirs).any(|d| {
        let Ok(rd) = std::fs::read_dir(d.join("xdg-desktop-portal/portals")) else {
            return false;
        };
        rd.filter_map(Result::ok).any(|e| {
            std::fs::read_to_string(e.path())
                .is_ok_and(|s| s.contains("org.freedesktop.impl.portal.FileChooser"))
        })
    })
}

/// A note while the desktop's dialog for `title` is awaited, with a way out; whether it
/// was taken.
pub fn waiting_ui(ctx: &egui::Context, title: &str) -> bool {
    let mut own = false;
    egui::Window::new("Waiting for the desktop's file dialog")
        .id(egui::Id::unique("desktop-dialog-wait"))
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_TOP, [0.0, 60.0])
        .show(ctx, |ui| {
            ui.label(format!("\u{201c}{title}\u{201d} is shown by the desktop."));
            ui.label("If it does not appear, or stays behind this window:");
            own = ui.button("Use Allan Studio's own file dialog").clicked();
        });
    own
}
