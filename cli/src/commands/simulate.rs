//! `auxblade simulate`: the library's [`SimulateRequest`] from the command
//! line, its time history as CSV or JSON, and the probes' plot.

use crate::args::{CoordinatesArg, Format, ProblemArgs};
use crate::error::CliError;
use crate::load::{print_notices, render, response_error};
use crate::output::{distinct, emit, Inputs};
use auxblade::front::problem::rotor_error;
use auxblade::front::response::{probes, rotor_probes, ResponseProblem};
use auxblade::front::{Notice, SimulateRequest};
use auxblade::response;
use auxblade::rotor::Rotor;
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
    problem.solves_rotor = true;
    let loaded = crate::load::load_problem(&problem)?;
    let mut inputs = Inputs::of(&loaded.inputs);
    let auto = s.coordinates == Some(CoordinatesArg::Auto);
    let mut request = SimulateRequest {
        t_end: s.t_end,
        dt: s.dt,
        rho_inf: s.rho_inf,
        omega: s.omega,
        start: crate::load::start(s.initial, None, 0, &mut inputs)?,
        every: s.every,
        show_artefacts: a.show_artefacts,
    };
    if let Some(rotor) = loaded.rotor {
        return run_rotor(rotor, s, request, auto, inputs);
    }
    // Checked before any solve.
    probes(&loaded.study, s.probes).map_err(render)?;
    // A state from a file is in one basis's coordinates: read once the
    // basis is settled.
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
    print_warnings(&study.set.name, &hist);
    let names = response::table::Names::of(&study);
    finish(&study.set.name, &names, &probes, &hist, &opts, s, &inputs)
}

/// `simulate` of a rotor ([`auxblade::rotor::Rotor::simulate`]): its
/// probes are blade k's or a hub coordinate's, its start a rotor mode or
/// state, its coordinates the blade's as given.
fn run_rotor(rotor: Rotor, s: &SimulateArgs<'_>, mut request: SimulateRequest, auto: bool, mut inputs: Inputs) -> Result<String, CliError> {
    let set = rotor.blade.set.clone();
    if auto {
        return Err(crate::load::rotor_auto(&set.name, "a rotor's run takes"));
    }
    let probes = rotor_probes(&rotor, s.probes).map_err(render)?;
    if s.initial_file.is_some() {
        request.start = crate::load::start(s.initial, s.initial_file, rotor.n(), &mut inputs)?;
    }
    let (opts, notices) = request.prepare_rotor(&rotor).map_err(render)?;
    print_notices(&notices);
    let hist = rotor.simulate(&probes, &opts).map_err(|e| render(rotor_error(&set, e)))?;
    print_warnings(&set.name, &hist);
    let names = response::table::Names::of_rotor(&rotor).map_err(|e| render(rotor_error(&set, e)))?;
    finish(&set.name, &names, &probes, &hist, &opts, s, &inputs)
}

fn print_warnings(set: &str, hist: &response::TimeHistory) {
    print_notices(&hist.warnings.iter().map(|w| Notice::Response { set: set.to_string(), warning: w.clone() }).collect::<Vec<_>>());
}

/// The history in its format, its plot, and the output.
fn finish(
    aux: &str,
    names: &response::table::Names,
    probes: &[response::Probe],
    hist: &response::TimeHistory,
    opts: &response::SimulateOptions,
    s: &SimulateArgs<'_>,
    inputs: &Inputs,
) -> Result<String, CliError> {
    let body = match s.format {
        Format::Json => crate::formats::history_json(aux, names, probes, hist, opts)?,
        // `--format` of a data file is csv or json (args::data_format).
        Format::Csv | Format::Table => crate::formats::history_csv(names, probes, hist),
    };
    if let Some(path) = s.plot {
        crate::plot::history(aux, probes, hist, path, inputs)?;
    }
    emit(s.out, body, inputs)
}
