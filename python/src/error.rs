//! Errors and notices as Python shows them: [`Keywords`], the library's
//! [`Dialect`] in keyword arguments; `InputError` with its located
//! diagnostics; and [`py_error`], the one conversion of [`auxblade::Error`]
//! to a Python exception.

use auxblade::constraints::ConstraintSet;
use auxblade::front::{Dialect, Entry, Notice, Opt};
use auxblade::modal::EigenError;
use auxblade::study::StudyError;
use auxblade::Error;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

pyo3::create_exception!(
    _auxblade,
    InputError,
    pyo3::exceptions::PyValueError,
    "Bad input: a blade file, conditions or parameters that cannot be used. `.diagnostics` lists (file, line, col, message), line and col 1-based (0 when there is no location)."
);

/// One located problem: (file, line, col, message).
type Diag = (String, u32, u32, String);

/// An `InputError` with its message (one `file:line:col: message` line
/// per diagnostic) and `.diagnostics`.
pub(crate) fn input_error(py: Python<'_>, diags: Vec<Diag>) -> PyErr {
    let text: Vec<String> =
        diags.iter().map(|(f, l, c, m)| if *l == 0 { format!("{f}: {m}") } else { format!("{f}:{l}:{c}: {m}") }).collect();
    let err = InputError::new_err(text.join("\n"));
    let _ = err.value(py).setattr("diagnostics", diags);
    err
}

/// A problem with no place in a file.
pub(crate) fn plain_error(py: Python<'_>, file: &str, message: impl Into<String>) -> PyErr {
    input_error(py, vec![(file.to_string(), 0, 0, message.into())])
}

/// Python's names for the library's options: keyword arguments.
pub(crate) struct Keywords;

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
            Opt::RhoInf => "rho_inf",
            Opt::Probe => return value.map_or("probes".into(), |v| format!("probes=['{v}']")),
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

/// Notices as Python shows them, one line each: `warning: …` or
/// `note: …`, the command line's line with Python's names for options.
pub(crate) fn shown<'a>(notices: impl IntoIterator<Item = &'a Notice>) -> Vec<String> {
    notices.into_iter().map(|n| format!("{}: {}", n.level().name(), n.describe(&Keywords))).collect()
}

/// The library's error as a Python exception: `InputError` with its
/// located diagnostics, or `RuntimeError` for a solve that did not
/// converge.
pub(crate) fn py_error(py: Python<'_>, e: Error) -> PyErr {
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
        Error::Study { name, error, at: Some(at), .. } => match *error {
            StudyError::Assemble(a) => {
                let (l, c) = a.origin().map_or((0, 0), |o| (o.line as u32, o.col as u32));
                input_error(py, vec![(name, l, c, format!("{at}: {}", a.message()))])
            }
            error => plain_error(py, &name, format!("{at}: {error}")),
        },
        Error::Study { name, error, dependent, .. } => match *error {
            StudyError::Assemble(a) => {
                let (l, c) = a.origin().map_or((0, 0), |o| (o.line as u32, o.col as u32));
                input_error(py, vec![(name, l, c, a.message())])
            }
            StudyError::Eigen { error: EigenError::DependentRows { rank, rows, .. }, .. } => {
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
            StudyError::Eigen { error: EigenError::NoConvergence, .. } => {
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
                (Error::Probe { .. } | Error::Response { problem: auxblade::front::response::ResponseProblem::ProbeTwice { .. } }, _) => {
                    "probes".into()
                }
                (_, true) => "input".into(),
                (_, false) => file,
            };
            input_error(py, vec![(file, l, c, e.describe(&Keywords))])
        }
    }
}

/// A [`StudyError`] of `set`, located at the condition it names.
pub(crate) fn study_error(py: Python<'_>, set: &ConstraintSet, e: StudyError) -> PyErr {
    py_error(py, auxblade::front::problem::study_error(set, e))
}
