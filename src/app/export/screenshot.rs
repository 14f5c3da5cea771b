//! The screenshot of the window for `--screenshot PATH`: the whole window once the analysis
//! is shown, then the window closes. (Figures are drawn for print, not screenshots: see
//! `allan_report::figure`.)

use std::path::PathBuf;
use std::sync::{Arc, Mutex, PoisonError};

use crate::app::export::png_bytes;
use crate::app::model::Model;

type Shot = Arc<Mutex<Option<Arc<egui::ColorImage>>>>;

#[derive(Default)]
pub struct Screenshot {
    /// Where a PNG of the whole window goes, then the app exits.
    pub window_png: Option<PathBuf>,
    /// Whether the `--screenshot` run showed errors (the process then exits non-zero).
    pub showed_errors: bool,
    shot: Shot,
    pending: bool,
    /// Frames drawn since every job finished (a screenshot waits for a few).
    frames_ready: u32,
}

impl Screenshot {
    /// Asks for a screenshot when one is wanted and the analysis is shown, and writes it
    /// when it arrives.
    pub fn logic(&mut self, ctx: &egui::Context, model: &Model) {
        let image = self
            .shot
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take();
        if let Some(image) = image {
            self.pending = false;
            if let Some(path) = self.window_png.take() {
                // Written here, not on the worker: the window closes right after.
                let written = png_bytes(&image).and_then(|b| {
                    allan_report::write_atomic(&path, &b, &model.inputs())
                        .map_err(|e| e.to_string())
                });
                if let Err(e) = written {
                    eprintln!("allan-studio: {e}");
                    self.showed_errors = true;
                }
                // The picture shows what went wrong; the exit status says it too.
                for e in &model.errors {
                    eprintln!("allan-studio: {e}");
                    self.showed_errors = true;
                }
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
        // Ready: the analysis shown, an error, or a dialog (import, bag) waiting for the user.
        let ready = (!model.busy() && !model.sources.is_empty())
            || !model.errors.is_empty()
            || ((model.import.is_some() || model.bag.is_some()) && !model.busy());
        let wanted = self.window_png.is_some() && ready && self.frames_ready > 2;
        self.frames_ready = if ready { self.frames_ready + 1 } else { 0 };
        if wanted && !self.pending {
            self.pending = true;
            let slot = self.shot.clone();
            let repaint = ctx.clone();
            ctx.request_screenshot(move |image| {
                *slot.lock().unwrap_or_else(PoisonError::into_inner) = Some(image);
                repaint.request_repaint();
            });
        }
        // Frames keep coming until the shot is taken: at once when it is due, else at
        // 10 Hz, as the busy indicator draws them (the worker's results wake the window
        // anyway; drawing more frames takes the cores from the analysis under a software
        // renderer).
        if self.window_png.is_some() {
            if ready {
                ctx.request_repaint();
            } else {
                ctx.request_repaint_after(std::time::Duration::from_millis(100));
            }
        }
    }
}
