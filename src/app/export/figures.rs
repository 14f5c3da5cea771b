//! The window's figures for print and its one-file report: the plot of the view (the
//! curves as drawn, or the compare grid) through the same plot model the window draws, as
//! SVG or PNG; the HTML report of the chosen curve's unit.

use std::path::Path;

use allan_core::AllanVariance;

use crate::app::export::provenance;
use crate::app::model::Model;
use crate::app::model::jobs::Render;
use crate::app::model::keys::CurveId;
use crate::app::model::settings::{View, other_method};
use crate::app::plot::drawn::panel;
use crate::app::views::curves::{drawn_curves, plot_style, shown_ids};
use allan_report::figure::{Figure, FigurePanel, png, svg};
use allan_report::html::{HtmlOptions, RunFile, html_report};

/// The panel of `ids` drawn as the window draws them (`decorated` gets the term lines and
/// tangents when `marks`).
fn view_panel(
    model: &Model,
    ids: &[CurveId],
    decorated: Option<CurveId>,
    marks: bool,
) -> FigurePanel {
    let curves = drawn_curves(model, ids);
    let mut style = plot_style(model, &curves, "figure", false);
    style.decorated = decorated;
    style.terms &= marks;
    style.tangents &= marks;
    let method = model.settings.fit.method;
    FigurePanel {
        title: String::new(),
        y_label: style.y_label.clone(),
        panel: panel(&curves, &style),
        methods: [method, other_method(method)].map(|m| m.label().to_owned()),
    }
}

/// The figure of the view: the curves view's plot, or the compare grid of the first unit.
pub fn view_figure(model: &Model) -> Result<Figure, String> {
    let method = model.settings.fit.method.label();
    if model.settings.view == View::Compare {
        let s = model
            .sources
            .first()
            .ok_or("nothing to draw: open a unit first")?;
        let panels = (0..s.channels())
            .map(|c| {
                let mut p = view_panel(model, &s.run_ids(c), None, false);
                p.title = s.unit.spec.channels[c].name.clone();
                p
            })
            .collect();
        Ok(Figure {
            title: format!("{}: {method} fits", s.name()),
            panels,
            caption: String::new(),
            metadata: Vec::new(),
        })
    } else {
        let ids = shown_ids(model);
        if ids.is_empty() {
            return Err("nothing to draw: no curve is shown".into());
        }
        let decorated = model
            .selected
            .filter(|s| ids.contains(s))
            .or_else(|| ids.first().copied());
        let mut names: Vec<String> = Vec::new();
        for id in &ids {
            if let Some(s) = model.sources.iter().find(|s| s.id == id.source) {
                let n = format!("{} {}", s.name(), s.unit.spec.channels[id.channel].name);
                if !names.contains(&n) {
                    names.push(n);
                }
            }
        }
        let mut p = view_panel(model, &ids, decorated, true);
        p.title = format!("{method} fit");
        Ok(Figure {
            title: names.join(", "),
            panels: vec![p],
            caption: String::new(),
            metadata: Vec::new(),
        })
    }
}

/// The figure of the view, drawn on the worker as `path`'s format: SVG for `.svg`, else
/// PNG.
pub fn figure_render(model: &Model, path: &Path) -> Result<Render, String> {
    let mut fig = view_figure(model)?;
    // What produced the curves drawn: a caption under them, every line in an SVG's
    // metadata.
    let sources = match model.settings.view {
        View::Compare => model.sources.iter().take(1).collect(),
        _ => provenance::shown_sources(model),
    };
    let provenance = provenance::of_sources(sources)?;
    let o = model.settings.figure;
    let is_svg = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
    Ok(Box::new(move || {
        fig.metadata = provenance::lines(&provenance)?;
        fig.caption = provenance
            .iter()
            .map(|(name, p)| {
                let c = p.caption_with_files().map_err(|e| e.to_string())?;
                Ok(if provenance.len() == 1 {
                    c
                } else {
                    format!("{name}: {c}")
                })
            })
            .collect::<Result<Vec<_>, String>>()?
            .join(" | ");
        if is_svg {
            svg(&fig, &o).map(String::into_bytes)
        } else {
            png(&fig, &o)
        }
        .map_err(|e| e.to_string())
    }))
}

/// The HTML report of the chosen curve's unit (else the first one): the runs are read
/// (and hashed) and the page written on the worker.
pub fn report_render(model: &Model) -> Result<Render, String> {
    let s = model
        .chosen_source()
        .ok_or("nothing to report: open a unit or data files first")?;
    let report = s.complete_report()?.clone();
    let curves = s.all_curves()?;
    let runs = s.unit.spec.runs.clone();
    let options = HtmlOptions {
        quantity: model.settings.plot.quantity,
        max_error: model.settings.fit.max_error,
        figure: model.settings.figure,
    };
    let provenance = provenance::of_source(s)?;
    Ok(Box::new(move || {
        let settings = provenance.lines().map_err(|e| e.to_string())?;
        let files = runs
            .iter()
            .map(|p| RunFile::read(p).map_err(|e| format!("{}: {e}", p.display())))
            .collect::<Result<Vec<_>, String>>()?;
        let curves: Vec<Vec<&AllanVariance>> = curves
            .iter()
            .map(|r| r.iter().map(|c| c.as_ref()).collect())
            .collect();
        html_report(&report, &curves, &files, &settings, &options)
            .map(String::into_bytes)
            .map_err(|e| e.to_string())
    }))
}
