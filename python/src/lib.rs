//! # auxblade-python
//!
//! The native module `auxblade._auxblade` behind `import auxblade`: thin
//! pyo3 bindings over the library's [`auxblade::Study`], so Python runs the
//! very code the command line runs (one assembly path, one mode
//! description, one sweep pipeline; no second implementation). The pure
//! Python package (`python/auxblade/`) adds argument normalisation,
//! `run_case`, `shard`, `merge` and the result types.
//!
//! - `Model`: blade + conditions, built once ([`auxblade::Study::new`]);
//!   `modes(**params)` refills the rows ([`auxblade::Study::rebind`], Eqs. 2,
//!   16–18) and solves Eq. (28); `sweep` runs [`auxblade::sweep::Sweep::run`];
//!   `simulate` and `respond` run [`auxblade::response`].
//! - `Modes`: the solution, its numpy arrays made on first access (a solve
//!   from Python costs the Rust solve plus one object).
//! - `InputError`: located diagnostics, `(file, line, col, message)`, the
//!   same the command line renders.
//!
//! Every solve releases the GIL (`Python::detach`).

use auxblade::constraints::ConstraintSet;
use auxblade::front::problem::{BladeSource, Conditions, Override, Problem};
use auxblade::front::{
    AxisRequest, Dialect, Entry, ModesRequest, Notice, Opt, PreparedSweep, RespondRequest, SimulateRequest, Start, SweepRequest,
};
use auxblade::modal::{self, Method, Solution};
use auxblade::response::{self, Probe};
use auxblade::study::{Study, StudyError};
use auxblade::sweep::{Axis, RunOptions, Spec, Sweep, Written};
use auxblade::Error;
use num_complex::Complex64;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::sync::Arc;

/// The CLI's allocator, for the same per-point allocation cost in sweeps
/// (Rust allocations of this module only; Python's own are untouched).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

pyo3::create_exception!(
    _auxblade,
    InputError,
    pyo3::exceptions::PyValueError,
    "Bad input: a blade file, conditions or parameters that cannot be used. `.diagnostics` lists (file, line, col, message), line and col 1-based (0 when there is no location)."
);

/// One located problem: (file, line, col, message).
type Diag = (String, u32, u32, String);

/// An [`InputError`] with its message (one `file:line:col: message` line
/// per diagnostic) and `.diagnostics`.
fn input_error(py: Python<'_>, diags: Vec<Diag>) -> PyErr {
    let text: Vec<String> =
        diags.iter().map(|(f, l, c, m)| if *l == 0 { format!("{f}: {m}") } else { format!("{f}:{l}:{c}: {m}") }).collect();
    let err = InputError::new_err(text.join("\n"));
    let list: Vec<Bound<'_, PyTuple>> = diags
        .into_iter()
        .filter_map(|(f, l, c, m)| {
            PyTuple::new(
                py,
                [
                    f.into_pyobject(py).ok()?.into_any(),
                    l.into_pyobject(py).ok()?.into_any(),
                    c.into_pyobject(py).ok()?.into_any(),
                    m.into_pyobject(py).ok()?.into_any(),
                ],
            )
            .ok()
        })
        .collect();
    if let Ok(list) = PyList::new(py, list) {
        let _ = err.value(py).setattr("diagnostics", list);
    }
    err
}

/// A problem with no place in a file.
fn plain_error(py: Python<'_>, file: &str, message: impl Into<String>) -> PyErr {
    input_error(py, vec![(file.to_string(), 0, 0, message.into())])
}

/// Python's names for the library's options: keyword arguments.
struct Keywords;

impl Dialect for Keywords {
    fn option(&self, o: Opt, value: Option<&str>) -> String {
        let name = match o {
            Opt::Set => return value.unwrap_or("NAME=VALUE").to_string(),
            Opt::Aux => "aux",
            Opt::Ignore => return value.map_or("ignore=[...]".into(), |v| format!("ignore=[{v:?}]")),
            Opt::Linearize => "linearize",
            Opt::Coordinates => "coordinates",
            Opt::Tol => "tol",
            Opt::Count => "count",
            Opt::ShowArtefacts => "show_artefacts",
            Opt::Method => "method",
            Opt::Mode => "mode",
            Opt::Vary => return value.map_or("grid".into(), |v| format!("grid[{v:?}]")),
            Opt::Shard => return value.map_or("shard".into(), |v| format!("shard=({})", v.replace('/', ", "))),
            Opt::Omega => "omega",
            Opt::Harmonics => "harmonics",
            Opt::TEnd => "t_end",
            Opt::Dt => "dt",
            Opt::Every => "every",
            Opt::Initial => return value.unwrap_or("mode=K").to_string(),
        };
        let flag = matches!(o, Opt::Linearize | Opt::ShowArtefacts);
        match value {
            None if flag => format!("{name}=True"),
            None => format!("{name}="),
            Some(v) if v.parse::<f64>().is_ok() || v.chars().all(|c| c.is_ascii_uppercase()) => format!("{name}={v}"),
            Some(v) => format!("{name}='{v}'"),
        }
    }

