//! Figures for print and the one-file report, on the bundled sample unit: the SVG parses
//! as XML and holds the axis titles, tick labels and one fitted line per curve; the PNG has
//! the asked size and text outside the plot frame; the HTML report holds every channel,
//! both methods and the runs' SHA-256 as `sha256sum` computes them, and no URL.

use std::sync::OnceLock;

use allan_core::AllanVariance;
use allan_core::report::{Report, ReportOptions, analyze_unit, report_from_curves};
use allan_core::unit::read_unit;
use allan_report::figure::{Figure, FigureOptions, Plotted, channel_panel, curve_rgb, png, svg};
use allan_report::html::{HtmlOptions, RunFile, html_report};
use allan_report::provenance::Provenance;

const UNIT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/sample_data/bins/unit.toml");

/// The sample unit analysed once (bootstrap 10: the table's uncertainties, quickly).
fn sample() -> &'static (Report, Vec<Vec<AllanVariance>>, ReportOptions) {
    static CELL: OnceLock<(Report, Vec<Vec<AllanVariance>>, ReportOptions)> = OnceLock::new();
    CELL.get_or_init(|| {
        let unit = read_unit(std::path::Path::new(UNIT)).unwrap();
        let options = ReportOptions {
            bootstrap: 10,
            ..Default::default()
        };
        let curves = analyze_unit(&unit, &options.analysis).unwrap();
        let report = report_from_curves(&unit, &curves, &options).unwrap();
        (report, curves, options)
    })
}

fn ma1_figure() -> Figure {
    let (report, curves, options) = sample();
    let panel = channel_panel(
        report,
        curves,
        0,
        0,
        Plotted::Variance,
        options.fit.max_error,
    );
    Figure {
        title: "sample unit MA1".into(),
        panels: vec![panel],
        caption: String::new(),
        metadata: Vec::new(),
    }
}

fn hex(rgb: [u8; 3]) -> String {
    format!("#{:02X}{:02X}{:02X}", rgb[0], rgb[1], rgb[2])
}

#[test]
fn svg_figure_has_axes_titles_ticks_and_one_line_per_curve() {
    let text = svg(&ma1_figure(), &FigureOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&text).expect("the SVG is XML");
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_owned())
        .collect();
    let has = |t: &str| texts.iter().any(|x| x == t);
    // Axis titles with units (MA1 is in m/s^2), of the curves and the residuals.
    for t in ["τ (s)", "σ² ((m/s^2)²)", "ln σ² − ln p²", "MA1: MPO fit"] {
        assert!(has(t), "no text {t:?} in {texts:?}");
    }
    // Decade ticks over the tau range of the runs (dt 4 ms to 1/9 of 90 min).
    for t in [
        "0.01", "0.1", "1", "10", "100", "1000", "1e-8", "1e-10", "1e-12", "1e-14",
    ] {
        assert!(has(t), "no tick {t:?} in {texts:?}");
    }
    // The legend names the runs and the tangents' read-off.
    assert!(has("run1") && has("run2"), "{texts:?}");
    assert!(texts.iter().any(|t| t.starts_with("Q ≤ ")), "{texts:?}");
    // The read-off the CLI's JSON has, beside the fit.
    assert!(texts.iter().any(|t| t.starts_with("σ min ")), "{texts:?}");
    // One fitted polynomial per curve (an opaque polyline in its colour); its points as
    // circles of that colour, as many as the curve has points shown filled.
    for run in 0..2 {
        let colour = hex(curve_rgb(0, 0, run));
        let lines = doc
            .descendants()
            .filter(|n| n.has_tag_name("polyline"))
            .filter(|n| {
                n.attribute("stroke") == Some(&colour) && n.attribute("opacity") == Some("1")
            })
            .count();
        assert_eq!(lines, 1, "fitted lines of run {run} ({colour})");
        let dots = doc
            .descendants()
            .filter(|n| n.has_tag_name("circle") && n.attribute("fill") == Some(&colour))
            .count();
        let used = sample().0.fits[run][0][0]
            .fit
            .used
            .iter()
            .filter(|u| **u)
            .count();
        // Filled points, and the same fit's residuals (one per used point).
        assert_eq!(dots, 2 * used, "run {run}");
    }
}

