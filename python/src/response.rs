//! Responses: `Model.simulate` as a [`SimulateRequest`] run by
//! [`response::simulate`], `Model.respond` as a [`RespondRequest`], their
//! histories and amplitudes as arrays.

use crate::arrays::matrix;
use crate::error::{plain_error, py_error, shown, study_error};
use crate::model::Model;
use auxblade::front::response::{ResponseProblem, DEFAULT_AMPLITUDE};
use auxblade::front::{Notice, RespondRequest, SimulateRequest, Start};
use auxblade::response::{self, Probe};
use auxblade::Study;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Every probe of `texts`, compiled for `study` (the library's check).
fn probes(py: Python<'_>, study: &Study, texts: &[String]) -> PyResult<Vec<Probe>> {
    auxblade::front::response::probes(study, texts).map_err(|e| py_error(py, e))
}

/// `{name: unit}` of a response table's columns ([`response::table`]):
/// the probes and `t` by name, the arrays `q` and `lambda` by theirs.
fn units<'py>(py: Python<'py>, columns: &[response::table::Column]) -> PyResult<Bound<'py, PyDict>> {
    use response::table::Source;
    let d = PyDict::new(py);
    for c in columns {
        match c.source {
            Source::Time | Source::Probe(_) => d.set_item(&c.name, &c.unit)?,
            Source::Coordinate(_) => d.set_item("q", &c.unit)?,
            Source::Multiplier(_) => d.set_item("lambda", &c.unit)?,
        }
    }
    Ok(d)
}

/// Where `Model.simulate` starts: in listed mode `mode`, at `q0`/`v0`
/// (zero where not given), or at rest.
pub(crate) struct StartArgs {
    pub(crate) mode: Option<usize>,
    pub(crate) amplitude: Option<f64>,
    pub(crate) q0: Option<Vec<f64>>,
    pub(crate) v0: Option<Vec<f64>>,
}

/// `Model.simulate`: `request` with the start of `start`, the probes of
/// `texts` and the model's values bound over `params`.
pub(crate) fn simulate<'py>(
    model: &Model,
    py: Python<'py>,
    mut request: SimulateRequest,
    start: StartArgs,
    texts: &[String],
    band: Band,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    if let Some(rotor) = model.rotor_with(py, params)? {
        band.fixed_on_rotor(py, &rotor.blade.set.name, "a rotor runs with")?;
        return simulate_rotor(py, band.rotor_basis(py, rotor)?, request, start, texts);
    }
    let study = band.basis(py, (*model.with_nonlinear(py, params)?).clone())?;
    probes(py, &study, texts)?;
    // A state is in one basis's coordinates: automatic coordinates refuse it.
    if band.auto && (start.q0.is_some() || start.v0.is_some()) {
        return Err(py_error(py, ResponseProblem::AutoWithState.into()));
    }
    if let StartArgs { mode: Some(k), amplitude, .. } = start {
        request.start = Start::Mode { k, amplitude: amplitude.unwrap_or(DEFAULT_AMPLITUDE) };
    }
    let (study, mut notices) = py.detach(|| request.resolve(study, band.auto, band.tol)).map_err(|e| py_error(py, e))?;
    let probes = probes(py, &study, texts)?;
    let n = study.model.n();
    request.start = start_of(py, &study.set.name, start, n)?;
    let (opts, more) = py.detach(|| request.prepare(&study)).map_err(|e| py_error(py, e))?;
    notices.extend(more);
    let hist = py
        .detach(|| response::simulate(&study, &probes, &opts))
        .map_err(|error| py_error(py, ResponseProblem::Solve { set: study.set.name.clone(), error }.into()))?;
    notices.extend(hist.warnings.iter().map(|w| Notice::Response { set: study.set.name.clone(), warning: w.clone() }));
    history(py, &hist, &probes, response::table::Names::of(&study), n, &notices)
}