    fn options(&self, o: Opt, values: &[&str]) -> String {
        match o {
            Opt::Ignore => format!("ignore={values:?}"),
            _ => values.iter().map(|v| self.option(o, Some(v))).collect::<Vec<_>>().join(" "),
        }
    }

    fn entry(&self, e: Entry) -> String {
        match e {
            Entry::Simulate => "`Model.simulate`".into(),
        }
    }
}

/// A notice as Python shows it: `warning: …` or `note: …`, the command
/// line's line with Python's names for options.
fn notice(n: &Notice) -> String {
    format!("{}: {}", n.level().name(), n.describe(&Keywords))
}

/// The library's error as a Python exception: [`InputError`] with its
/// located diagnostics, or `RuntimeError` for a solve that did not
/// converge.
fn py_error(py: Python<'_>, e: Error) -> PyErr {
    match e {
        Error::Conditions { name, text: source, diagnostics } => {
            let index = auxblade_grammar::LineIndex::new(&source);
            input_error(
                py,
                diagnostics
                    .0
                    .iter()
                    .map(|d| {
                        let (l, c) = index.line_col(&source, d.span.start);
                        let msg = match &d.help {
                            Some(h) => format!("{} [{}] (hint: {h})", d.message, d.code.as_str()),
                            None => format!("{} [{}]", d.message, d.code.as_str()),
                        };
                        (name.clone(), l as u32, c as u32, msg)
                    })
                    .collect(),
            )
        }
        Error::Blade { path, error: e } => {
            let file = e.file.as_ref().map_or_else(|| path.display().to_string(), |f| f.display().to_string());
            let msg = if e.key.is_empty() { e.message.to_string() } else { format!("key `{}`: {}", e.key, e.message) };
            let msg = match auxblade::front::problem::blade_hint(&e, &Keywords) {
                Some(h) => format!("{msg} (hint: {h})"),
                None => msg,
            };
            input_error(py, vec![(file, e.line, e.col, msg)])
        }
        Error::Study { name, error, dependent, .. } => match *error {
            StudyError::Assemble(a) => {
                let (l, c) = a.origin().map_or((0, 0), |o| (o.line as u32, o.col as u32));
                input_error(py, vec![(name, l, c, a.message())])
            }
            StudyError::Eigen { error: modal::EigenError::DependentRows { rank, rows, .. }, .. } => {
                let mut d: Vec<Diag> = dependent
                    .iter()
                    .map(|o| {
                        let msg = format!("`{}` is linearly dependent on the others (rank {rank} of {rows} rows)", o.text);
                        (name.clone(), o.line as u32, o.col as u32, msg)
                    })
                    .collect();
                if d.is_empty() {
                    d.push((name, 0, 0, format!("the conditions are linearly dependent (rank {rank} of {rows} rows)")));
                }
                input_error(py, d)
            }
            StudyError::Eigen { error: modal::EigenError::NoConvergence, .. } => {
                PyRuntimeError::new_err("the eigen decomposition did not converge")
            }
            error => plain_error(py, &name, error.to_string()),
        },
        e => {
            let (file, l, c) = e.origin().map_or((String::new(), 0, 0), |o| (o.file, o.line as u32, o.col as u32));
            let file = match (&e, file.is_empty()) {
                (Error::Read { path, .. }, _) => path.display().to_string(),
                (Error::NoConditions, _) => "aux".into(),
                (Error::Request { .. }, _) => "request".into(),
                (Error::Sweep { .. }, _) => "grid".into(),
                (_, true) => "input".into(),
                (_, false) => file,
            };
            input_error(py, vec![(file, l, c, e.describe(&Keywords))])
        }
    }
}

/// A [`StudyError`] of `set`, located at the condition it names.
fn study_error(py: Python<'_>, set: &ConstraintSet, e: StudyError) -> PyErr {
    py_error(py, auxblade::front::problem::study_error(set, e))
}

/// SI overrides and a rotor speed (rpm), if given.
type Overrides = (Vec<(String, f64)>, Option<f64>);

