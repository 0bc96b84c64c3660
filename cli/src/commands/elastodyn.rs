//! `auxblade elastodyn`: ElastoDyn's blade mode shapes, as the library's
//! [`ElastoDynRequest`] fits them, in a table with the file's lines, or JSON.

use crate::args::{CoordinatesArg, Format, ProblemArgs};
use crate::error::CliError;
use crate::load::render;
use auxblade::front::ElastoDynRequest;

/// `auxblade elastodyn`: the three blade shapes of the problem.
pub fn run(a: &ProblemArgs, format: Format, coordinates: Option<CoordinatesArg>, tol: Option<f64>) -> Result<String, CliError> {
    let mut problem = crate::load::problem(a, false)?;
    if let Some(CoordinatesArg::PerSeries(k)) = coordinates {
        problem.coordinates = Some(k);
    }
    let loaded = crate::load::load_problem(&problem)?;
    let request = ElastoDynRequest { auto: coordinates == Some(CoordinatesArg::Auto), tol };
    let report = request.run(loaded.study).map_err(render)?;
    crate::load::print_notices(&report.notices);
    let blade = a.blade.as_ref().map_or_else(|| "built-in paper blade".to_string(), |b| b.display().to_string());
    crate::formats::elastodyn(&report, &blade, format)
}
