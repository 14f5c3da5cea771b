//! The window's exports: the report tables of every source (through the shared table
//! writers), the curve data, and the window's screenshot as PNG. (Figures and the HTML
//! report: `figures.rs`.) Every file is written atomically and never over an opened file.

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
            Ok(CurveRows {
                unit: s.name(),
                channel: &spec.name,
                run,
                rate_unit: &spec.unit.label,
                curve: s.analysed(*r, *c)?,
                fits: FitMethod::ALL
                    .iter()
                    .filter_map(|&m| s.fit(*r, *c, m))
                    .collect(),
            })
        })
        .collect::<Result<_, String>>()?;
    if rows.is_empty() {
        return Err("no curve is shown".into());
    }
    Ok(curves_csv(&rows, settings))
}

/// PNG bytes of the window's screenshot `image`.
pub fn png_bytes(image: &egui::ColorImage) -> Result<Vec<u8>, String> {
    let [w, h] = image.size;
    let rgba: Vec<u8> = image.pixels.iter().flat_map(|p| p.to_array()).collect();
    let img =
        image::RgbaImage::from_raw(w as u32, h as u32, rgba).ok_or("internal error: image size")?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}
