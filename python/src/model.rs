//! `Model`: a [`Problem`] loaded once (blade, conditions, method,
//! coordinates), its values bound per call over the defaults
//! ([`auxblade::front::problem::resolve_overrides`], [`Study::rebind`]),
//! and its requests: `modes`, `error_estimates`, `shapes`, and `sweep`,
//! `simulate` and `respond` (in [`crate::sweep`] and [`crate::response`]).

use crate::error::{plain_error, py_error, shown, study_error};
use crate::modes::Modes;
use auxblade::constraints::ConstraintSet;
use auxblade::error::RequestProblem;
use auxblade::front::problem::{
    require_linear, resolve_overrides, rotor_error, study_notices, BladeSource, Conditions, Override, Problem, Resolved, ROTOR_SPEED,
};
use auxblade::front::{ModesRequest, Notice, SimulateRequest};
use auxblade::modal::{self, Method};
use auxblade::rotor::Rotor;
use auxblade::study::{Study, StudyError};
use auxblade::sweep::RunOptions;
use auxblade::Error;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict};
use std::sync::Arc;

/// Parameter values from Python (in each parameter's declared unit:
/// degrees for `param d3 = 30 deg`, as a bare `--set d3=30` is) as SI
/// overrides, and `rotor_speed_rpm` apart ([`resolve_overrides`]).
fn overrides(py: Python<'_>, set: &ConstraintSet, params: Option<&Bound<'_, PyDict>>) -> PyResult<Resolved> {
    let mut given = Vec::new();
    for (k, v) in params.into_iter().flat_map(|p| p.iter()) {
        let name: String = k.extract()?;
        let value: f64 = v.extract().map_err(|_| {
            let kind = v.get_type().name().map(|n| n.to_string()).unwrap_or_default();
            plain_error(py, &set.name, format!("parameter `{name}`: expected a number, got {kind}"))
        })?;
        if name != ROTOR_SPEED && set.param_index(&name).is_none() {
            let names = set.params.iter().map(|q| q.name.as_str()).chain([ROTOR_SPEED]);
            let hint = auxblade_grammar::diag::did_you_mean(&name, names).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
            return Err(plain_error(py, &set.name, format!("`{name}` is not a parameter of {}{hint}", set.name)));
        }
        given.push(Override::declared(name, value));
    }
    resolve_overrides(set, &given).map_err(|e| py_error(py, e))
}

/// A blade and its conditions, assembled once (Eqs. 1, 2, 16–18).
#[pyclass(subclass, module = "auxblade")]
pub(crate) struct Model {
    study: Arc<Study>,
    /// The rotor the conditions declare (`rotor: N blades`), on the study's
    /// blade: `modes`, `sweep` and `simulate` solve it, the other requests
    /// refuse it.
    rotor: Option<Arc<Rotor>>,
    pub(crate) show_artefacts: bool,
    /// The notices of loading, as Python shows them.
    notices: Vec<String>,
    /// The notices of reading the inputs, shown again by every solve.
    reading: Vec<Notice>,
}

impl Model {
    /// The study with `params` bound, for a request that solves a linear
    /// system: a nonlinear set needs `linearize=True` (only `simulate`
    /// solves it as written).
    pub(crate) fn with(&self, py: Python<'_>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Arc<Study>> {
        require_linear(&self.study.set).map_err(|e| py_error(py, e))?;
        self.with_nonlinear(py, params)
    }

    /// The study with `params` bound, nonlinear conditions as written.
    pub(crate) fn with_nonlinear(&self, py: Python<'_>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Arc<Study>> {
        let (o, rpm) = overrides(py, &self.study.set, params)?;
        if o.is_empty() && rpm.is_none() {
            return Ok(self.study.clone());
        }
        let study = &self.study;
        py.detach(|| study.rebind(&o, rpm)).map(Arc::new).map_err(|e| study_error(py, &self.study.set, e))
    }

    /// The rotor with `params` bound ([`Rotor::bound`]), when the conditions
    /// declare one.
    pub(crate) fn rotor_with(&self, py: Python<'_>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Option<Rotor>> {
        let Some(rotor) = &self.rotor else { return Ok(None) };
        let (o, rpm) = overrides(py, &self.study.set, params)?;
        if o.is_empty() && rpm.is_none() {
            return Ok(Some((**rotor).clone()));
        }
        py.detach(|| rotor.bound(&o, rpm)).map(Some).map_err(|e| py_error(py, rotor_error(&self.study.set, e)))
    }

