//! `auxblade modes`: the modes of a problem, as the library's
//! [`ModesRequest`] reports them, in a table, JSON or CSV.

use crate::args::{CoordinatesArg, Format, ProblemArgs};
use crate::error::CliError;
use crate::load::render;
use auxblade::front::ModesRequest;

/// `auxblade modes`: the listed modes with their error estimates.
pub fn run(
    a: &ProblemArgs,
    count: Option<usize>,
    format: Format,
    coordinates: Option<CoordinatesArg>,
    tol: Option<f64>,
) -> Result<String, CliError> {
    let request = ModesRequest { count, auto: coordinates == Some(CoordinatesArg::Auto), tol, show_artefacts: a.show_artefacts };
    request.validate().map_err(render)?;
    let mut problem = crate::load::problem(a, false)?;
    if let Some(CoordinatesArg::PerSeries(k)) = coordinates {
        problem.coordinates = Some(k);
    }
    problem.solves_rotor = true;
    let loaded = crate::load::load_problem(&problem)?;
    let report = match loaded.rotor {
        Some(rotor) => request.run_rotor(rotor),
        None => request.run(loaded.study),
    }
    .map_err(render)?;
    crate::load::print_notices(&report.notices);
    let blade = a.blade.as_ref().map_or_else(|| "built-in paper blade".to_string(), |b| b.display().to_string());
    let view = crate::formats::ModesView {
        modes: &report.modes,
        method: report.method,
        kinds: a.show_artefacts,
        blade: &blade,
        estimates: &report.estimates,
        refined: report.refined,
        finer: report.finer,
        estimate_failed: report.estimate_failed.as_deref(),
        rotor: report.rotor.as_ref(),
        patterns: &report.patterns,
    };
    crate::formats::modes(&report.study, &view, format)
}
