//! `auxblade elastodyn`: ElastoDyn's blade mode shapes, as the library's
//! [`ElastoDynRequest`] fits them, in a table with the file's lines, or
//! JSON; with `--check` a file's shapes against the computed modes, with
//! `--patch` a file's coefficient lines rewritten.

use crate::args::{CoordinatesArg, Format, ProblemArgs};
use crate::error::CliError;
use crate::load::render;
use crate::output::Inputs;
use auxblade::elastodyn::deck;
use auxblade::front::elastodyn::shape_names;
use auxblade::front::ElastoDynRequest;
use auxblade::Error;
use std::path::Path;

fn read_text(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|e| render(Error::Read { path: path.to_path_buf(), message: e.to_string() }))
}

/// `auxblade elastodyn`: the three blade shapes of the problem.
pub fn run(
    a: &ProblemArgs,
    format: Format,
    (coordinates, tol): (Option<CoordinatesArg>, Option<f64>),
    check: Option<&Path>,
    patch: Option<&Path>,
) -> Result<String, CliError> {
    let mut problem = crate::load::problem(a, false)?;
    if let Some(CoordinatesArg::PerSeries(k)) = coordinates {
        problem.coordinates = Some(k);
    }
    // Both files are read, and checked, before anything is solved or
    // written (the beam is read first: a tower's file has other names).
    let loaded = crate::load::load_problem(&problem)?;
    let names = shape_names(loaded.study.blade.kind);
    let checked = match check {
        Some(p) => Some(deck::read(&read_text(p)?, &names).map_err(|error| render(Error::Deck { path: p.to_path_buf(), error }))?),
        None => None,
    };
    let patch_text = match patch {
        Some(p) => {
            let t = read_text(p)?;
            deck::read(&t, &names).map_err(|error| render(Error::Deck { path: p.to_path_buf(), error }))?;
            Some(t)
        }
        None => None,
    };
    let request = ElastoDynRequest { auto: coordinates == Some(CoordinatesArg::Auto), tol };
    let report = request.run(loaded.study).map_err(render)?;
    crate::load::print_notices(&report.notices);
    let checks = checked.as_deref().map(|d| report.check(d));
    if let (Some(path), Some(text)) = (patch, patch_text) {
        let patched = report.patched(&text).map_err(|error| render(Error::Deck { path: path.to_path_buf(), error }))?;
        // The file named to be patched may be one this run read (its
        // coefficient lines are not read by the blade reader); the other
        // inputs are never written.
        let real = std::fs::canonicalize(path).ok();
        let others: Vec<_> = loaded.inputs.iter().filter(|p| std::fs::canonicalize(p).ok() != real).collect();
        crate::output::write_output(Some(path), patched.as_bytes(), &Inputs::of(&others))?;
        eprintln!("note: patched {}: the {} coefficient lines of {}", path.display(), 5 * report.shapes.len(), names.join(", "));
    }
    let blade = a.blade.as_ref().map_or_else(|| "built-in paper blade".to_string(), |b| b.display().to_string());
    crate::formats::elastodyn(&report, &blade, format, checks.as_deref().zip(check))
}
