//! The desktop application: an eframe window over a [`Studio`]: the model
//! ([`model::Model`], changed only by commands), one type per panel that draws from the
//! model and gives back commands, and the screenshot plumbing. The computation runs in
//! `allan-worker`, so the window never waits for it.

pub mod dialogs;
pub mod export;
pub mod model;
pub mod panels;
pub mod plot;
mod studio;
mod timing;
pub mod views;
mod widgets;

use std::path::PathBuf;

pub use allan_report::figure::number;
pub use model::Model;
pub use model::command::{Command, UICommand};
use model::import_spec::SessionSource;
pub use model::keys::CurveId;
pub use model::settings::Settings;
pub use plot::limits::AxisLimits;
pub use studio::Studio;
pub use timing::mark_launch;
pub use views::curves::curves_shown;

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
    pub studio: Studio,
}

impl AllanApp {
    /// The app with `files` opened (none: the last session if `restore`, else the sample
    /// unit).
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        files: Vec<PathBuf>,
        follow: Option<PathBuf>,
        restore: bool,
    ) -> Self {
        let mut settings: Settings = cc
            .storage
            .and_then(|s| eframe::get_value(s, SETTINGS_KEY))
            .unwrap_or_default();
        let session = if restore {
            std::mem::take(&mut settings.last_session)
        } else {
            Vec::new()
        };
        let mut model = Model::new(settings);
        let ctx = cc.egui_ctx.clone();
        model.set_wake(move || ctx.request_repaint());
        match follow {
            // A recording to follow: the import dialog on it, nothing else opened.
            Some(path) if files.is_empty() => model.apply(Command::FollowFile(path)),
            Some(path) => {
                open_initial(&mut model, files, session);
                model.apply(Command::FollowFile(path));
            }
            None => open_initial(&mut model, files, session),
        }
        Self {
            studio: Studio::new(model),
        }
    }
}

/// Opens `files`, or what was open at the last exit (data files read as they were
/// imported, without the dialog), or the bundled sample unit.
pub fn open_initial(model: &mut Model, files: Vec<PathBuf>, session: Vec<SessionSource>) {
    if !files.is_empty() {
        model.apply(Command::Open(files));
        return;
    }
    let session: Vec<SessionSource> = session
        .into_iter()
        .filter(|s| s.files.iter().all(|p| p.is_file()))
        .collect();
    if !session.is_empty() {
        for s in session {
            model.apply(Command::Reopen(s));
        }
    } else if let Some(p) = sample_unit() {
        model.apply(Command::Open(vec![p]));
    }
}

impl eframe::App for AllanApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.studio.frame(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        let mut settings = self.studio.model.settings.clone();
        settings.last_session = self
            .studio
            .model
            .sources
            .iter()
            .map(|s| SessionSource {
                files: s.opened.clone(),
                import: s.import.clone(),
                steps: s.steps.clone(),
            })
            .collect();
        eframe::set_value(storage, SETTINGS_KEY, &settings);
    }
}

/// Opens the window (blocking until it closes).
pub fn run_window(
    files: Vec<PathBuf>,
    follow: Option<PathBuf>,
    screenshot: Option<PathBuf>,
    timing: bool,
) -> anyhow::Result<()> {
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
    let errors = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let flag = errors.clone();
    eframe::run_native(
        "Allan Studio",
        options,
        Box::new(move |cc| {
            let restore = screenshot.is_none();
            let mut app = AllanApp::new(cc, files, follow, restore);
            app.studio.screenshot.window_png = screenshot;
            app.studio.timing.print = timing;
            Ok(Box::new(ScreenshotExit { app, flag }))
        }),
    )
    .map_err(|e| anyhow::anyhow!("the window could not open: {e}"))?;
    if errors.load(std::sync::atomic::Ordering::Relaxed) {
        anyhow::bail!("the window showed errors (above)");
    }
    Ok(())
}

/// Passes on the `--screenshot` run's error flag when the window closes.
struct ScreenshotExit {
    app: AllanApp,
    flag: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl eframe::App for ScreenshotExit {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.app.ui(ui, frame);
        if self.app.studio.screenshot.showed_errors {
            self.flag.store(true, std::sync::atomic::Ordering::Relaxed);
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.app.save(storage);
    }
}
