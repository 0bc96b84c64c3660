//! `auxblade simulate`: the library's [`SimulateRequest`] from the command
//! line, its time history as CSV or JSON, and the probes' plot.

use crate::args::{CoordinatesArg, Format, ProblemArgs};
use crate::error::CliError;
use crate::load::{print_notices, render, response_error};
use crate::output::{distinct, emit, Inputs};
use auxblade::front::response::probes;
use auxblade::front::response::ResponseProblem;
use auxblade::front::{Notice, SimulateRequest};
use auxblade::response;
use std::path::Path;

/// The options of `simulate`, as parsed.
pub struct SimulateArgs<'a> {
    pub t_end: f64,
    pub dt: Option<f64>,
    pub rho_inf: f64,
    pub omega: Option<f64>,
    pub initial: Option<&'a str>,
    pub initial_file: Option<&'a Path>,
    pub probes: &'a [String],
    pub every: usize,
    pub format: Format,
    pub out: Option<&'a Path>,
    pub plot: Option<&'a Path>,
    pub coordinates: Option<CoordinatesArg>,
    pub tol: Option<f64>,
}

/// `auxblade simulate`.
pub fn run(a: &ProblemArgs, s: &SimulateArgs<'_>) -> Result<String, CliError> {
    distinct(s.out, s.plot)?;
    if let Some(path) = s.plot {
        crate::plot::check_path(path)?;
    }
    let mut problem = crate::load::problem(a, true)?;
    if let Some(CoordinatesArg::PerSeries(k)) = s.coordinates {
        problem.coordinates = Some(k);
    }
    let loaded = crate::load::load_problem(&problem)?;
    let mut inputs = Inputs::of(&loaded.inputs);
    let auto = s.coordinates == Some(CoordinatesArg::Auto);
    // Checked before any solve.
    probes(&loaded.study, s.probes).map_err(render)?;
    // A state from a file is in one basis's coordinates: read once the
    // basis is settled.
    let mut request = SimulateRequest {
        t_end: s.t_end,
        dt: s.dt,
        rho_inf: s.rho_inf,
        omega: s.omega,
        start: crate::load::start(s.initial, None, 0, &mut inputs)?,
        every: s.every,
        show_artefacts: a.show_artefacts,
    };
    if auto && s.initial_file.is_some() {
        return Err(render(ResponseProblem::AutoWithState.into()));
    }
    let (study, band) = request.resolve(loaded.study, auto, s.tol).map_err(render)?;
    print_notices(&band);
    if s.initial_file.is_some() {
        request.start = crate::load::start(s.initial, s.initial_file, study.system.n(), &mut inputs)?;
    }
    let probes = probes(&study, s.probes).map_err(render)?;
    let (opts, notices) = request.prepare(&study).map_err(render)?;
    print_notices(&notices);
    let hist = response::simulate(&study, &probes, &opts).map_err(|e| response_error(&study, e))?;
    print_notices(&hist.warnings.iter().map(|w| Notice::Response { set: study.set.name.clone(), warning: w.clone() }).collect::<Vec<_>>());
    let body = match s.format {
        Format::Json => crate::formats::history_json(&study, &probes, &hist, &opts)?,
        // `--format` of a data file is csv or json (args::data_format).
        Format::Csv | Format::Table => crate::formats::history_csv(&study, &probes, &hist),
    };
    if let Some(path) = s.plot {
        crate::plot::history(&study, &probes, &hist, path, &inputs)?;
    }
    emit(s.out, body, &inputs)
}
