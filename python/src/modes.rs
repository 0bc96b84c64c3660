//! `Modes`: the listed modes of one solve and their notices
//! ([`auxblade::front::modes`] lists them), as numpy arrays made on
//! access, the modes table and plain Python types.

use crate::arrays::{matrix, Table};
use crate::error::shown;
use auxblade::front::modes::{hidden_artefacts, is_listed, mode_columns, ModeRow};
use auxblade::front::Notice;
use auxblade::modal::{Kind, Method, Mode, Solution};
use auxblade::rotor::PatternShare;
use auxblade::Study;
use num_complex::Complex64;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// The modes of one solve, listed as the command line lists them (blade
/// modes, plus artefact roots when the model shows them), sorted by
/// frequency. Arrays are made on access.
#[pyclass(frozen, module = "auxblade")]
pub(crate) struct Modes {
    pub(crate) study: Arc<Study>,
    pub(crate) listed: Vec<Mode>,
    method: Method,
    warnings: Vec<String>,
    /// The solved q's and λ's lengths: the blade's, or a rotor's.
    n: usize,
    n_lambda: usize,
    /// A rotor's listed modes' multiblade patterns (empty for a blade).
    patterns: Vec<Option<PatternShare>>,
}

impl Modes {
    /// The listed modes of `sol`, after `notices` those of the solve and
    /// the artefact roots not listed.
    pub(crate) fn new(study: Arc<Study>, sol: Solution, show_artefacts: bool, mut notices: Vec<Notice>) -> Modes {
        notices.extend(sol.warnings.iter().cloned().map(Notice::Solve));
        notices.extend(hidden_artefacts(&sol.modes, show_artefacts));
        let listed = sol.modes.into_iter().filter(|m| is_listed(m, show_artefacts)).collect();
        let (n, n_lambda) = (study.model.n(), study.system.n_lambda());
        Modes { study, listed, method: sol.method, warnings: shown(&notices), n, n_lambda, patterns: Vec::new() }
    }

    /// These modes as `rotor`'s (solved over its coordinates, q and λ of
    /// its lengths), each with its multiblade pattern.
    pub(crate) fn on_rotor(mut self, rotor: &auxblade::rotor::Rotor) -> Modes {
        self.n = rotor.n();
        self.n_lambda = self.listed.first().map_or(0, |m| m.lambda.len());
        self.patterns = self.listed.iter().map(|m| rotor.pattern(m)).collect();
        self
    }

    /// One value per listed mode.
    fn values<T>(&self, f: impl Fn(&Mode) -> T) -> Vec<T> {
        self.listed.iter().map(f).collect()
    }

    fn column<'py>(&self, py: Python<'py>, f: impl Fn(&Mode) -> f64) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.values(f))
    }
}

/// s = Re + i·Im of a mode.
fn eigenvalue(m: &Mode) -> Complex64 {
    Complex64::new(m.eigenvalue[0], m.eigenvalue[1])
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
        PyArray1::from_vec(py, self.values(eigenvalue))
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
        self.values(|m| m.dominant.name())
    }
    /// `blade` or `artefact`.
    #[getter]
    fn kind(&self) -> Vec<&'static str> {
        self.values(|m| m.kind.name())
    }
    #[getter]
    fn stable<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_vec(py, self.values(|m| m.stable))
    }
    /// Kinetic-energy fractions (modes × 3: lag, flap, torsion).
    #[getter]
    fn fractions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix(py, self.listed.iter().map(Mode::blade_fractions), 3)
    }
    /// Eigenvectors q (modes × N), largest component 1.
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
        matrix(py, self.listed.iter().map(|m| &m.q), self.n)
    }
    /// Multipliers λ, the constraint reactions (modes × rows), same scaling.
    #[getter]
    fn reactions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
        matrix(py, self.listed.iter().map(|m| &m.lambda), self.n_lambda)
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
        let kinds = self.listed.iter().any(|m| m.kind != Kind::Blade);
        let mut t = Table::new(mode_columns(kinds, &self.listed).map(|c| c.kind));
        for (k, mode) in self.listed.iter().enumerate() {
            let row = ModeRow { mode, k, estimate: None, pattern: self.patterns.get(k).copied().flatten() };
            t.push(mode_columns(kinds, &self.listed).map(|c| (c.cell)(&row)));
        }
        let d = PyDict::new(py);
        t.set_into(py, &d, mode_columns(kinds, &self.listed).map(|c| c.name), None)?;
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
        d.set_item("eigenvalues", self.values(eigenvalue))?;
        d.set_item("frequency_hz", self.values(|m| m.frequency_hz))?;
        d.set_item("frequency_rad_s", self.values(|m| m.frequency_rad_s))?;
        d.set_item("per_rev", self.values(|m| m.per_rev))?;
        d.set_item("damping_ratio", self.values(|m| m.damping_ratio))?;
        d.set_item("residual", self.values(|m| m.residual))?;
        d.set_item("dominant", self.dominant())?;
        d.set_item("kind", self.kind())?;
        d.set_item("stable", self.values(|m| m.stable))?;
        d.set_item("fractions", self.values(Mode::blade_fractions))?;
        d.set_item("q", self.values(|m| m.q.clone()))?;
        d.set_item("reactions", self.values(|m| m.lambda.clone()))?;
        d.set_item("method", self.method())?;
        d.set_item("rotor_speed_rpm", self.rotor_speed_rpm())?;
        Ok(d)
    }
}
