//! The window's exports: the report tables of every source (through the shared table
//! writers) and the plot as PNG (cropped from a screenshot of the window). Every file is
//! written atomically and never over an opened file.

use std::path::{Path, PathBuf};

use super::source::Source;
use allan_core::fit::FitMethod;

use crate::export::curves::{CurveRows, curves_csv};
use crate::export::{Style, long, paper, write_atomic};

/// Writes `bytes` to `path` atomically, never over one of `inputs`.
pub fn write(path: &Path, bytes: &[u8], inputs: &[PathBuf]) -> Result<(), String> {
    write_atomic(path, bytes, inputs).map_err(|e| e.to_string())
}

/// The report tables of every source: the paper's layout in Markdown, or the long layout
/// in CSV (one header for all). An error while a table is still being computed.
pub fn table_text(
    sources: &[Source],
    markdown: bool,
    decimal_comma: bool,
    settings: &[String],
) -> Result<String, String> {
    let style = if markdown {
        Style::Markdown
    } else {
        Style::Csv { decimal_comma }
    };
    let mut out = String::new();
    for s in sources {
        match &s.report {
            Some((Ok(r), _)) if markdown => out.push_str(&paper(r, style, settings)),
            // One head (settings, column names) for all sources.
            Some((Ok(r), _)) if out.is_empty() => out.push_str(&long(r, style, settings)),
            Some((Ok(r), _)) => {
                for line in long(r, style, &[]).lines().skip(1) {
                    out.push_str(line);
                    out.push('\n');
                }
            }
            Some((Err(e), _)) => return Err(format!("{}: {e}", s.name())),
            None => return Err(format!("{}: the table is still being computed", s.name())),
        }
    }
    if out.is_empty() {
        return Err("nothing to export: open a unit or data files first".into());
    }
    Ok(out)
}

/// The points of the shown curves as CSV.
pub fn curves_text(sources: &[Source], settings: &[String]) -> Result<String, String> {
    let names: Vec<(usize, usize, usize, String)> = sources
        .iter()
        .enumerate()
        .flat_map(|(i, s)| s.shown().map(move |(c, r)| (i, c, r, s.run_name(r))))
        .collect();
    let rows: Vec<CurveRows<'_>> = names
        .iter()
        .map(|(i, c, r, run)| {
            let s = &sources[*i];
            let spec = &s.unit.spec.channels[*c];
            CurveRows {
                unit: s.name(),
                channel: &spec.name,
                run,
                rate_unit: &spec.unit.label,
                curve: s.curve(*r, *c),
                fits: FitMethod::ALL
                    .iter()
                    .filter_map(|&m| s.fit(*r, *c, m))
                    .collect(),
            }
        })
        .collect();
    if rows.is_empty() {
        return Err("no curve is shown".into());
    }
    Ok(curves_csv(&rows, settings))
}

/// PNG bytes of `image`, cropped to `rect` (in points) when given.
pub fn png_bytes(
    image: &egui::ColorImage,
    rect: Option<egui::Rect>,
    pixels_per_point: f32,
) -> Result<Vec<u8>, String> {
    let [w, h] = image.size;
    let (x0, y0, x1, y1) = match rect {
        Some(r) => {
            let clamp =
                |v: f32, max: usize| (v * pixels_per_point).round().clamp(0.0, max as f32) as usize;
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