/// A time history as `Model.simulate` returns it: t, one array per probe,
/// `units`, q, v, λ (over `names`' columns, q of `n`), the energy, the
/// step, the largest residual, the columns' names and the notices.
fn history<'py>(
    py: Python<'py>,
    hist: &response::TimeHistory,
    probes: &[Probe],
    names: response::table::Names,
    n: usize,
    notices: &[Notice],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", PyArray1::from_slice(py, &hist.t))?;
    for (p, v) in probes.iter().zip(&hist.probes) {
        d.set_item(&p.name, PyArray1::from_slice(py, v))?;
    }
    d.set_item("units", units(py, &response::table::history(&names, probes))?)?;
    d.set_item("q", matrix(py, &hist.q, n)?)?;
    d.set_item("v", matrix(py, &hist.v, n)?)?;
    d.set_item("lambda", matrix(py, &hist.lambda, names.multipliers.len())?)?;
    d.set_item("energy", PyArray1::from_slice(py, &hist.energy))?;
    d.set_item("dt", hist.dt)?;
    d.set_item("max_residual", hist.max_residual)?;
    d.set_item("coordinates", names.coordinates)?;
    d.set_item("multipliers", names.multipliers)?;
    d.set_item("warnings", shown(notices))?;
    Ok(d)
}

/// The start `start` asks for, over `n` coordinates.
fn start_of(py: Python<'_>, set: &str, start: StartArgs, n: usize) -> PyResult<Start> {
    Ok(match start {
        StartArgs { mode: Some(_), q0: Some(_), .. } | StartArgs { mode: Some(_), v0: Some(_), .. } => {
            return Err(plain_error(py, set, "give mode= or q0=/v0=, not both"))
        }
        StartArgs { mode: Some(k), amplitude, .. } => Start::Mode { k, amplitude: amplitude.unwrap_or(DEFAULT_AMPLITUDE) },
        StartArgs { q0: None, v0: None, .. } => Start::Rest,
        StartArgs { q0, v0, .. } => Start::State { q: q0.unwrap_or_else(|| vec![0.0; n]), v: v0.unwrap_or_else(|| vec![0.0; n]) },
    })
}

/// `Model.simulate` of a rotor ([`auxblade::rotor::Rotor::simulate`], as
/// `auxblade simulate` runs one): probes of blade k (`w[2]@x=L`) or of a
/// hub coordinate (`x_h`), q over the rotor's coordinates.
fn simulate_rotor<'py>(
    py: Python<'py>,
    rotor: auxblade::rotor::Rotor,
    mut request: SimulateRequest,
    start: StartArgs,
    texts: &[String],
) -> PyResult<Bound<'py, PyDict>> {
    let set = rotor.blade.set.clone();
    let probes = auxblade::front::response::rotor_probes(&rotor, texts).map_err(|e| py_error(py, e))?;
    let n = rotor.n();
    request.start = start_of(py, &set.name, start, n)?;
    let (opts, mut notices) = py.detach(|| request.prepare_rotor(&rotor)).map_err(|e| py_error(py, e))?;
    let rotor_err = |e| py_error(py, auxblade::front::problem::rotor_error(&set, e));
    let hist = py.detach(|| rotor.simulate(&probes, &opts)).map_err(rotor_err)?;
    notices.extend(hist.warnings.iter().map(|w| Notice::Response { set: set.name.clone(), warning: w.clone() }));
    let names = response::table::Names::of_rotor(&rotor).map_err(rotor_err)?;
    history(py, &hist, &probes, names, n, &notices)
}

/// `coordinates=` and `tol=` of `respond`: a count per series, `"auto"`,
/// or None (the model's, with a warning when the band is not resolved).
pub(crate) struct Band {
    per_series: Option<usize>,
    pub(crate) auto: bool,
    pub(crate) tol: Option<f64>,
}

impl Band {
    pub(crate) fn of(py: Python<'_>, set: &str, coordinates: Option<&Bound<'_, PyAny>>, tol: Option<f64>) -> PyResult<Band> {
        let max = auxblade::model::blade::Coordinates::MAX_PER_SERIES;
        let bad = || plain_error(py, set, format!("coordinates: give a count per series from 1 to {max}, or 'auto'"));
        let (per_series, auto) = match coordinates {
            None => (None, false),
            Some(c) if c.extract::<String>().is_ok_and(|s| s == "auto") => (None, true),
            // `True` would extract as 1.
            Some(c) if c.is_instance_of::<pyo3::types::PyBool>() => return Err(bad()),
            Some(c) => match c.extract::<usize>() {
                Ok(n) if (1..=max).contains(&n) => (Some(n), false),
                _ => return Err(bad()),
            },
        };
        if tol.is_some_and(|t| !(t.is_finite() && t > 0.0)) {
            return Err(plain_error(py, set, "tol: give a positive number, e.g. 1e-4"));
        }
        Ok(Band { per_series, auto, tol })
    }