/// Parameter values from Python (in each parameter's declared unit:
/// degrees for `param d3 = 30 deg`, as a bare `--set d3=30` is) as SI
/// overrides, and `rotor_speed_rpm` apart
/// ([`auxblade::front::problem::resolve_overrides`]).
fn overrides(py: Python<'_>, set: &ConstraintSet, params: Option<&Bound<'_, PyDict>>) -> PyResult<Overrides> {
    let mut given = Vec::new();
    if let Some(params) = params {
        for (k, v) in params.iter() {
            let name: String = k.extract()?;
            let value: f64 = v.extract().map_err(|_| {
                plain_error(
                    py,
                    &set.name,
                    format!(
                        "parameter `{name}`: expected a number, got {}",
                        v.get_type().name().map(|n| n.to_string()).unwrap_or_default()
                    ),
                )
            })?;
            if name != auxblade::front::problem::ROTOR_SPEED && set.param_index(&name).is_none() {
                let names = set.params.iter().map(|q| q.name.as_str()).chain([auxblade::front::problem::ROTOR_SPEED]);
                let hint =
                    auxblade_grammar::diag::did_you_mean(&name, names).map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default();
                return Err(plain_error(py, &set.name, format!("`{name}` is not a parameter of {}{hint}", set.name)));
            }
            given.push(Override::declared(name, value));
        }
    }
    auxblade::front::problem::resolve_overrides(set, &given).map_err(|e| py_error(py, e))
}

/// A blade and its conditions, assembled once (Eqs. 1, 2, 16–18).
#[pyclass(subclass, module = "auxblade")]
struct Model {
    study: Arc<Study>,
    show_artefacts: bool,
    /// The notices of loading, as [`notice`] renders them.
    notices: Vec<String>,
    /// The notices of reading the inputs, shown again by every solve.
    reading: Vec<Notice>,
}

/// The method names of `method=`.
fn method(name: &str) -> Option<Method> {
    Some(match name {
        "auto" => Method::Auto,
        "pencil" => Method::Pencil,
        "null-space" | "null_space" => Method::NullSpace,
        "reduced" => Method::Reduced,
        _ => return None,
    })
}

impl Model {
    fn with(&self, py: Python<'_>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Arc<Study>> {
        // The requests below solve linear systems: a nonlinear set needs
        // `linearize=True` (only `simulate` solves it as written).
        self.linear(py)?;
        self.with_nonlinear(py, params)
    }

    /// Refuse a set with nonlinear conditions for a linear solve.
    fn linear(&self, py: Python<'_>) -> PyResult<()> {
        auxblade::front::problem::require_linear(&self.study.set).map_err(|e| py_error(py, e))
    }

    fn with_nonlinear(&self, py: Python<'_>, params: Option<&Bound<'_, PyDict>>) -> PyResult<Arc<Study>> {
        let (o, rpm) = overrides(py, &self.study.set, params)?;
        if o.is_empty() && rpm.is_none() {
            return Ok(self.study.clone());
        }
        let study = &self.study;
        py.detach(|| study.rebind(&o, rpm)).map(Arc::new).map_err(|e| study_error(py, &self.study.set, e))
    }
}

