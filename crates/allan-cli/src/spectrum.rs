//! `allan-studio spectrum`: the Welch PSD of each channel's rate (one-sided, Hann, half
//! overlap) with the white level read where the PSD is flat inside the band where the
//! fitted N leads the other terms tenfold ([`allan_core::spectrum::read_white`]). The same
//! options as `analyze` (the fit gives the band); JSON or CSV.

use allan_core::Term;
use allan_core::spectrum::{Psd, read_white, segment_for, welch};
use clap::Args;
use serde::Serialize;

use crate::analyze::{AnalyzeArgs, Format};
use crate::files::Settings;
use crate::result::ChannelResult;

#[derive(Debug, Args)]
pub struct SpectrumArgs {
    #[command(flatten)]
    pub analyze: AnalyzeArgs,
}

#[derive(Serialize)]
struct JsonChannel<'a> {
    file: &'a str,
    name: &'a str,
    dt: f64,
    rate_unit: String,
    /// One-sided PSD of the rate, (rate unit)^2 / Hz.
    psd_unit: String,
    segment_len: usize,
    segments: usize,
    freq: &'a [f64],
    psd: &'a [f64],
    /// The white level, `N = sqrt(S / 2)` in the units of the fit's coefficient N, over
    /// the flat stretch `f_low .. f_high` (Hz); null where the fit has no band where N leads.
    white_level: Option<JsonWhite>,
    /// The fit's own N, for comparison.
    fit_n: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    preprocess: Option<crate::preprocess_args::JsonPreprocess>,
}

#[derive(Serialize)]
struct JsonWhite {
    #[serde(rename = "N")]
    n: f64,
    /// The unit of N: the rate unit per sqrt(Hz) (= rate unit x sqrt(s), the fit's N).
    #[serde(rename = "N_unit")]
    n_unit: String,
    f_low: f64,
    f_high: f64,
    rel_error: f64,
}

pub fn run(a: &SpectrumArgs) -> anyhow::Result<()> {
    let args = &a.analyze;
    let text = document(args, &crate::notes::to_stderr)?;
    crate::args::emit(text.as_bytes(), args.output.as_deref(), &args.files)
}

/// Why the spectra of files could not be made.
#[derive(Debug, thiserror::Error)]
pub enum SpectrumDocError {
    /// A format other than JSON or CSV.
    #[error("spectrum writes --format json or csv")]
    Format,
    /// The files could not be analysed.
    #[error(transparent)]
    Analyze(#[from] crate::analyze::AnalyzeError),
    /// A channel's rate gives no spectrum.
    #[error("{file}: column '{column}': {source}")]
    Spectrum {
        file: String,
        column: String,
        source: allan_core::spectrum::SpectrumError,
    },
    /// The JSON could not be written.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
}

/// The spectra of the files of `args`, in their `--format` (json unless csv is asked);
/// notes to `report`.
pub fn document(
    args: &AnalyzeArgs,
    report: crate::notes::NoteSink<'_>,
) -> Result<String, SpectrumDocError> {
    let format = args.format.unwrap_or(Format::Json);
    if !matches!(format, Format::Json | Format::Csv) {
        return Err(SpectrumDocError::Format);
    }
    let settings = Settings::of(args).map_err(crate::analyze::AnalyzeError::from)?;
    let (results, spectra) = spectra(&args.files, &settings, report)?;
    Ok(match format {
        Format::Csv => csv(&results, &spectra),
        _ => crate::analyze_json::channels_json(json_channels(&results, &spectra))?,
    })
}

/// The list `channels` of the JSON document as a value (Python's `spectrum`: the numbers
/// without text between).
pub fn channels_value(
    paths: &[std::path::PathBuf],
    settings: &Settings,
    report: crate::notes::NoteSink<'_>,
) -> Result<serde_json::Value, SpectrumDocError> {
    let (results, spectra) = spectra(paths, settings, report)?;
    Ok(serde_json::to_value(json_channels(&results, &spectra))?)
}

/// Each channel of the files of `paths` analysed, with the Welch PSD of its rate.
fn spectra(
    paths: &[std::path::PathBuf],
    settings: &Settings,
    report: crate::notes::NoteSink<'_>,
) -> Result<(Vec<ChannelResult>, Vec<Psd>), SpectrumDocError> {
    let results = crate::files::analyze_paths(paths, settings, true, report)
        .map_err(crate::analyze::AnalyzeError::from)?;
    let spectra: Vec<Psd> = results
        .iter()
        .map(|r| {
            let rate = r.rate.as_deref().unwrap_or_default();
            welch(rate, r.curve.dt_s, segment_for(rate.len())).map_err(|source| {
                SpectrumDocError::Spectrum {
                    file: r.file.clone(),
                    column: r.name.clone(),
                    source,
                }
            })
        })
        .collect::<Result<_, _>>()?;
    Ok((results, spectra))
}

fn json_channels<'a>(results: &'a [ChannelResult], spectra: &'a [Psd]) -> Vec<JsonChannel<'a>> {
    results
        .iter()
        .zip(spectra)
        .map(|(r, p)| {
            let rate = crate::result::rate_label(r.unit.as_ref());
            let white = read_white(p, &r.fit.coefficients, r.curve.dt_s).map(|w| JsonWhite {
                n: w.n(),
                n_unit: format!("{rate}/sqrt(Hz)"),
                f_low: w.lo_hz,
                f_high: w.hi_hz,
                rel_error: w.rel_error / 2.0,
            });
            JsonChannel {
                file: &r.file,
                name: &r.name,
                dt: r.curve.dt_s,
                psd_unit: format!("({rate})^2/Hz"),
                rate_unit: rate,
                segment_len: p.segment_len,
                segments: p.segments,
                freq: &p.freq_hz,
                psd: &p.psd,
                white_level: white,
                fit_n: r.fit.coefficients.get(Term::N),
                preprocess: r.preprocess.as_ref().map(Into::into),
            }
        })
        .collect()
}

fn csv(results: &[ChannelResult], spectra: &[Psd]) -> String {
    let mut s = crate::result::comment_lines(results, "# ");
    s.push_str("file,name,freq_hz,psd,sqrt_half_psd\n");
    for (r, p) in results.iter().zip(spectra) {
        if let Some(w) = read_white(p, &r.fit.coefficients, r.curve.dt_s) {
            s.push_str(&format!(
                "# {} {}: white level N = {:.6e} {}/sqrt(Hz) over {:.6e} .. {:.6e} Hz\n",
                r.file,
                r.name,
                w.n(),
                crate::result::rate_label(r.unit.as_ref()),
                w.lo_hz,
                w.hi_hz
            ));
        }
        for (f, v) in p.freq_hz.iter().zip(&p.psd) {
            s.push_str(&format!(
                "{},{},{f:.6e},{v:.6e},{:.6e}\n",
                r.file,
                r.name,
                (v / 2.0).sqrt()
            ));
        }
    }
    s
}
