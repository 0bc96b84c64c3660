//! `auxblade simulate`: the library's [`SimulateRequest`] from the command
//! line, its time history as CSV or JSON, and the probes' plot.

use crate::args::{Format, ProblemArgs};
use crate::error::CliError;
use crate::load::{print_notices, render, response_error};
use crate::output::{distinct, emit, Inputs};
use auxblade::front::response::probes;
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
}

/// `auxblade simulate`.
pub fn run(a: &ProblemArgs, s: &SimulateArgs<'_>) -> Result<String, CliError> {
    distinct(s.out, s.plot)?;
    if let Some(path) = s.plot {
        crate::plot::check_path(path)?;
    }
    let loaded = crate::load::load(a, true)?;
    let mut inputs = Inputs::of(&loaded.inputs);
    let study = loaded.study;
    let probes = probes(&study, s.probes).map_err(render)?;
    let start = crate::load::start(s.initial, s.initial_file, study.system.n(), &mut inputs)?;
    let request = SimulateRequest {
        t_end: s.t_end,
        dt: s.dt,
        rho_inf: s.rho_inf,
        omega: s.omega,
        start,
        every: s.every,
        show_artefacts: a.show_artefacts,
    };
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