#[pymethods]
impl Model {
    /// Build from normalised arguments (the Python `auxblade.Model` does the
    /// normalising): a blade file path or a blade dict as JSON (None: the paper's
    /// sample blade), the conditions' name and text (None: the blade file's
    /// root conditions).
    #[new]
    #[pyo3(signature = (blade_path=None, blade_json=None, aux_name=None, aux_text=None, ignore=Vec::new(), linearize=false, method_name="auto", show_artefacts=false, coordinates=None))]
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
    ) -> PyResult<Model> {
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
        let method = method(method_name)
            .ok_or_else(|| plain_error(py, "method", format!("method `{method_name}`: one of auto, pencil, null-space, reduced")))?;
        // Built for every request: `simulate` solves nonlinear sets as
        // written, the linear requests refuse them (`Model::with`).
        let problem = Problem { blade, ignore, conditions, overrides: Vec::new(), linearize, solves_nonlinear: true, method, coordinates };
        let loaded = py.detach(|| problem.load()).map_err(|e| py_error(py, e))?;
        Ok(Model {
            study: Arc::new(loaded.study),
            show_artefacts,
            notices: loaded.notices.iter().map(notice).collect(),
            reading: loaded.reading,
        })
    }

    /// The declared parameters and their defaults, in the declared unit
    /// (degrees for `param d3 = 30 deg`; None when there is no default).
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for p in &self.study.set.params {
            d.set_item(&p.name, p.default.map(|v| p.show(v)))?;
        }
        Ok(d)
    }

    /// The unit of each parameter's values: `deg`, `rad`, or None (SI).
    #[getter]
    fn parameter_units<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for p in &self.study.set.params {
            d.set_item(&p.name, p.unit.map(|u| u.name()))?;
        }
        Ok(d)
    }

    /// The conditions' name (the file, or `<aux>`).
    #[getter]
    fn name(&self) -> String {
        self.study.set.name.clone()
    }

    /// The number of generalized coordinates N (q has N entries).
    #[getter]
    fn n_coordinates(&self) -> usize {
        self.study.model.n()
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
        self.study.coordinate_names()
    }

    #[getter]
    fn multiplier_names(&self) -> Vec<String> {
        self.study.multiplier_names()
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
        let study = self.with(py, params)?;
        let sol = py.detach(|| study.solve()).map_err(|e| study_error(py, &study.set, e))?;
        // What the command line shows for `modes` with these values: the
        // notices of reading, of this study, and of its solve.
        let mut notices: Vec<Notice> = self.reading.clone();
        notices.extend(auxblade::front::problem::study_notices(&study));
        Ok(Modes::new(study, sol, self.show_artefacts, notices))
    }

    /// Error estimates of the listed modes (|s − s_fine| / |s_fine| against
    /// a solve with more coordinates; None where no mode matched or at the
    /// cap), as `auxblade modes` gives.
    #[pyo3(signature = (**params))]
    fn error_estimates<'py>(&self, py: Python<'py>, params: Option<&Bound<'py, PyDict>>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let study = self.with(py, params)?;
        let request = ModesRequest { show_artefacts: self.show_artefacts, ..ModesRequest::default() };
        let report = py.detach(|| request.run((*study).clone())).map_err(|e| py_error(py, e))?;
        let v: Vec<f64> = report.estimates.iter().map(|e| e.unwrap_or(f64::NAN)).collect();
        Ok(PyArray1::from_vec(py, v))
    }

    /// Mode `mode` (1-based, as listed) sampled at `points` stations:
    /// x and the complex fields v, w, phi, M_eta, M_zeta, M_x.
    #[pyo3(signature = (mode, points=50, **params))]
    fn shapes<'py>(
        &self,
        py: Python<'py>,
        mode: usize,
        points: usize,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let m = self.modes(py, params)?;
        let Some(md) = mode.checked_sub(1).and_then(|i| m.listed.get(i)) else {
            return Err(plain_error(
                py,
                &self.study.set.name,
                format!("mode {mode}: there are {} modes (1..={})", m.listed.len(), m.listed.len()),
            ));
        };
        if points < 2 {
            return Err(plain_error(py, &self.study.set.name, "points: at least 2"));
        }
        let shape = py.detach(|| modal::shapes::shape(&m.study.model, md, points));
        let d = PyDict::new(py);
        d.set_item("x", PyArray1::from_slice(py, &shape.x))?;
        for (name, _, vals) in shape.named_fields() {
            d.set_item(name, PyArray1::from_slice(py, vals))?;
        }
        Ok(d)
    }

    /// A sweep over `grid` (name → values in the declared unit, first axis
    /// outermost): the columns of the command line's CSV as arrays. With
    /// `shard = (i, n)`, shard i of n of the grid
    /// ([`auxblade::sweep::Grid::shard`], as `sweep --shard` solves it), its
    /// points numbered as in the whole grid.
    #[pyo3(signature = (grid, track=true, threads=None, count=None, shard=None, **params))]
    #[allow(clippy::too_many_arguments)]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        grid: &Bound<'py, PyDict>,
        track: bool,
        threads: Option<usize>,
        count: Option<usize>,
        shard: Option<(usize, usize)>,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let study = self.with(py, params)?;
        let set = &study.set;
        let mut axes = Vec::new();
        for (k, v) in grid.iter() {
            let name: String = k.extract()?;
            let values: Vec<f64> =
                v.extract().map_err(|_| plain_error(py, &set.name, format!("grid `{name}`: expected a sequence of numbers")))?;
            axes.push(AxisRequest { text: name.clone(), name, spec: Spec::List(values), written: Written::default() });
        }
        let given: Vec<(String, String)> = match params {
            Some(p) => p
                .iter()
                .map(|(k, v)| Ok((k.extract::<String>()?, format!("{}={}", k.extract::<String>()?, v.str()?))))
                .collect::<PyResult<_>>()?,
            None => Vec::new(),
        };
        let varied: Vec<(String, String)> = axes.iter().map(|a| (a.name.clone(), a.name.clone())).collect();
        auxblade::front::sweep::check_set_and_varied(&given, &varied).map_err(|e| py_error(py, e))?;
        let prepared = SweepRequest { axes, count, shard }.prepare(&study).map_err(|e| py_error(py, e))?;
        let PreparedSweep { grid, first_point, count, notices, .. } = prepared;
        let units: Vec<auxblade::sweep::AxisUnit> = grid.axes.iter().map(|a| a.unit).collect();
        let columns: Vec<String> = grid.axes.iter().map(Axis::column).collect();
        let mut sw =
            Sweep::new(&study.model, set, study.params.clone(), grid, study.options).map_err(|e| study_error(py, set, e.into()))?;
        sw.show_artefacts = self.show_artefacts;
        let opts = RunOptions { threads: threads.unwrap_or(0), track, count, progress: None };
        let mut cols = SweepColumns::new(columns.len(), true);
        let res = py.detach(|| {
            sw.run(
                opts,
                |_, _| {},
                |r, _| {
                    cols.push(r, &units, first_point);
                    Ok(())
                },
            )
        });
        if let Err(e) = res {
            return Err(match e {
                auxblade::sweep::RunError::Point(auxblade::sweep::SweepError::Assemble { point, source }) => {
                    let at = source.origin().map(|o| (o.line as u32, o.col as u32)).unwrap_or((0, 0));
                    input_error(py, vec![(set.name.clone(), at.0, at.1, format!("point {}: {}", first_point + point, source.message()))])
                }
                auxblade::sweep::RunError::Point(auxblade::sweep::SweepError::Eigen { point, source }) => {
                    plain_error(py, &set.name, format!("point {}: {source}", first_point + point))
                }
                other => PyRuntimeError::new_err(other.to_string()),
            });
        }
        let d = cols.into_dict(py, &columns, first_point)?;
        let mut shown: Vec<String> = self.reading.iter().map(notice).collect();
        shown.extend(auxblade::front::problem::study_notices(&study).iter().map(notice));
        shown.extend(notices.iter().map(notice));
        d.set_item("__warnings__", shown)?;
        Ok(d)
    }

    /// A time response (generalized-α): t, the probes, q, q̇, λ per kept step.
    /// Without `dt`, the step the command line takes
    /// ([`auxblade::front::response::default_step`], a note says which).
    #[pyo3(signature = (t_end, dt=None, probes=Vec::new(), rho_inf=0.9, forcing_omega=None, mode=None, amplitude=None, q0=None, v0=None, every=1, **params))]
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
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let study = self.with_nonlinear(py, params)?;
        let probes = self.probes(py, &study, &probes)?;
        let n = study.model.n();
        let start = match (mode, q0, v0) {
            (Some(_), Some(_), _) | (Some(_), _, Some(_)) => {
                return Err(plain_error(py, &study.set.name, "give mode= or q0=/v0=, not both"))
            }
            (Some(k), None, None) => Start::Mode { k, amplitude: amplitude.unwrap_or(auxblade::front::response::DEFAULT_AMPLITUDE) },
            (None, None, None) => Start::Rest,
            (None, q, v) => Start::State { q: q.unwrap_or_else(|| vec![0.0; n]), v: v.unwrap_or_else(|| vec![0.0; n]) },
        };
        let request = SimulateRequest { t_end, dt, rho_inf, omega: forcing_omega, start, every, show_artefacts: self.show_artefacts };
        let (opts, mut notices) = py.detach(|| request.prepare(&study)).map_err(|e| py_error(py, e))?;
        let hist = py.detach(|| response::simulate(&study, &probes, &opts)).map_err(|error| {
            py_error(py, auxblade::front::response::ResponseProblem::Solve { set: study.set.name.clone(), error }.into())
        })?;
        notices.extend(hist.warnings.iter().map(|w| Notice::Response { set: study.set.name.clone(), warning: w.clone() }));
        let d = PyDict::new(py);
        d.set_item("t", PyArray1::from_slice(py, &hist.t))?;
        for (p, v) in probes.iter().zip(&hist.probes) {
            d.set_item(&p.name, PyArray1::from_slice(py, v))?;
        }
        d.set_item("q", matrix(py, &hist.q, n)?)?;
        d.set_item("v", matrix(py, &hist.v, n)?)?;
        d.set_item("lambda", matrix(py, &hist.lambda, study.system.n_lambda())?)?;
        d.set_item("energy", PyArray1::from_slice(py, &hist.energy))?;
        d.set_item("dt", hist.dt)?;
        d.set_item("max_residual", hist.max_residual)?;
        d.set_item("warnings", notices.iter().map(notice).collect::<Vec<_>>())?;
        Ok(d)
    }

    /// The steady harmonic response: at forcing frequencies `omega` (rad/s),
    /// or at harmonics k = `harmonics` of the rotor speed (periodic loads in
    /// Ωt). Complex amplitudes of every probe and multiplier.
    #[pyo3(signature = (omega=None, harmonics=None, probes=Vec::new(), **params))]
    fn respond<'py>(
        &self,
        py: Python<'py>,
        omega: Option<Vec<f64>>,
        harmonics: Option<Vec<usize>>,
        probes: Vec<String>,
        params: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let study = self.with(py, params)?;
        let probes = self.probes(py, &study, &probes)?;
        let request = match (omega, harmonics) {
            (Some(w), None) => RespondRequest::Omega(w),
            (None, Some(ks)) => RespondRequest::Harmonics(ks),
            _ => return Err(plain_error(py, &study.set.name, "give omega= or harmonics=, one of them")),
        };
        let (results, notices) = py.detach(|| request.run(&study)).map_err(|e| py_error(py, e))?;
        let warnings: Vec<String> = notices.iter().map(notice).collect();
        let d = PyDict::new(py);
        d.set_item("omega", PyArray1::from_vec(py, results.iter().map(|h| h.omega).collect::<Vec<_>>()))?;
        if results.iter().any(|h| h.k.is_some()) {
            d.set_item("k", results.iter().map(|h| h.k.unwrap_or(0)).collect::<Vec<_>>())?;
        }
        // The probes and multipliers as the command line writes them.
        for (name, v) in response::harmonic::columns(&study, &probes, &results) {
            d.set_item(name, PyArray1::from_vec(py, v))?;
        }
        let n = study.model.n();
        let q: Vec<Vec<Complex64>> = results.iter().map(|h| h.q.clone()).collect();
        d.set_item("q", matrix(py, &q, n)?)?;
        let l: Vec<Vec<Complex64>> = results.iter().map(|h| h.lambda.clone()).collect();
        d.set_item("lambda", matrix(py, &l, study.system.n_lambda())?)?;
        d.set_item("warnings", warnings)?;
        Ok(d)
    }
}

