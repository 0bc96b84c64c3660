//! `auxblade respond`: the library's [`RespondRequest`] from `--omega` or
//! `--harmonics`, the amplitudes as CSV or JSON, and the Bode plot.

use crate::args::values::{parse_harmonics, parse_omega};
use crate::args::{CoordinatesArg, Format, ProblemArgs};
use crate::error::CliError;
use crate::load::{print_notices, render};
use crate::output::{distinct, emit, Inputs};
use auxblade::front::response::probes;
use auxblade::front::RespondRequest;
use std::path::Path;

/// What `respond` computes.
pub enum RespondMode<'a> {
    /// `--omega SPEC` (rad/s).
    Omega(&'a str),
    /// `--harmonics A..B` or `--harmonics 1,2,4`.
    Harmonics(&'a str),
}

/// `--coordinates` and `--tol` of `respond`.
pub struct Band {
    pub coordinates: Option<CoordinatesArg>,
    pub tol: Option<f64>,
}

/// `auxblade respond`.
pub fn run(
    a: &ProblemArgs,
    mode: RespondMode<'_>,
    probe_texts: &[String],
    format: Format,
    out: Option<&Path>,
    plot: Option<&Path>,
    band: Band,
) -> Result<String, CliError> {
    distinct(out, plot)?;
    if let Some(path) = plot {
        crate::plot::check_path(path)?;
    }
    let mut problem = crate::load::problem(a, false)?;
    if let Some(CoordinatesArg::PerSeries(k)) = band.coordinates {
        problem.coordinates = Some(k);
    }
    let loaded = crate::load::load_problem(&problem)?;
    let inputs = Inputs::of(&loaded.inputs);
    // Checked before any solve.
    probes(&loaded.study, probe_texts).map_err(render)?;
    let request = match mode {
        RespondMode::Omega(text) => RespondRequest::Omega(parse_omega(text)?),
        RespondMode::Harmonics(text) => RespondRequest::Harmonics(parse_harmonics(text)?),
    };
    let auto = band.coordinates == Some(CoordinatesArg::Auto);
    let (study, band_notices) = request.resolve(loaded.study, probe_texts, auto, band.tol).map_err(render)?;
    print_notices(&band_notices);
    let probes = probes(&study, probe_texts).map_err(render)?;
    let (results, notices) = request.run(&study).map_err(render)?;
    print_notices(&notices);
    let body = match format {
        Format::Json => crate::formats::frf_json(&study, &probes, &results)?,
        // `--format` of a data file is csv or json (args::data_format).
        Format::Csv | Format::Table => crate::formats::frf_csv(&study, &probes, &results),
    };
    if let Some(path) = plot {
        crate::plot::bode(&study, &probes, &results, path, &inputs)?;
    }
    emit(out, body, &inputs)
}
