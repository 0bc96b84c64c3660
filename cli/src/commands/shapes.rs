//! `auxblade shapes`: a mode's v, w, φ and resultants along the span, as
//! CSV or JSON, and its plot.

use crate::args::{CoordinatesArg, Format, ProblemArgs};
use crate::error::CliError;
use crate::load::render;
use crate::output::Inputs;
use auxblade::error::RequestProblem;
use auxblade::front::problem::rotor_error;
use auxblade::front::ModesRequest;
use auxblade::modal;
use std::path::Path;

/// `auxblade shapes`: mode `k` along the span, in the blade file's basis,
/// `N` per series, or with `auto` the basis that resolves modes 1 to `k`
/// (the library's [`ModesRequest`]).
pub fn run(
    a: &ProblemArgs,
    k: usize,
    points: usize,
    format: Format,
    (form, normalize): (modal::shapes::ShapeForm, modal::shapes::Normalize),
    plot: Option<&Path>,
    (coordinates, tol): (Option<CoordinatesArg>, Option<f64>),
) -> Result<String, CliError> {
    if let Some(path) = plot {
        crate::plot::check_path(path)?;
    }
    let mut problem = crate::load::problem(a, false)?;
    if let Some(CoordinatesArg::PerSeries(n)) = coordinates {
        problem.coordinates = Some(n);
    }
    problem.solves_rotor = true;
    let loaded = crate::load::load_problem(&problem)?;
    let inputs = Inputs::of(&loaded.inputs);
    let blade = a.blade.as_ref().map_or_else(|| "built-in paper blade".to_string(), |b| b.display().to_string());
    if let Some(rotor) = loaded.rotor {
        let set = rotor.blade.set.clone();
        if coordinates == Some(CoordinatesArg::Auto) {
            return Err(crate::load::rotor_auto(&set.name, "a rotor's shapes take"));
        }
        let located = |e| render(rotor_error(&set, e));
        let sol = rotor.solve().map_err(located)?;
        let listed = crate::load::listed_modes(a, &sol.modes);
        let Some(mode) = k.checked_sub(1).and_then(|i| listed.get(i)) else {
            return Err(render(RequestProblem::NoSuchMode { given: k, listed: listed.len() }.into()));
        };
        let shapes = rotor.shapes(mode, points, normalize).map_err(located)?;
        if let Some(path) = plot {
            inputs.check(path)?;
            crate::plot::rotor_shape_plot(path, &shapes, k, mode, form, &inputs).map_err(|e| crate::plot::plot_error(path, e))?;
        }
        let view = crate::formats::RotorShapeView { shapes: &shapes, k, mode, blade: &blade, form, normalize };
        return crate::formats::rotor_shape(&rotor.blade, &view, format);
    }
    let (p, listed) = if coordinates == Some(CoordinatesArg::Auto) {
        let request = ModesRequest { count: Some(k), auto: true, tol, show_artefacts: a.show_artefacts };
        let report = request.run(loaded.study).map_err(render)?;
        crate::load::print_notices(&report.notices);
        (report.study, report.modes)
    } else {
        let sol = crate::load::solve(&loaded.study)?;
        let listed = crate::load::listed_modes(a, &sol.modes);
        (loaded.study, listed)
    };
    let Some(mode) = k.checked_sub(1).and_then(|i| listed.get(i)) else {
        return Err(render(RequestProblem::NoSuchMode { given: k, listed: listed.len() }.into()));
    };
    let (shape, c) = modal::shapes::normalize(&p.model, mode, modal::shapes::shape(&p.model, mode, points), normalize);
    let modal_mass = modal::shapes::modal_mass(&p.model, &mode.q) * c.norm_sqr();
    let scaled: Vec<_> = mode.q.iter().map(|z| z * c).collect();
    let participation = modal::shapes::participation(&p.model, &scaled);
    if let Some(path) = plot {
        inputs.check(path)?;
        crate::plot::shape_plot(path, &shape, k, mode, form, &inputs).map_err(|e| crate::plot::plot_error(path, e))?;
    }
    crate::formats::shape(
        &p,
        &crate::formats::ShapeView { shape: &shape, k, mode, blade: &blade, form, normalize, modal_mass, participation },
        format,
    )
}