impl Model {
    fn probes(&self, py: Python<'_>, study: &Study, texts: &[String]) -> PyResult<Vec<Probe>> {
        texts.iter().map(|t| Probe::new(study, t).map_err(|e| plain_error(py, &format!("probe `{t}`"), e.to_string()))).collect()
    }
}

/// Rows of equal length `n` as a 2-D array.
fn matrix<'py, T: numpy::Element + Copy>(py: Python<'py>, rows: &[Vec<T>], n: usize) -> PyResult<Bound<'py, PyArray2<T>>> {
    let flat: Vec<T> = rows.iter().flat_map(|r| r.iter().copied()).collect();
    PyArray1::from_vec(py, flat).reshape([rows.len(), n])
}

/// The columns of a sweep as they are filled: the axes', then those of
/// [`auxblade::sweep::table::columns`], each as one array.
struct SweepColumns {
    values: Vec<Vec<f64>>,
    kinds: bool,
    cells: Vec<Filled>,
    points: usize,
}

/// One table column being filled: whole numbers (−1 for an untracked
/// row), numbers (NaN where missing), or names as codes into their
/// distinct values.
enum Filled {
    Int(Vec<i64>),
    Flag(Vec<bool>),
    Num(Vec<f64>),
    Name(Vec<u8>, Vec<&'static str>),
}

impl Filled {
    /// An empty column of cells of `kind`.
    fn of(kind: auxblade::sweep::table::CellKind) -> Filled {
        use auxblade::sweep::table::CellKind;
        match kind {
            CellKind::Index | CellKind::Track => Filled::Int(Vec::new()),
            CellKind::Num | CellKind::Maybe => Filled::Num(Vec::new()),
            CellKind::Name => Filled::Name(Vec::new(), Vec::new()),
            CellKind::Flag => Filled::Flag(Vec::new()),
        }
    }

