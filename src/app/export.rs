//! Exports: the report table (CSV, with `;` and decimal commas as an option, or Markdown),
//! the plot as PNG (cropped from a screenshot of the window), and session files. Every
//! file is written atomically and never over an opened file.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::state::{AppState, Notice};
use crate::cli::report::{Style, long, paper};
use crate::cli::write_atomic;

/// What a session file holds: the groups of files opened together, in order.
#[derive(Debug, Serialize, Deserialize)]
struct SessionFile {
    allan_studio_session: u32,
    sources: Vec<Vec<PathBuf>>,
}

impl AppState {
    /// Every file opened (they are never overwritten).
    fn inputs(&self) -> Vec<PathBuf> {
        let mut v: Vec<PathBuf> = self
            .sources
            .iter()
            .flat_map(|s| s.opened.iter().chain(&s.unit.spec.runs).cloned())
            .collect();
        v.extend(self.sources.iter().map(|s| s.unit.spec.path.clone()));
        v
    }

    /// The text of the report tables of every source: the paper's layout in Markdown, or
    /// the long layout in CSV. `None` while a table is still being computed.
    pub fn table_text(&self, markdown: bool) -> Result<String, String> {
        let style = if markdown {
            Style::Markdown
        } else {
            Style::Csv {
                decimal_comma: self.settings.decimal_comma,
            }
        };
        let mut out = String::new();
        for s in &self.sources {
            match &s.report {
                Some(Ok(r)) if markdown => out.push_str(&paper(r, style)),
                Some(Ok(r)) => {
                    let t = long(r, style);
                    // One header for all sources.
                    let skip = if out.is_empty() { 0 } else { 1 };
                    for line in t.lines().skip(skip) {
                        out.push_str(line);
                        out.push('\n');
                    }
                }
                Some(Err(e)) => return Err(format!("{}: {e}", s.name())),
                None => return Err(format!("{}: the table is still being computed", s.name())),
            }
        }
        if out.is_empty() {
            return Err("nothing to export: open a unit or data files first".into());
        }
        Ok(out)
    }

    pub fn export_table(&mut self, path: &Path, markdown: bool) {
        let result = self.table_text(markdown).and_then(|t| {
            write_atomic(path, t.as_bytes(), &self.inputs()).map_err(|e| e.to_string())
        });
        self.report_write(path, result);
    }

    fn report_write(&mut self, path: &Path, result: Result<(), String>) {
        match result {
            Ok(()) => self.status = format!("wrote {}", path.display()),
            Err(e) => self.errors.push(Notice {
                text: format!("Export to {}: {e}", path.display()),
            }),
        }
    }

    /// Writes the window's screenshot `image`, cropped to `rect` (points) when given.
    pub fn write_png(
        &mut self,
        path: &Path,
        image: &egui::ColorImage,
        rect: Option<egui::Rect>,
        pixels_per_point: f32,
    ) {
        let result = png_bytes(image, rect, pixels_per_point)
            .and_then(|b| write_atomic(path, &b, &self.inputs()).map_err(|e| e.to_string()));
        self.report_write(path, result);
    }

    pub fn save_session(&mut self, path: &Path) {
        let file = SessionFile {
            allan_studio_session: 1,
            sources: self.sources.iter().map(|s| s.opened.clone()).collect(),
        };
        let result = serde_json::to_string_pretty(&file)
            .map_err(|e| e.to_string())
            .and_then(|t| {
                write_atomic(path, t.as_bytes(), &self.inputs()).map_err(|e| e.to_string())
            });
        self.report_write(path, result);
    }
}

/// The groups of files of a session file.
pub fn read_session(path: &Path) -> Result<Vec<Vec<PathBuf>>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let s: SessionFile = serde_json::from_str(&text)
        .map_err(|e| format!("{}: not an Allan Studio session file: {e}", path.display()))?;
    Ok(s.sources)
}

/// PNG bytes of `image`, cropped to `rect` (in points) when given.
fn png_bytes(
    image: &egui::ColorImage,
    rect: Option<egui::Rect>,
    pixels_per_point: f32,
) -> Result<Vec<u8>, String> {
    let [w, h] = image.size;
    let (x0, y0, x1, y1) = match rect {
        Some(r) => {
            let s = pixels_per_point;
            let clamp = |v: f32, max: usize| (v * s).round().clamp(0.0, max as f32) as usize;
            (
                clamp(r.min.x, w),
                clamp(r.min.y, h),
                clamp(r.max.x, w),
                clamp(r.max.y, h),
            )
        }
        None => (0, 0, w, h),
    };
    if x1 <= x0 || y1 <= y0 {
        return Err("nothing to write: the plot is not on screen".into());
    }
    let mut rgba = Vec::with_capacity((x1 - x0) * (y1 - y0) * 4);
    for y in y0..y1 {
        for p in &image.pixels[y * w + x0..y * w + x1] {
            rgba.extend_from_slice(&p.to_array());
        }
    }
    let img = image::RgbaImage::from_raw((x1 - x0) as u32, (y1 - y0) as u32, rgba)
        .ok_or("internal error: image size")?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}
