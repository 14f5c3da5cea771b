//! The desktop application: an eframe window over [`state::AppState`]. `logic` drains the
//! worker and applies commands, `ui` only draws and collects commands; the computation
//! runs in `allan-worker`, so the window never waits for it.

mod axes;
mod controls;
mod export;
mod logic;
mod plot;
mod raw;
mod state;
mod table;
mod tree;
mod ui;

use std::path::PathBuf;

use allan_core::fit::FitMethod;

pub use axes::number;
pub use state::{AppState, FitSettings, Settings, Source, View};

/// What a frame's widgets ask for; applied by `logic` before the next frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Open unit files, data files or a session file.
    Open(Vec<PathBuf>),
    /// Re-fit every curve with the current fit settings.
    Refit,
    SetMethod(FitMethod),
    /// Close a source.
    Close(u64),
    DismissError(usize),
    /// Write the report table: Markdown (paper layout) or CSV (long layout).
    ExportTable {
        path: PathBuf,
        markdown: bool,
    },
    /// Write the curves plot as PNG (from the next frame's screenshot).
    ExportPlot(PathBuf),
    SaveSession(PathBuf),
}

/// The bundled sample unit, found from the working folder or from the build's source.
pub fn sample_unit() -> Option<PathBuf> {
    let rel = PathBuf::from("sample_data/bins/unit.toml");
    let built = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(&rel);
    [rel, built].into_iter().find(|p| p.is_file())
}

/// Storage key of the settings.
const SETTINGS_KEY: &str = "allan-studio-settings";

/// The eframe application.
pub struct AllanApp {
    pub state: AppState,
}

impl AllanApp {
    /// The app with `files` opened (none: the last session if `restore`, else the
    /// sample unit).
    pub fn new(cc: &eframe::CreationContext<'_>, files: Vec<PathBuf>, restore: bool) -> Self {
        let settings: Settings = cc
            .storage
            .and_then(|s| s.get_string(SETTINGS_KEY))
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default();
        let mut state = AppState::new(settings);
        let ctx = cc.egui_ctx.clone();
        state.worker.set_wake(move || ctx.request_repaint());
        if !restore {
            state.settings.session.clear();
        }
        state.open_initial(files);
        Self { state }
    }
}

impl AppState {
    /// Opens `files`, or the last session's files, or the bundled sample unit.
    pub fn open_initial(&mut self, files: Vec<PathBuf>) {
        if !files.is_empty() {
            self.open(files);
            return;
        }
        let session: Vec<Vec<PathBuf>> = std::mem::take(&mut self.settings.session)
            .into_iter()
            .filter(|g| g.iter().all(|p| p.is_file()))
            .collect();
        if !session.is_empty() {
            session.into_iter().for_each(|g| self.open(g));
        } else if let Some(p) = sample_unit() {
            self.open(vec![p]);
        }
    }
}

impl eframe::App for AllanApp {
    fn logic(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        let Self { state } = self;
        state.logic();
        state.screenshot_logic(ctx);
        ctx.set_theme(if state.settings.dark {
            egui::Theme::Dark
        } else {
            egui::Theme::Light
        });
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.state.ui(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        let mut settings = self.state.settings.clone();
        settings.session = self
            .state
            .sources
            .iter()
            .map(|s| s.opened.clone())
            .collect();
        if let Ok(t) = serde_json::to_string(&settings) {
            storage.set_string(SETTINGS_KEY, t);
        }
    }
}

impl AppState {
    /// Asks for a screenshot when one is wanted and the analysis is shown, and writes it
    /// when it arrives (`--screenshot` then closes the window).
    fn screenshot_logic(&mut self, ctx: &egui::Context) {
        let shot = self
            .shot
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .take();
        let ppp = ctx.pixels_per_point();
        if let Some(image) = shot {
            self.shot_pending = false;
            if let Some(path) = self.plot_png.take() {
                let rect = self.plot_rect;
                self.write_png(&path, &image, rect, ppp);
            } else if let Some(path) = self.screenshot.take() {
                self.write_png(&path, &image, None, ppp);
                // The picture shows what went wrong; the exit status says it too.
                for e in &self.errors {
                    eprintln!("allan-studio: {}", e.text);
                    SCREENSHOT_ERRORS.store(true, std::sync::atomic::Ordering::Relaxed);
                }
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
        // Ready: every job done and the analysis drawn at least once since.
        let ready = (!self.busy() && !self.sources.is_empty()) || !self.errors.is_empty();
        let wanted = self.plot_png.is_some()
            || (self.screenshot.is_some() && ready && self.frames_ready > 2);
        self.frames_ready = if ready { self.frames_ready + 1 } else { 0 };
        if wanted && !self.shot_pending {
            self.shot_pending = true;
            let slot = self.shot.clone();
            let repaint = ctx.clone();
            ctx.request_screenshot(move |image| {
                *slot
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner) = Some(image);
                repaint.request_repaint();
            });
        }
        if self.screenshot.is_some() {
            ctx.request_repaint();
        }
    }
}

/// Set when a `--screenshot` run showed errors (the process then exits non-zero).
static SCREENSHOT_ERRORS: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Opens the window (blocking until it closes).
pub fn run_window(files: Vec<PathBuf>, screenshot: Option<PathBuf>) -> anyhow::Result<()> {
    let icon = image::load_from_memory(include_bytes!("../../assets/icon.png"))?.to_rgba8();
    let (w, h) = icon.dimensions();
    let viewport = egui::ViewportBuilder::default()
        .with_title("Allan Studio")
        .with_inner_size([1400.0, 900.0])
        .with_drag_and_drop(true)
        .with_icon(egui::IconData {
            rgba: icon.into_raw(),
            width: w,
            height: h,
        });
    let options = eframe::NativeOptions {
        viewport,
        // A screenshot run starts clean: no saved session.
        persist_window: screenshot.is_none(),
        ..Default::default()
    };
    eframe::run_native(
        "Allan Studio",
        options,
        Box::new(move |cc| {
            let restore = screenshot.is_none();
            let mut app = AllanApp::new(cc, files, restore);
            app.state.screenshot = screenshot;
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow::anyhow!("the window could not open: {e}"))?;
    if SCREENSHOT_ERRORS.load(std::sync::atomic::Ordering::Relaxed) {
        anyhow::bail!("the window showed errors (above)");
    }
    Ok(())
}