#[test]
fn png_figure_has_the_asked_size_and_text_outside_the_frame() {
    let o = FigureOptions {
        width_mm: 120.0,
        height_mm: 80.0,
        dpi: 150.0,
        residuals: true,
    };
    let bytes = png(&ma1_figure(), &o).unwrap();
    let img = image::load_from_memory(&bytes).unwrap().to_rgb8();
    // 120 mm and 80 mm at 150 per inch.
    assert_eq!(img.dimensions(), (709, 472));
    let dark = |x0: u32, x1: u32, y0: u32, y1: u32| {
        (x0..x1)
            .flat_map(|x| (y0..y1).map(move |y| (x, y)))
            .filter(|&(x, y)| {
                img.get_pixel(x, y)
                    .0
                    .iter()
                    .map(|&v| u32::from(v))
                    .sum::<u32>()
                    < 450
            })
            .count()
    };
    // The rotated y-axis title left of the tick labels (the frame starts further right).
    assert!(
        dark(0, 14, 100, 300) > 40,
        "y title: {}",
        dark(0, 14, 100, 300)
    );
    // The tau title at the bottom, under the tick labels.
    assert!(
        dark(100, 400, 452, 472) > 30,
        "tau title: {}",
        dark(100, 400, 452, 472)
    );
    // The title line at the top.
    assert!(
        dark(100, 600, 0, 20) > 100,
        "title: {}",
        dark(100, 600, 0, 20)
    );
    // And the curves in their colour.
    let [r, g, b] = curve_rgb(0, 0, 0);
    let blue = img.pixels().filter(|p| p.0 == [r, g, b]).count();
    assert!(blue > 200, "{blue} pixels of run 1's colour");
}

#[test]
fn html_report_holds_every_channel_both_methods_and_the_hashes() {
    let (report, curves, options) = sample();
    let files: Vec<RunFile> = report
        .unit
        .runs
        .iter()
        .map(|p| RunFile::read(p).unwrap())
        .collect();
    // SHA-256 and size against coreutils.
    for f in &files {
        let out = std::process::Command::new("sha256sum")
            .arg(&f.path)
            .output()
            .expect("sha256sum (coreutils)");
        let theirs = String::from_utf8(out.stdout).unwrap();
        assert_eq!(theirs.split_whitespace().next(), Some(f.sha256.as_str()));
        assert_eq!(f.bytes, std::fs::metadata(&f.path).unwrap().len());
    }
    let html = html_report(
        report,
        curves,
        &files,
        &Provenance::of_report(
            report,
            curves,
            options.analysis.clone(),
            options.fit,
            options.bootstrap,
            None,
        )
        .settings_lines(),
        &HtmlOptions {
            quantity: Plotted::Variance,
            max_error: options.fit.max_error,
            figure: FigureOptions::default(),
        },
    )
    .unwrap();
    assert!(!html.contains("http"), "the report references the network");
    assert!(!html.contains("<script"));
    for f in &files {
        assert!(html.contains(&f.sha256));
    }
    // Every channel with both methods in the tables, and a figure of each.
    for c in &report.unit.channels {
        for m in ["MPO", "LS"] {
            assert!(
                html.contains(&format!("<th>{} {m}</th>", c.name)),
                "{} {m}",
                c.name
            );
        }
        assert!(html.contains(&format!(
            "<figcaption>{} {}: MPO fit",
            report.unit.name, c.name
        )));
    }
    assert!(html.contains("<h2>MPO against LS</h2>"));
    assert!(html.contains("estimator oavar"), "the settings");
    // Samples per channel and the interval of a run (90 min at 250 Hz).
    assert!(html.contains("<td class=num>1350000</td><td class=num>0.004</td>"));
    // Each inline figure is well-formed XML.
    let svgs: Vec<&str> = html
        .match_indices("<svg")
        .map(|(i, _)| &html[i..i + html[i..].find("</svg>").unwrap() + 6])
        .collect();
    assert_eq!(svgs.len(), report.unit.channels.len());
    for s in svgs {
        roxmltree::Document::parse(s).expect("inline SVG is XML");
    }
}