    /// `study` in the basis of [`Self::per_series`], when given.
    pub(crate) fn basis(&self, py: Python<'_>, study: Study) -> PyResult<Study> {
        let Some(k) = self.per_series else { return Ok(study) };
        let c = auxblade::model::blade::Coordinates { lag: k, flap: k, torsion: k, ..study.blade.coordinates };
        study.with_coordinates(c).map_err(|e| study_error(py, &study.set, e))
    }

    /// Refuse `coordinates='auto'` where a rotor's request takes its
    /// blade's count (`what`: "a rotor runs with", "a rotor's shapes take").
    pub(crate) fn fixed_on_rotor(&self, py: Python<'_>, set: &str, what: &str) -> PyResult<()> {
        if self.auto {
            return Err(plain_error(
                py,
                set,
                format!("coordinates='auto' refines a blade's series; {what} its blade's count (give coordinates=N)"),
            ));
        }
        Ok(())
    }

    /// [`Self::basis`] of a rotor's blades.
    pub(crate) fn rotor_basis(&self, py: Python<'_>, rotor: auxblade::rotor::Rotor) -> PyResult<auxblade::rotor::Rotor> {
        let Some(k) = self.per_series else { return Ok(rotor) };
        let c = auxblade::model::blade::Coordinates { lag: k, flap: k, torsion: k, ..rotor.blade.blade.coordinates };
        rotor.with_coordinates(c).map_err(|e| py_error(py, auxblade::front::problem::rotor_error(&rotor.blade.set, e)))
    }
}

/// `Model.respond`: at forcing frequencies `omega` or at `harmonics` of
/// the rotor speed, one of them.
pub(crate) fn respond<'py>(
    model: &Model,
    py: Python<'py>,
    omega: Option<Vec<f64>>,
    harmonics: Option<Vec<usize>>,
    texts: &[String],
    band: Band,
    params: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let study = band.basis(py, (*model.with(py, params)?).clone())?;
    probes(py, &study, texts)?;
    let request = match (omega, harmonics) {
        (Some(w), None) => RespondRequest::Omega(w),
        (None, Some(ks)) => RespondRequest::Harmonics(ks),
        _ => return Err(plain_error(py, &study.set.name, "give omega= or harmonics=, one of them")),
    };
    let (study, mut notices) = py.detach(|| request.resolve(study, texts, band.auto, band.tol)).map_err(|e| py_error(py, e))?;
    let probes = probes(py, &study, texts)?;
    let (results, more) = py.detach(|| request.run(&study)).map_err(|e| py_error(py, e))?;
    notices.extend(more);
    let d = PyDict::new(py);
    d.set_item("omega", PyArray1::from_vec(py, results.iter().map(|h| h.omega).collect::<Vec<_>>()))?;
    if results.iter().any(|h| h.k.is_some()) {
        d.set_item("k", results.iter().map(|h| h.k.unwrap_or(0)).collect::<Vec<_>>())?;
    }
    // The probes and multipliers as the command line writes them.
    let table = response::table::harmonic_table(&study, &probes, &results);
    d.set_item("units", units(py, &table.iter().map(|(c, _)| c.clone()).collect::<Vec<_>>())?)?;
    for (c, v) in table {
        d.set_item(c.name, PyArray1::from_vec(py, v))?;
    }
    d.set_item("q", matrix(py, results.iter().map(|h| &h.q), study.model.n())?)?;
    d.set_item("lambda", matrix(py, results.iter().map(|h| &h.lambda), study.system.n_lambda())?)?;
    d.set_item("warnings", shown(&notices))?;
    Ok(d)
}