    /// Append one cell (a column's cells are all of its kind).
    fn push(&mut self, cell: auxblade::sweep::table::Cell) {
        use auxblade::sweep::table::Cell;
        match (self, cell) {
            (Filled::Int(v), Cell::Index(i)) => v.push(i as i64),
            (Filled::Int(v), Cell::Track(t)) => v.push(t.map_or(-1, |t| t as i64)),
            (Filled::Num(v), Cell::Num(x)) => v.push(x),
            (Filled::Num(v), Cell::Maybe(x)) => v.push(x.unwrap_or(f64::NAN)),
            (Filled::Flag(v), Cell::Flag(b)) => v.push(b),
            (Filled::Name(v, names), Cell::Name(n)) => {
                let code = names.iter().position(|m| *m == n).unwrap_or_else(|| {
                    names.push(n);
                    names.len() - 1
                });
                v.push(code as u8);
            }
            _ => {}
        }
    }

    /// The column as `d[name]`: an array, names as codes into the values
    /// given in `names[name]` (or, with `names` None, as strings).
    fn set<'py>(self, py: Python<'py>, d: &Bound<'py, PyDict>, name: &str, names: Option<&Bound<'py, PyDict>>) -> PyResult<()> {
        match self {
            Filled::Int(v) => d.set_item(name, PyArray1::from_vec(py, v)),
            Filled::Num(v) => d.set_item(name, PyArray1::from_vec(py, v)),
            Filled::Flag(v) => d.set_item(name, PyArray1::from_vec(py, v)),
            Filled::Name(v, values) => match names {
                Some(names) => {
                    d.set_item(name, PyArray1::from_vec(py, v))?;
                    names.set_item(name, values)
                }
                None => d.set_item(name, v.iter().map(|&c| values[c as usize]).collect::<Vec<_>>()),
            },
        }
    }
}

impl SweepColumns {
    fn new(n_axes: usize, kinds: bool) -> SweepColumns {
        let cells = auxblade::sweep::table::columns(kinds).map(|c| Filled::of(c.kind)).collect();
        SweepColumns { values: vec![Vec::new(); n_axes], kinds, cells, points: 0 }
    }