    /// Refuse a rotor where a request solves one blade (the command line's
    /// [`Error::RotorNotSolved`]).
    pub(crate) fn blade_only(&self, py: Python<'_>) -> PyResult<()> {
        match (&self.rotor, &self.study.set.rotor) {
            (Some(_), Some(spec)) => Err(py_error(py, Error::RotorNotSolved { name: self.study.set.name.clone(), line: spec.line })),
            _ => Ok(()),
        }
    }

    /// `shapes` of a rotor: every blade's fields of listed mode `mode`,
    /// scaled together (`Rotor::shapes`), and the hub's values.
    fn rotor_shapes<'py>(
        &self,
        py: Python<'py>,
        rotor: Rotor,
        mode: usize,
        points: usize,
        how: modal::shapes::Normalize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let set = rotor.blade.set.clone();
        let located = |e| py_error(py, rotor_error(&set, e));
        let sol = py.detach(|| rotor.solve()).map_err(located)?;
        let hidden = auxblade::front::modes::hidden_artefacts(&sol.modes, self.show_artefacts);
        let listed: Vec<_> = sol.modes.iter().filter(|m| auxblade::front::modes::is_listed(m, self.show_artefacts)).collect();
        let Some(md) = mode.checked_sub(1).and_then(|i| listed.get(i)) else {
            let e = Error::from(RequestProblem::NoSuchMode { given: mode, listed: listed.len() });
            return Err(plain_error(py, &set.name, e.to_string()));
        };
        let shapes = py.detach(|| rotor.shapes(md, points, how)).map_err(|e| py_error(py, rotor_error(&set, e)))?;
        let d = PyDict::new(py);
        d.set_item("modal_mass", shapes.modal_mass)?;
        d.set_item("reference_blade", shapes.reference + 1)?;
        d.set_item("family", shapes.family.name())?;
        d.set_item("x", PyArray1::from_slice(py, &shapes.blades[0].x))?;
        let blades = pyo3::types::PyList::empty(py);
        for s in &shapes.blades {
            let b = PyDict::new(py);
            if let Some(sides) = s.side_names() {
                b.set_item("side", sides)?;
            }
            for (name, _, vals) in s.named_fields() {
                b.set_item(name, PyArray1::from_slice(py, vals))?;
            }
            blades.append(b)?;
        }
        d.set_item("blades", blades)?;
        let hub = PyDict::new(py);
        for (n, z) in &shapes.hub {
            hub.set_item(n, num_complex::Complex64::new(z.re, z.im))?;
        }
        d.set_item("hub", hub)?;
        let notices: Vec<Notice> = self.notices(&rotor.blade).into_iter().chain(hidden).collect();
        d.set_item("warnings", shown(&notices))?;
        Ok(d)
    }

    /// What the command line shows for the same inputs and values before
    /// a request's own notices: those of reading, and of `study`.
    pub(crate) fn notices(&self, study: &Study) -> Vec<Notice> {
        self.reading.iter().cloned().chain(study_notices(study)).collect()
    }
}

