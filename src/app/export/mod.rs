//! The window's exports, all on one path: what a file needs is gathered from the model on
//! the UI thread ([`gather`]: owned copies, shared curves), turned into bytes and written
//! atomically (never over an opened input) on the worker (`Model::export`), and reported
//! back as `Message::Written`. Here: the report tables, the curve data, the spectrum, the
//! session and unit files; `figures.rs` the figures and the HTML report; `vio_export.rs`
//! the IMU config; `screenshot.rs` the window's own screenshot.

pub mod figures;
pub mod provenance;
pub(crate) mod screenshot;
pub(crate) mod vio_export;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use allan_core::AllanVariance;
use allan_core::fit::{Fit, FitMethod};
use allan_core::report::Report;
use allan_core::unit::to_toml;

use crate::app::model::Model;
use crate::app::model::command::Command;
use crate::app::model::jobs::Render;
use crate::app::model::session::session_text;
use allan_report::curves::{CurveRows, curves_csv};
use allan_report::provenance::Provenance;
use allan_report::{Style, long, paper};

/// The file `command` exports and the work that makes its bytes, gathered from `model`;
/// `None` when `command` is no export.
pub fn gather(model: &Model, command: &Command) -> Option<(PathBuf, Result<Render, String>)> {
    let text =
        |t: Result<String, String>| t.map(|t| -> Render { Box::new(move || Ok(t.into_bytes())) });
    Some(match command {
        Command::ExportTable { path, markdown } => {
            let markdown = *markdown;
            let comma = model.settings.decimal_comma;
            let render = reports(model).map(|(reports, provenance)| -> Render {
                Box::new(move || {
                    let settings = provenance::lines(&provenance)?;
                    table_text(&reports, markdown, comma, &settings)
                })
            });
            (path.clone(), render)
        }
        Command::ExportCurves(path) => {
            let render = shown_curves(model).and_then(|curves| {
                let provenance = provenance::of_sources(provenance::shown_sources(model))?;
                Ok(Box::new(move || {
                    let settings = provenance::lines(&provenance)?;
                    Ok(curves_text(&curves, &settings))
                }) as Render)
            });
            (path.clone(), render)
        }
        Command::ExportSpectrum(path) => {
            let render = crate::app::views::spectrum::export_text(model).and_then(|csv| {
                let s = model.chosen_source().ok_or("nothing to export")?;
                let provenance = provenance::of_source(s)?;
                Ok(Box::new(move || {
                    let lines = provenance.lines().map_err(|e| e.to_string())?;
                    Ok(allan_report::with_comments(&lines, &csv).into_bytes())
                }) as Render)
            });
            (path.clone(), render)
        }
        Command::SaveSession(path) => (
            path.clone(),
            text(session_text(&model.sources, &model.settings, path)),
        ),
        Command::SaveUnitFile { spec, path } => {
            let dir = path.parent().unwrap_or(Path::new("."));
            let toml = spec
                .unit()
                .and_then(|u| to_toml(&u, dir).map_err(|e| e.to_string()));
            (path.clone(), text(toml))
        }
        Command::ExportPlot(path) => (path.clone(), figures::figure_render(model, path)),
        Command::ExportReport(path) => (path.clone(), figures::report_render(model)),
        Command::ExportImuConfig(path) => (path.clone(), vio_export::imu_config_render(model)),
        _ => return None,
    })
}

/// Each source's name with its provenance.
type Named = Vec<(String, Provenance)>;

/// Every source's complete report (copied) with its provenance, or why one is not there.
fn reports(model: &Model) -> Result<(Vec<Report>, Named), String> {
    if model.sources.is_empty() {
        return Err("nothing to export: open a unit or data files first".into());
    }
    let reports = model
        .sources
        .iter()
        .map(|s| s.complete_report().cloned())
        .collect::<Result<_, String>>()?;
    Ok((reports, provenance::of_sources(&model.sources)?))
}

/// The report tables of every source: the paper's layout in Markdown, or the long layout
/// in CSV (one header for all). An error while a table is still being computed.
fn table_text(
    reports: &[Report],
    markdown: bool,
    decimal_comma: bool,
    settings: &[String],
) -> Result<Vec<u8>, String> {
    let style = if markdown {
        Style::Markdown
    } else {
        Style::Csv { decimal_comma }
    };
    let mut out = String::new();
    for report in reports {
        match report {
            // The provenance of every source once, at the head.
            r if markdown && out.is_empty() => out.push_str(&paper(r, style, settings)),
            r if markdown => out.push_str(&paper(r, style, &[])),
            // One head (provenance, column names) for all sources.
            r if out.is_empty() => out.push_str(&long(r, style, settings)),
            r => {
                for line in long(r, style, &[]).lines().skip(1) {
                    out.push_str(line);
                    out.push('\n');
                }
            }
        }
    }
    if out.is_empty() {
        return Err("nothing to export: open a unit or data files first".into());
    }
    Ok(out.into_bytes())
}

/// A shown curve with what its rows need, owned.
struct ShownCurve {
    unit: String,
    channel: String,
    run: String,
    rate_unit: String,
    curve: Arc<AllanVariance>,
    fits: Vec<Fit>,
}

/// The shown curves with their fits; an error while one is still being analysed.
fn shown_curves(model: &Model) -> Result<Vec<ShownCurve>, String> {
    let curves: Vec<ShownCurve> = model
        .sources
        .iter()
        .flat_map(|s| s.shown().map(move |(c, r)| (s, c, r)))
        .map(|(s, c, r)| {
            let spec = &s.unit.spec.channels[c];
            Ok(ShownCurve {
                unit: s.name().to_owned(),
                channel: spec.name.clone(),
                run: s.run_name(r),
                rate_unit: spec.unit.label.clone(),
                curve: s.analysed(r, c)?.clone(),
                fits: FitMethod::ALL
                    .iter()
                    .filter_map(|&m| s.fit(r, c, m).cloned())
                    .collect(),
            })
        })
        .collect::<Result<_, String>>()?;
    if curves.is_empty() {
        return Err("no curve is shown".into());
    }
    Ok(curves)
}

/// The points of the shown curves as CSV.
fn curves_text(curves: &[ShownCurve], settings: &[String]) -> Vec<u8> {
    let rows: Vec<CurveRows<'_>> = curves
        .iter()
        .map(|c| CurveRows {
            unit: &c.unit,
            channel: &c.channel,
            run: &c.run,
            rate_unit: &c.rate_unit,
            curve: &c.curve,
            fits: c.fits.iter().collect(),
        })
        .collect();
    curves_csv(&rows, settings).into_bytes()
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