    /// The rows of one point, as the CSV's.
    fn push(&mut self, r: &auxblade::sweep::PointResult, units: &[auxblade::sweep::AxisUnit], first_point: usize) {
        use auxblade::sweep::table::{columns, Row};
        self.points += 1;
        for k in 0..r.modes.len() {
            for ((col, v), u) in self.values.iter_mut().zip(&r.values).zip(units) {
                col.push(u.show(*v));
            }
            let row = Row { result: r, k, first_point };
            for (filled, c) in self.cells.iter_mut().zip(columns(self.kinds)) {
                filled.push((c.cell)(&row));
            }
        }
    }

    fn into_dict<'py>(self, py: Python<'py>, axis_columns: &[String], first_point: usize) -> PyResult<Bound<'py, PyDict>> {
        use auxblade::sweep::table::columns;
        let d = PyDict::new(py);
        for (name, v) in axis_columns.iter().zip(self.values) {
            d.set_item(name, PyArray1::from_vec(py, v))?;
        }
        // Names as codes and their values: the Python side makes the
        // string arrays (`SweepResult._from_raw`).
        let names = PyDict::new(py);
        for (filled, c) in self.cells.into_iter().zip(columns(self.kinds)) {
            filled.set(py, &d, c.name, Some(&names))?;
        }
        d.set_item("__names__", names)?;
        d.set_item("__points__", self.points)?;
        d.set_item("__first_point__", first_point)?;
        Ok(d)
    }
}

/// Track ids of shards of one sweep, in shard order, renumbered as
/// `auxblade merge` does ([`auxblade::sweep::table::TrackOffsets`]): −1
/// (untracked) stays.
#[pyfunction]
fn renumber_tracks(shards: Vec<Vec<i64>>) -> Vec<Vec<i64>> {
    let mut t = auxblade::sweep::table::TrackOffsets::default();
    shards
        .into_iter()
        .map(|ids| {
            let out = ids.into_iter().map(|i| if i > 0 { t.map(i as usize) as i64 } else { i }).collect();
            t.next_shard();
            out
        })
        .collect()
}

/// The modes of one solve, listed as the command line lists them (blade
/// modes, plus artefact roots when the model shows them), sorted by
/// frequency. Arrays are made on access.
#[pyclass(frozen, module = "auxblade")]
struct Modes {
    study: Arc<Study>,
    listed: Vec<modal::Mode>,
    method: Method,
    warnings: Vec<String>,
}

impl Modes {
    fn new(study: Arc<Study>, sol: Solution, show_artefacts: bool, mut notices: Vec<Notice>) -> Modes {
        notices.extend(sol.warnings.iter().cloned().map(Notice::Solve));
        let mut warnings: Vec<String> = notices.iter().map(notice).collect();
        warnings.extend(auxblade::front::modes::hidden_artefacts(&sol.modes, show_artefacts).as_ref().map(notice));
        let listed = sol.modes.into_iter().filter(|m| auxblade::front::modes::is_listed(m, show_artefacts)).collect();
        Modes { study, listed, method: sol.method, warnings }
    }

    fn column<'py>(&self, py: Python<'py>, f: impl Fn(&modal::Mode) -> f64) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.listed.iter().map(f).collect())
    }
}

#[pymethods]
impl Modes {
    fn __len__(&self) -> usize {
        self.listed.len()
    }

    fn __repr__(&self) -> String {
        let f: Vec<String> = self.listed.iter().take(6).map(|m| auxblade_grammar::diag::fmt_g(m.frequency_hz)).collect();
        format!("<auxblade.Modes: {} modes, {} Hz{}>", self.listed.len(), f.join(", "), if self.listed.len() > 6 { ", …" } else { "" })
    }