#[pymethods]
impl Model {
    /// Build from normalised arguments (the Python `auxblade.Model` does the
    /// normalising): a blade file path or a blade dict as JSON (None: the paper's
    /// sample blade), the conditions' name and text (None: the blade file's
    /// root conditions).
    #[new]
    #[pyo3(signature = (blade_path=None, blade_json=None, aux_name=None, aux_text=None, ignore=Vec::new(), linearize=false, method_name="auto", show_artefacts=false, coordinates=None, bmodes_compat=false, component=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        blade_path: Option<String>,
        blade_json: Option<String>,
        aux_name: Option<String>,
        aux_text: Option<String>,
        ignore: Vec<String>,
        linearize: bool,
        method_name: &str,
        show_artefacts: bool,
        coordinates: Option<usize>,
        bmodes_compat: bool,
        component: Option<String>,
    ) -> PyResult<Model> {
        let component = match component.as_deref() {
            None => None,
            Some("blade") => Some(auxblade::model::ComponentKind::Blade),
            Some("tower") => Some(auxblade::model::ComponentKind::Tower),
            Some(other) => return Err(plain_error(py, "component", format!("component `{other}`: one of blade, tower"))),
        };
        let blade = match (blade_path, blade_json) {
            (Some(p), _) => BladeSource::File(p.into()),
            (None, Some(json)) => {
                // The dict in the TOML format (TOML has no null: a None in
                // the dict is an error of the dict), read by the one reader.
                let text = serde_json::from_str::<toml::Value>(&json)
                    .map_err(|e| e.to_string())
                    .and_then(|v| toml::to_string(&v).map_err(|e| e.to_string()))
                    .map_err(|e| plain_error(py, "<blade dict>", format!("not a blade table: {e}")))?;
                BladeSource::Toml { name: "<blade dict>".into(), text }
            }
            (None, None) => BladeSource::PaperSample,
        };
        let conditions = match (aux_name, aux_text) {
            (name, Some(text)) => Conditions::Text { name: name.unwrap_or_else(|| "<aux>".into()), text },
            (_, None) => Conditions::Implied,
        };
        let method = Method::from_name(method_name).ok_or_else(|| {
            let names = Method::ALL.map(Method::name).join(", ");
            plain_error(py, "method", format!("method `{method_name}`: one of {names}"))
        })?;
        // Built for every request: `simulate` solves nonlinear sets as
        // written, the linear requests refuse them (`Model::with`).
        let problem = Problem {
            blade,
            ignore,
            bmodes_compat,
            component,
            conditions,
            overrides: Vec::new(),
            linearize,
            solves_nonlinear: true,
            method,
            coordinates,
            // `modes`, `sweep` and `simulate` solve a rotor; the other
            // requests refuse it (`Model::blade_only`).
            solves_rotor: true,
        };
        let loaded = py.detach(|| problem.load()).map_err(|e| py_error(py, e))?;
        Ok(Model {
            study: Arc::new(loaded.study),
            rotor: loaded.rotor.map(Arc::new),
            show_artefacts,
            notices: shown(&loaded.notices),
            reading: loaded.reading,
        })
    }

    /// The declared parameters and their defaults, in the declared unit
    /// (degrees for `param d3 = 30 deg`; None when there is no default).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.study.set.params.iter().map(|p| (&p.name, p.default.map(|v| p.show(v)))).into_py_dict(py)
    }

    /// The unit of each parameter's values: `deg`, `rad`, or None (SI).
    #[getter]
    fn parameter_units<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.study.set.params.iter().map(|p| (&p.name, p.unit.map(|u| u.name()))).into_py_dict(py)
    }

    /// The conditions' name (the file, or `<aux>`).
    #[getter]
    fn name(&self) -> String {
        self.study.set.name.clone()
    }

    /// The number of generalized coordinates N (q has N entries): a
    /// rotor's, blades and hub, when the conditions declare one.
    #[getter]
    fn n_coordinates(&self) -> usize {
        self.rotor.as_ref().map_or(self.study.model.n(), |r| r.n())
    }

    /// The rotor's blade count (None for a blade).
    #[getter]
    fn blades(&self) -> Option<usize> {
        self.rotor.as_ref().map(|r| r.blades)
    }

    /// The rotor speed (rpm) of the blade.
    #[getter]
    fn rotor_speed_rpm(&self) -> f64 {
        self.study.blade.rotor_speed_rpm
    }

    /// Names of the generalized coordinates (`q_v1`, …) and of the
    /// multipliers (`lambda@LINE:COL`), as the command line's columns.
    #[getter]
    fn coordinate_names(&self) -> Vec<String> {
        match &self.rotor {
            Some(r) => r.coordinate_names().unwrap_or_default(),
            None => self.study.coordinate_names(),
        }
    }

    #[getter]
    fn multiplier_names(&self) -> Vec<String> {
        match &self.rotor {
            Some(r) => r.multiplier_names(),
            None => self.study.multiplier_names(),
        }
    }

    /// Seconds for `reps` Rust solves of this model ([`Study::solve`]),
    /// timed inside Rust: the reference of the Python overhead benchmark
    /// (python/benches/bench_python.py). Not part of the API.
    fn _rust_solve_seconds(&self, py: Python<'_>, reps: usize) -> PyResult<f64> {
        let study = &self.study;
        py.detach(|| {
            let t = std::time::Instant::now();
            for _ in 0..reps {
                std::hint::black_box(study.solve())?;
            }
            Ok::<_, StudyError>(t.elapsed().as_secs_f64())
        })
        .map_err(|e| study_error(py, &self.study.set, e))
    }

    /// The warnings and notes of loading, one line each (`warning: …`,
    /// `note: …`), as the command line prints them (options named as
    /// Python's keyword arguments).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.notices.clone()
    }

    /// Solve Eq. (28) with `params` bound over the defaults.
    #[pyo3(signature = (**params))]
    fn modes(&self, py: Python<'_>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Modes> {
        if let Some(rotor) = self.rotor_with(py, params)? {
            let sol = py.detach(|| rotor.solve()).map_err(|e| py_error(py, rotor_error(&rotor.blade.set, e)))?;
            let notices = self.notices(&rotor.blade);
            return Ok(Modes::new(Arc::new(rotor.blade.clone()), sol, self.show_artefacts, notices).on_rotor(&rotor));
        }
        let study = self.with(py, params)?;
        let sol = py.detach(|| study.solve()).map_err(|e| study_error(py, &study.set, e))?;
        let notices = self.notices(&study);
        Ok(Modes::new(study, sol, self.show_artefacts, notices))
    }

    /// Error estimates of the listed modes (|s − s_fine| / |s_fine| against
    /// a solve with more coordinates; None where no mode matched or at the
    /// cap), as `auxblade modes` gives.
    #[pyo3(signature = (**params))]
    fn error_estimates<'py>(&self, py: Python<'py>, params: Option<&Bound<'py, PyDict>>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.blade_only(py)?;
        let study = self.with(py, params)?;
        let request = ModesRequest { show_artefacts: self.show_artefacts, ..ModesRequest::default() };
        let report = py.detach(|| request.run((*study).clone())).map_err(|e| py_error(py, e))?;
        Ok(PyArray1::from_vec(py, report.estimates.iter().map(|e| e.unwrap_or(f64::NAN)).collect()))
    }

    /// Mode `mode` (1-based, as listed) sampled at `points` stations:
    /// x and the complex fields v, w, phi, M_eta, M_zeta, M_x, and
    /// `warnings`. `coordinates` (per series, or `"auto"`: grow the series
    /// until modes 1 to `mode` meet `tol`) as `auxblade shapes` takes them.
    #[pyo3(signature = (mode, points=modal::shapes::DEFAULT_POINTS, coordinates=None, tol=None, normalize="coordinate", **params))]
    #[allow(clippy::too_many_arguments)]
    fn shapes<'py>(
        &self,
        py: Python<'py>,
        mode: usize,
        points: usize,
        coordinates: Option<&Bound<'py, PyAny>>,
        tol: Option<f64>,
        normalize: &str,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let how = match normalize {
            "coordinate" => modal::shapes::Normalize::Coordinate,
            "tip" => modal::shapes::Normalize::Tip,
            "max" => modal::shapes::Normalize::Max,
            "mass" => modal::shapes::Normalize::Mass,
            other => {
                return Err(plain_error(
                    py,
                    &self.study.set.name,
                    format!("normalize = {other:?}: expected \"coordinate\", \"tip\", \"max\" or \"mass\""),
                ))
            }
        };
        if !(2..=modal::shapes::MAX_POINTS).contains(&points) {
            let max = modal::shapes::MAX_POINTS;
            return Err(plain_error(py, &self.study.set.name, format!("points = {points}: from 2 to {max}")));
        }
        let band = crate::response::Band::of(py, &self.study.set.name, coordinates, tol)?;
        if let Some(rotor) = self.rotor_with(py, params)? {
            band.fixed_on_rotor(py, &rotor.blade.set.name, "a rotor's shapes take")?;
            return self.rotor_shapes(py, band.rotor_basis(py, rotor)?, mode, points, how);
        }
        let study = band.basis(py, (*self.with(py, params)?).clone())?;
        let show_artefacts = self.show_artefacts;
        let (study, listed, notices) = if band.auto {
            let request = ModesRequest { count: Some(mode), auto: true, tol: band.tol, show_artefacts };
            let report = py.detach(|| request.run(study)).map_err(|e| py_error(py, e))?;
            (report.study, report.modes, report.notices)
        } else {
            let sol = py.detach(|| study.solve()).map_err(|e| study_error(py, &study.set, e))?;
            let hidden = auxblade::front::modes::hidden_artefacts(&sol.modes, show_artefacts);
            let listed = sol.modes.into_iter().filter(|m| auxblade::front::modes::is_listed(m, show_artefacts)).collect();
            (study, listed, hidden.into_iter().collect())
        };
        let Some(md) = mode.checked_sub(1).and_then(|i| listed.get(i)) else {
            let e = Error::from(RequestProblem::NoSuchMode { given: mode, listed: listed.len() });
            return Err(plain_error(py, &self.study.set.name, e.to_string()));
        };
        let (shape, c) = py.detach(|| modal::shapes::normalize(&study.model, md, modal::shapes::shape(&study.model, md, points), how));
        let d = PyDict::new(py);
        d.set_item("modal_mass", modal::shapes::modal_mass(&study.model, &md.q) * c.norm_sqr())?;
        let scaled: Vec<_> = md.q.iter().map(|z| z * c).collect();
        let part = modal::shapes::participation(&study.model, &scaled);
        d.set_item("participation_factor", part.factor.to_vec())?;
        d.set_item("effective_mass", part.effective_mass.to_vec())?;
        d.set_item("x", PyArray1::from_slice(py, &shape.x))?;
        if let Some(sides) = shape.side_names() {
            d.set_item("side", sides)?;
        }
        for (name, _, vals) in shape.named_fields() {
            d.set_item(name, PyArray1::from_slice(py, vals))?;
        }
        d.set_item("warnings", shown(&notices))?;
        Ok(d)
    }

    /// ElastoDyn's blade (or tower) mode shapes, as `auxblade elastodyn` fits them
    /// (docs/elastodyn.md): a dict with `shapes`, one dict per shape
    /// (`name`, `mode`, `family`, `share`, `frequency_hz`, `coefficients`
    /// c2..c6, `rms`, `condition`, `implied_hz`), and `warnings`.
    /// `coordinates` (per series, or `"auto"` to `tol`) as `shapes` takes them.
    /// `check=FILE.dat`: also `check`, per shape of that ElastoDyn file its
    /// `rms` against the computed mode (over the span), `rms_stations` (over
    /// the beam's stations, as pyBmodes' validator), `fit_rms`, `implied_hz`,
    /// `frequency_hz`, `sum` and `coefficients`. `patch=FILE.dat`: that
    /// file's coefficient lines rewritten with the fitted ones, every other
    /// byte kept, the file replaced whole (`patched` names it). Both files
    /// are read and checked before anything is solved.
    #[pyo3(signature = (coordinates=None, tol=None, check=None, patch=None, **params))]
    #[allow(clippy::too_many_arguments)]
    fn elastodyn<'py>(
        &self,
        py: Python<'py>,
        coordinates: Option<&Bound<'py, PyAny>>,
        tol: Option<f64>,
        check: Option<std::path::PathBuf>,
        patch: Option<std::path::PathBuf>,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        self.blade_only(py)?;
        let band = crate::response::Band::of(py, &self.study.set.name, coordinates, tol)?;
        let study = band.basis(py, (*self.with(py, params)?).clone())?;
        let names = auxblade::front::elastodyn::shape_names(study.blade.kind);
        let deck = |path: &std::path::Path| -> Result<(String, Vec<auxblade::elastodyn::DeckShape>), Error> {
            let text = std::fs::read_to_string(path).map_err(|e| Error::Read { path: path.to_path_buf(), message: e.to_string() })?;
            let shapes = auxblade::elastodyn::deck::read(&text, &names).map_err(|error| Error::Deck { path: path.to_path_buf(), error })?;
            Ok((text, shapes))
        };
        let checked = check.as_deref().map(deck).transpose().map_err(|e| py_error(py, e))?;
        let to_patch = patch.as_deref().map(deck).transpose().map_err(|e| py_error(py, e))?;
        let request = auxblade::front::ElastoDynRequest { auto: band.auto, tol: band.tol };
        let report = py.detach(|| request.run(study)).map_err(|e| py_error(py, e))?;
        let shapes = pyo3::types::PyList::empty(py);
        for f in &report.shapes {
            let d = PyDict::new(py);
            d.set_item("name", f.name)?;
            d.set_item("mode", f.mode)?;
            d.set_item("family", f.family_name)?;
            d.set_item("share", f.share)?;
            d.set_item("frequency_hz", f.frequency_hz)?;
            d.set_item("coefficients", f.fit.coefficients.to_vec())?;
            d.set_item("rms", f.fit.rms)?;
            d.set_item("condition", f.fit.condition)?;
            d.set_item("implied_hz", f.implied_hz)?;
            shapes.append(d)?;
        }
        let out = PyDict::new(py);
        out.set_item("shapes", shapes)?;
        if let Some((_, deck)) = &checked {
            let list = pyo3::types::PyList::empty(py);
            for c in report.check(deck) {
                let d = PyDict::new(py);
                d.set_item("name", c.name)?;
                d.set_item("rms", c.rms)?;
                d.set_item("rms_stations", c.rms_stations)?;
                d.set_item("fit_rms", c.fit_rms)?;
                d.set_item("implied_hz", c.implied_hz)?;
                d.set_item("frequency_hz", c.frequency_hz)?;
                d.set_item("sum", c.sum)?;
                d.set_item("coefficients", c.coefficients.to_vec())?;
                list.append(d)?;
            }
            out.set_item("check", list)?;
        }
        if let (Some(path), Some((text, _))) = (&patch, &to_patch) {
            let patched = report.patched(text).map_err(|error| py_error(py, Error::Deck { path: path.clone(), error }))?;
            crate::io::replace(path, patched.as_bytes())
                .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("{}: not patched: {e}", path.display())))?;
            out.set_item("patched", path.display().to_string())?;
        }
        out.set_item("warnings", shown(&report.notices))?;
        Ok(out)
    }

    /// A sweep over `grid` (name → values in the declared unit, first axis
    /// outermost): the columns of the command line's CSV as arrays. With
    /// `shard = (i, n)`, shard i of n of the grid
    /// ([`auxblade::sweep::Grid::shard`], as `sweep --shard` solves it), its
    /// points numbered as in the whole grid.
    /// `coordinates` (per series, or `"auto"`) and `tol` as `auxblade sweep`
    /// takes them; the accuracy at the grid's corners and centre is in the
    /// result's warnings and in its `coordinates_per_series` and
    /// `worst_estimate`.
    #[pyo3(signature = (grid, track=true, threads=None, count=None, shard=None, coordinates=None, tol=None, **params))]
    #[allow(clippy::too_many_arguments)]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        grid: &Bound<'py, PyDict>,
        track: bool,
        threads: Option<usize>,
        count: Option<usize>,
        shard: Option<(usize, usize)>,
        coordinates: Option<&Bound<'py, PyAny>>,
        tol: Option<f64>,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let opts = RunOptions { threads: threads.unwrap_or(0), track, count, progress: None };
        let band = crate::response::Band::of(py, &self.study.set.name, coordinates, tol)?;
        crate::sweep::run(self, py, grid, opts, shard, band, params)
    }

    /// A time response (generalized-α): t, the probes, q, q̇, λ per kept step.
    /// Without `dt`, the step the command line takes
    /// ([`auxblade::front::response::default_step`], a note says which).
    #[pyo3(signature = (t_end, dt=None, probes=Vec::new(), rho_inf=0.9, forcing_omega=None, mode=None, amplitude=None, q0=None, v0=None, every=1, coordinates=None, tol=None, **params))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        t_end: f64,
        dt: Option<f64>,
        probes: Vec<String>,
        rho_inf: f64,
        forcing_omega: Option<f64>,
        mode: Option<usize>,
        amplitude: Option<f64>,
        q0: Option<Vec<f64>>,
        v0: Option<Vec<f64>>,
        every: usize,
        coordinates: Option<&Bound<'py, PyAny>>,
        tol: Option<f64>,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let band = crate::response::Band::of(py, &self.study.set.name, coordinates, tol)?;
        let show_artefacts = self.show_artefacts;
        let request = SimulateRequest { t_end, dt, rho_inf, omega: forcing_omega, start: Default::default(), every, show_artefacts };
        let start = crate::response::StartArgs { mode, amplitude, q0, v0 };
        crate::response::simulate(self, py, request, start, &probes, band, params)
    }

    /// The steady harmonic response: at forcing frequencies `omega` (rad/s),
    /// or at harmonics k = `harmonics` of the rotor speed (periodic loads in
    /// Ωt). Complex amplitudes of every probe and multiplier. `coordinates`
    /// (per series, or `"auto"`) and `tol` as `auxblade respond` takes them.
    #[pyo3(signature = (omega=None, harmonics=None, probes=Vec::new(), coordinates=None, tol=None, **params))]
    #[allow(clippy::too_many_arguments)]
    fn respond<'py>(
        &self,
        py: Python<'py>,
        omega: Option<Vec<f64>>,
        harmonics: Option<Vec<usize>>,
        probes: Vec<String>,
        coordinates: Option<&Bound<'py, PyAny>>,
        tol: Option<f64>,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        self.blade_only(py)?;
        let band = crate::response::Band::of(py, &self.study.set.name, coordinates, tol)?;
        crate::response::respond(self, py, omega, harmonics, &probes, band, params)
    }
}
