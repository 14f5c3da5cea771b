//! `allan-studio report UNIT.toml`: the paper's tables for a unit — each characteristic per
//! channel, averaged over runs, MPO beside LS, against the datasheet limit (made by
//! `allan_report::unit_report`).

use std::path::PathBuf;

use allan_core::report::ReportOptions;
use allan_core::unit::read_unit;
use allan_core::{AnalysisOptions, FitOptions, TauGrid, TermSet};
use allan_report::figure::FigureOptions;
use allan_report::unit_report::{Layout, ReportFormat, UnitReportOptions, unit_report};
use clap::Args;

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// The unit description (TOML).
    unit: PathBuf,
    /// Noise terms to fit, letters of QNBKR.
    #[arg(long, default_value = "QNBKR", value_parser = crate::args::parse_from_str::<TermSet>)]
    terms: TermSet,
    /// Relative-error bound of the points the fits use: eq. (1) for the Allan family, 1/sqrt(2 EDF) for the total and Theo estimators.
    #[arg(long, default_value_t = 0.1)]
    max_error: f64,
    /// Fit the band-limited points too (the short-tau points a sensor's filter pulls below
    /// the fit; left out by default).
    #[arg(long)]
    include_band_limited: bool,
    /// Tau grid of the analysis.
    #[arg(long, default_value = "octave", value_parser = crate::args::parse_from_str::<TauGrid>)]
    taus: TauGrid,
    #[arg(long, value_enum, default_value_t = Layout::Paper)]
    layout: Layout,
    #[arg(long, value_enum, default_value_t = ReportFormat::Md)]
    format: ReportFormat,
    /// Bootstrap refits per fit for the coefficient uncertainty (0: none).
    #[arg(long, default_value_t = 40)]
    bootstrap: usize,
    /// CSV with decimal commas (fields are then separated by semicolons).
    #[arg(long)]
    decimal_comma: bool,
    /// Channels of the SVG/PNG figure (by name; repeatable; default: every channel).
    #[arg(long)]
    channel: Vec<String>,
    /// Figure width (mm).
    #[arg(long, default_value_t = FigureOptions::default().width_mm)]
    width_mm: f64,
    /// Figure height (mm).
    #[arg(long, default_value_t = FigureOptions::default().height_mm)]
    height_mm: f64,
    /// PNG resolution (pixels per inch).
    #[arg(long, default_value_t = FigureOptions::default().dpi)]
    dpi: f64,
    /// Leave out the residual panels.
    #[arg(long)]
    no_residuals: bool,
    /// Write there (atomically) instead of stdout.
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// Preprocessing over the unit file's `[preprocess]` (each flag given replaces the
    /// unit's and each run's own).
    #[command(flatten)]
    preprocess: crate::preprocess_args::PreprocessArgs,
}

pub fn run(a: &ReportArgs) -> anyhow::Result<()> {
    let mut unit = read_unit(&a.unit)?;
    a.preprocess.apply_to(&mut unit);
    let options = UnitReportOptions {
        report: ReportOptions {
            analysis: AnalysisOptions {
                grid: a.taus.clone(),
                ..Default::default()
            },
            fit: FitOptions {
                terms: a.terms,
                max_error: a.max_error,
                skip_band_limited: !a.include_band_limited,
                ..Default::default()
            },
            bootstrap: a.bootstrap,
            ..Default::default()
        },
        layout: a.layout,
        format: a.format,
        decimal_comma: a.decimal_comma,
        channels: a.channel.clone(),
        figure: FigureOptions {
            width_mm: a.width_mm,
            height_mm: a.height_mm,
            dpi: a.dpi,
            residuals: !a.no_residuals,
        },
    };
    let bytes = unit_report(&unit, &options)?;
    let mut inputs = unit.runs.clone();
    inputs.push(a.unit.clone());
    crate::args::emit(&bytes, a.output.as_deref(), &inputs)
}