    /// s = Re + i·Im (1/s), complex128.
    #[getter]
    fn eigenvalues<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<Complex64>> {
        PyArray1::from_vec(py, self.listed.iter().map(|m| Complex64::new(m.eigenvalue[0], m.eigenvalue[1])).collect())
    }
    #[getter]
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.frequency_hz)
    }
    #[getter]
    fn frequency_rad_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.frequency_rad_s)
    }
    /// frequency / Ω; NaN at Ω = 0.
    #[getter]
    fn per_rev<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.per_rev.unwrap_or(f64::NAN))
    }
    #[getter]
    fn damping_ratio<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.damping_ratio)
    }
    /// Relative residual of each mode on the unscaled pencil.
    #[getter]
    fn residual<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |m| m.residual)
    }
    /// `lag`, `flap` or `torsion`: the family with most kinetic energy.
    #[getter]
    fn dominant(&self) -> Vec<&'static str> {
        self.listed.iter().map(|m| m.dominant.name()).collect()
    }
    /// `blade` or `artefact`.
    #[getter]
    fn kind(&self) -> Vec<&'static str> {
        self.listed.iter().map(|m| m.kind.name()).collect()
    }
    #[getter]
    fn stable<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_vec(py, self.listed.iter().map(|m| m.stable).collect())
    }
    /// Kinetic-energy fractions (modes × 3: lag, flap, torsion).
    #[getter]
    fn fractions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = self.listed.iter().map(|m| m.blade_fractions().to_vec()).collect();
        matrix(py, &rows, 3)
    }
    /// Eigenvectors q (modes × N), largest component 1.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
        let rows: Vec<Vec<Complex64>> = self.listed.iter().map(|m| m.q.clone()).collect();
        matrix(py, &rows, self.study.model.n())
    }
    /// Multipliers λ, the constraint reactions (modes × rows), same scaling.
    #[getter]
    fn reactions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
        let rows: Vec<Vec<Complex64>> = self.listed.iter().map(|m| m.lambda.clone()).collect();
        matrix(py, &rows, self.study.system.n_lambda())
    }
    /// The eigen method used (`null-space`, `reduced`, `pencil`).
    #[getter]
    fn method(&self) -> String {
        self.method.name().to_string()
    }
    /// The warnings and notes of this solve, one line each (`warning: …`,
    /// `note: …`), as `auxblade modes` prints them for the same inputs and
    /// values: those of reading the inputs, of the assembled study, of the
    /// solve, and the artefact roots not listed.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
    /// The rotor speed (rpm) of this solve.
    #[getter]
    fn rotor_speed_rpm(&self) -> f64 {
        self.study.blade.rotor_speed_rpm
    }

    /// The columns of the command line's modes CSV
    /// ([`auxblade::front::modes::MODES_TABLE`]) as arrays; `error_estimate`
    /// is NaN (`Model.error_estimates` gives them).
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        use auxblade::front::modes::{mode_columns, ModeRow};
        let kinds = self.listed.iter().any(|m| m.kind != modal::Kind::Blade);
        let mut cols: Vec<Filled> = mode_columns(kinds).map(|c| Filled::of(c.kind)).collect();
        for (k, mode) in self.listed.iter().enumerate() {
            let row = ModeRow { mode, k, estimate: None };
            for (filled, c) in cols.iter_mut().zip(mode_columns(kinds)) {
                filled.push((c.cell)(&row));
            }
        }
        let d = PyDict::new(py);
        for (filled, c) in cols.into_iter().zip(mode_columns(kinds)) {
            filled.set(py, &d, c.name, None)?;
        }
        Ok(d)
    }

    /// [`Self::table`] as a `pandas.DataFrame` (needs pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pd = py.import("pandas")?;
        pd.getattr("DataFrame")?.call1((self.table(py)?,))
    }

    /// The modes in plain Python types (lists of floats, complex numbers
    /// and strings), for JSON or any consumer without numpy.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let m = &self.listed;
        d.set_item("eigenvalues", m.iter().map(|m| Complex64::new(m.eigenvalue[0], m.eigenvalue[1])).collect::<Vec<_>>())?;
        d.set_item("frequency_hz", m.iter().map(|m| m.frequency_hz).collect::<Vec<_>>())?;
        d.set_item("frequency_rad_s", m.iter().map(|m| m.frequency_rad_s).collect::<Vec<_>>())?;
        d.set_item("per_rev", m.iter().map(|m| m.per_rev).collect::<Vec<_>>())?;
        d.set_item("damping_ratio", m.iter().map(|m| m.damping_ratio).collect::<Vec<_>>())?;
        d.set_item("residual", m.iter().map(|m| m.residual).collect::<Vec<_>>())?;
        d.set_item("dominant", self.dominant())?;
        d.set_item("kind", self.kind())?;
        d.set_item("stable", m.iter().map(|m| m.stable).collect::<Vec<_>>())?;
        d.set_item("fractions", m.iter().map(|m| m.blade_fractions().to_vec()).collect::<Vec<_>>())?;
        d.set_item("q", m.iter().map(|m| m.q.clone()).collect::<Vec<_>>())?;
        d.set_item("reactions", m.iter().map(|m| m.lambda.clone()).collect::<Vec<_>>())?;
        d.set_item("method", self.method())?;
        d.set_item("rotor_speed_rpm", self.rotor_speed_rpm())?;
        Ok(d)
    }
}

/// The block of the `n` values of the outermost axis `axis` that shard
/// `index` of `count` holds ([`auxblade::sweep::checked_shard_range`], the
/// split and checks `sweep --shard` uses).
#[pyfunction]
fn shard_range(py: Python<'_>, n: usize, index: usize, count: usize, axis: &str) -> PyResult<(usize, usize)> {
    auxblade::sweep::checked_shard_range(n, index, count, axis)
        .map(|r| (r.start, r.end))
        .map_err(|e| plain_error(py, "shard", format!("shard {index}/{count}: {e}")))
}

#[pymodule]
fn _auxblade(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Model>()?;
    m.add_class::<Modes>()?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add_function(wrap_pyfunction!(shard_range, m)?)?;
    m.add_function(wrap_pyfunction!(renumber_tracks, m)?)?;
    m.add("FAMILIES", (modal::Family::Lag.name(), modal::Family::Flap.name(), modal::Family::Torsion.name()))?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
