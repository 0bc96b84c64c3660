//! The loader every command uses: command-line arguments → the library's
//! [`auxblade::front::Problem`], loaded, with its notices printed
//! and its errors rendered once ([`render`]), in the command line's terms
//! ([`Flags`]).

use crate::args::{MethodArg, ProblemArgs};
use crate::diagnostics;
use crate::error::CliError;
use crate::output::Inputs;
use auxblade::constraints::{AssembleError, BindError};
use auxblade::front;
use auxblade::front::problem::{self, BladeSource, Conditions, LoadedBlade, Override, Problem, ValueUnit, ROTOR_SPEED};
use auxblade::front::response::ResponseProblem;
use auxblade::front::{Dialect, Entry, Loaded, Notice, Opt, Start};
use auxblade::modal::Solution;
use auxblade::modal::{self, Method};
use auxblade::model::io::detect;
use auxblade::response::{ProbeError, ResponseError};
use auxblade::study::{Study, StudyError};
use auxblade::Error;
use auxblade_grammar::Code;
use std::fmt::Write as _;
use std::path::Path;

/// The command line's names for the library's options.
pub struct Flags;

impl Dialect for Flags {
    fn option(&self, o: Opt, value: Option<&str>) -> String {
        let flag = match o {
            Opt::Aux => "--aux",
            Opt::Set => "--set",
            Opt::Ignore => "--ignore",
            Opt::Linearize => "--linearize",
            Opt::Coordinates => "--coordinates",
            Opt::Tol => "--tol",
            Opt::Count => "--count",
            Opt::ShowArtefacts => "--show-artefacts",
            Opt::Method => "--method",
            Opt::Mode => "--mode",
            Opt::Vary => "--vary",
            Opt::Shard => "--shard",
            Opt::Omega => "--omega",
            Opt::Harmonics => "--harmonics",
            Opt::TEnd => "--t-end",
            Opt::Dt => "--dt",
            Opt::Every => "--every",
            Opt::Initial => "--initial",
            Opt::RhoInf => "--rho-inf",
            Opt::Probe => "--probe",
        };
        match value {
            Some(v) => format!("{flag} {v}"),
            None => flag.to_string(),
        }
    }

    fn entry(&self, e: Entry) -> String {
        match e {
            Entry::Simulate => "`auxblade simulate`".into(),
        }
    }
}

/// `--coordinates auto` on a rotor of `set`, whose request (`what`: "a
/// rotor's run takes", "a rotor's shapes take") keeps its blade's count.
pub fn rotor_auto(set: &str, what: &str) -> CliError {
    user(format!("error: {set}: `--coordinates auto` refines a blade's series; {what} the count its blade has (give `--coordinates N`)"))
}

/// Bad input, already rendered (exit code 1).
pub fn user(s: impl Into<String>) -> CliError {
    CliError::User(s.into())
}

/// Read a text file named on the command line.
pub fn read(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|e| user(format!("error: cannot read `{}`: {e}", path.display())))
}

/// Print notices to stderr, one line each (`warning: …`, `note: …`).
pub fn print_notices(notices: &[Notice]) {
    for n in notices {
        eprintln!("{}: {}", n.level().name(), n.describe(&Flags));
    }
}

/// Diagnostics rendered at most this many per file (each rendering copies
/// and scans the source: tens of thousands of them would take minutes).
const MAX_RENDERED: usize = 50;

/// Render the first 50 diagnostics, and count the rest.
pub fn render_diagnostics(name: &str, src: &str, ds: &[auxblade_grammar::Diagnostic]) -> String {
    let mut out: String = ds.iter().take(MAX_RENDERED).map(|d| diagnostics::render(name, src, d)).collect();
    if ds.len() > MAX_RENDERED {
        let _ = writeln!(out, "error: {name}: {} more error(s) not shown ({} in all)", ds.len() - MAX_RENDERED, ds.len());
    }
    out
}

/// The library's error as the command line shows it: located diagnostics
/// rendered with miette, hints in [`Flags`]' terms.
pub fn render(e: Error) -> CliError {
    match e {
        Error::Read { path, message } => user(format!("error: cannot read `{}`: {message}", path.display())),
        Error::Blade { path, error: e } => {
            let file = e.file.clone().map_or_else(|| path.clone(), |b| *b);
            if e.line == 0 {
                return user(format!("error: {}: {}", file.display(), e.message));
            }
            let src = std::fs::read(&file)
                .map(|b| String::from_utf8(b).unwrap_or_else(|e| e.into_bytes().iter().map(|&b| b as char).collect()))
                .unwrap_or_default();
            let span = e.span.clone().map(|r| (r.start, r.end)).unwrap_or((0, 0));
            // The renderer adds FILE:LINE:COL and the hint itself.
            let msg = if e.key.is_empty() { e.message.to_string() } else { format!("key `{}`: {}", e.key, e.message) };
            // The code is the format's: the given file's, when the error
            // is in a file it names.
            let format = detect(&std::fs::read_to_string(&path).unwrap_or_default());
            let hint = problem::blade_hint(&e, &Flags);
            user(diagnostics::render_at(&file.display().to_string(), &src, format, span, &msg, "here", hint.as_deref()))
        }
        Error::Conditions { name, text, diagnostics } => user(render_diagnostics(&name, &text, &diagnostics.0)),
        Error::Probe { text, error: ProbeError::Syntax { diagnostics, .. } } => user(render_diagnostics("--probe", &text, &diagnostics.0)),
        Error::Study { name, text, error, dependent, at } => study_error(&name, &text, *error, &dependent, at.as_deref()),
        Error::Rotor { name, text, error, origin: Some(o), at } => user(diagnostics::render_at(
            &name,
            &text,
            Code::Rotor,
            o.span,
            &at.map_or_else(|| error.to_string(), |a| format!("{a}: {error}")),
            "here",
            Some("docs/rotor.md says what a rotor holds"),
        )),
        e => user(format!("error: {}", e.describe(&Flags))),
    }
}

/// A [`StudyError`] of the conditions `name` (text `source`).
fn study_error(name: &str, source: &str, e: StudyError, dependent: &[auxblade::constraints::Origin], at: Option<&str>) -> CliError {
    match (e, at) {
        (StudyError::Assemble(e), at) => assemble_error_at(name, source, e, at),
        (e, Some(at)) => user(format!("error: {name}: {at}: {e}")),
        (StudyError::Bind(e), None) => bind_error(name, &e),
        (StudyError::Eigen { error: modal::EigenError::DependentRows { rank, rows, .. }, .. }, None) => {
            let conds: Vec<String> = dependent.iter().map(|o| format!("  {name}:{}:{}: {}", o.line, o.col, o.text)).collect();
            user(format!(
                "error: the conditions are linearly dependent (rank {rank} of {rows} rows, tolerance 1e-10 relative):\n{}\nhelp: remove or change one of them",
                conds.join("\n")
            ))
        }
        (StudyError::Eigen { error: error @ modal::EigenError::NoConvergence, .. }, None) => CliError::Internal(error.to_string()),
        (e, None) => user(format!("error: {name}: {e}")),
    }
}

/// A binding error in the command line's terms (`--set`).
fn bind_error(name: &str, e: &BindError) -> CliError {
    match e {
        BindError::UnknownParam { name: p, .. } => user(format!("error: {name}: `--set {p}`: {e}")),
        BindError::Missing { name: p, line } => {
            user(format!("error: {name}: parameter `{p}` (line {line}) has no value: give it a default or bind it with `--set {p}=VALUE`"))
        }
        BindError::NonFinite { .. } => user(format!("error: {name}: {e}")),
    }
}

/// An assembly error as a located diagnostic (file, line, the condition
/// underlined, the help); `at` says where in a sweep it happened
/// (`point 3 (d3 = 90 deg)`).
pub fn assemble_error_at(name: &str, source: &str, e: AssembleError, at: Option<&str>) -> CliError {
    let code = match e {
        AssembleError::StationOutside { .. } => Code::BadStation,
        AssembleError::Basis { .. } => Code::DerivativeOrder,
        AssembleError::NoAxialField { .. } => Code::NoAxialField,
        AssembleError::JointStation { .. } | AssembleError::JointTwice { .. } | AssembleError::JointsNotInModel { .. } => Code::BadJoint,
        AssembleError::Ambiguous { .. } | AssembleError::NoJoint { .. } => Code::AmbiguousAtJoint,
        _ => Code::NonFinite,
    };
    let message = match at {
        Some(at) => format!("{at}: {}", e.message()),
        None => e.message(),
    };
    match e.origin() {
        Some(o) => user(diagnostics::render_at(name, source, code, o.span, &message, "this condition", e.help())),
        None => user(match at {
            Some(at) => format!("error: {name}: {at}: {e}"),
            None => format!("error: {name}: {e}"),
        }),
    }
}

/// Parse `NAME=VALUE[unit]` (the value may be any constant expression of the
/// language, such as `45deg` or `2*pi`) to the name and its SI value.
pub fn parse_set(s: &str) -> Result<(String, f64), CliError> {
    let (name, value) = s.split_once('=').ok_or_else(|| user(format!("error: `--set {s}`: expected NAME=VALUE, e.g. `--set d3=45deg`")))?;
    let name = name.trim();
    let e = auxblade_grammar::parse_expr(value.trim()).map_err(|ds| {
        user(format!(
            "error: `--set {s}`: `{}` is not a value: {} (units: deg, rad)",
            value.trim(),
            ds.0.first().map(|d| d.message.clone()).unwrap_or_default()
        ))
    })?;
    let prog = auxblade_grammar::compile(&format!("param __v = {e}"))
        .map_err(|ds| user(format!("error: `--set {s}`: {}", ds.0.first().map(|d| d.message.clone()).unwrap_or_default())))?;
    match prog.params.first().and_then(|p| p.default) {
        Some(v) => Ok((name.to_string(), v)),
        None => Err(user(format!("error: `--set {s}`: not a constant value"))),
    }
}

/// The unit written in a `--set` value (`45deg`, `0.5 rad`), if any.
pub fn written_unit(value: &str) -> Option<auxblade::constraints::Unit> {
    fn walk(e: &auxblade_grammar::ast::Expr) -> Option<auxblade::constraints::Unit> {
        use auxblade_grammar::ast::ExprKind;
        match &e.kind {
            ExprKind::Number { unit, .. } => *unit,
            ExprKind::Neg(inner) => walk(inner),
            ExprKind::Binary { lhs, rhs, .. } => walk(lhs).or_else(|| walk(rhs)),
            ExprKind::Call { args, .. } => args.iter().find_map(walk),
            _ => None,
        }
    }
    auxblade_grammar::parse_expr(value.trim()).ok().as_ref().and_then(walk)
}

/// One `--set NAME=VALUE` as an override: a bare value is in the
/// parameter's declared unit, a value with a unit is SI; the rotor speed
/// takes rpm (`150`, `150rpm`) and no angle unit.
fn override_of(s: &str) -> Result<Override, CliError> {
    let value = s.split_once('=').map_or("", |(_, v)| v).trim();
    if s.split_once('=').is_some_and(|(n, _)| n.trim() == ROTOR_SPEED) {
        let bare = value.strip_suffix("rpm").unwrap_or(value).trim();
        if written_unit(bare).is_some() {
            return Err(user(format!("error: `--set {s}`: the rotor speed takes rpm, not an angle unit")));
        }
        let (_, rpm) = parse_set(&format!("{ROTOR_SPEED}={bare}"))?;
        return Ok(Override { name: ROTOR_SPEED.into(), value: rpm, unit: ValueUnit::Declared, text: s.to_string() });
    }
    let (name, v) = parse_set(s)?;
    let unit = if written_unit(value).is_some() { ValueUnit::Si } else { ValueUnit::Declared };
    Ok(Override { name, value: v, unit, text: s.to_string() })
}

/// The problem the arguments describe; `solves_nonlinear` for `simulate`.
pub fn problem(a: &ProblemArgs, solves_nonlinear: bool) -> Result<Problem, CliError> {
    // The rotor speed is applied once, from its last `--set`.
    let mut overrides = Vec::new();
    let mut rpm = None;
    for s in &a.set {
        let o = override_of(s)?;
        if o.name == ROTOR_SPEED {
            rpm = Some(o);
        } else {
            overrides.push(o);
        }
    }
    overrides.extend(rpm);
    Ok(Problem {
        blade: a.blade.clone().map_or(BladeSource::PaperSample, BladeSource::File),
        ignore: a.ignore.clone(),
        bmodes_compat: a.bmodes_compat,
        component: a.component.map(Into::into),
        conditions: a.aux.clone().map_or(Conditions::Implied, Conditions::File),
        overrides,
        linearize: a.linearize,
        solves_nonlinear,
        method: match a.method {
            MethodArg::Auto => Method::Auto,
            MethodArg::Pencil => Method::Pencil,
            MethodArg::NullSpace => Method::NullSpace,
            MethodArg::Reduced => Method::Reduced,
        },
        coordinates: None,
        solves_rotor: false,
    })
}

/// Load a problem, printing the notices of loading.
pub fn load_problem(p: &Problem) -> Result<Loaded, CliError> {
    let loaded = p.load().map_err(render)?;
    print_notices(&loaded.notices);
    Ok(loaded)
}

/// Load the problem the arguments describe (see [`problem()`]).
pub fn load(a: &ProblemArgs, solves_nonlinear: bool) -> Result<Loaded, CliError> {
    load_problem(&problem(a, solves_nonlinear)?)
}

/// Read a blade file of any format, or the built-in paper blade; prints
/// the reader's warnings and notes.
pub fn load_blade(path: Option<&Path>, read: &auxblade::model::io::ReadOptions) -> Result<LoadedBlade, CliError> {
    let source = path.map_or(BladeSource::PaperSample, |p| BladeSource::File(p.to_path_buf()));
    let b = problem::load_blade(&source, read).map_err(render)?;
    print_notices(&b.notices);
    Ok(b)
}

/// Solve a study, rendering its errors.
pub fn solve(study: &Study) -> Result<Solution, CliError> {
    front::modes::solve(study).map_err(render)
}

/// The modes a command lists and numbers: the blade's, plus the artefact
/// roots of damped natural conditions with `--show-artefacts`. Hidden
/// artefacts are named in a note on stderr.
pub fn listed_modes(a: &ProblemArgs, modes: &[modal::Mode]) -> Vec<modal::Mode> {
    if let Some(n) = front::modes::hidden_artefacts(modes, a.show_artefacts) {
        print_notices(&[n]);
    }
    modes.iter().filter(|m| front::modes::is_listed(m, a.show_artefacts)).cloned().collect()
}

/// A response's error, rendered.
pub fn response_error(study: &Study, error: ResponseError) -> CliError {
    render(ResponseProblem::Solve { set: study.set.name.clone(), error }.into())
}

/// Where a time response starts: `--initial mode=K,amplitude=A`, a file
/// of q(0) (and q̇(0)), or rest.
pub fn start(initial: Option<&str>, file: Option<&Path>, n: usize, inputs: &mut Inputs) -> Result<Start, CliError> {
    match (initial, file) {
        (Some(_), Some(_)) => Err(user("error: give --initial or --initial-file, not both")),
        (Some(text), None) => {
            let (k, amplitude) = crate::args::values::parse_initial_mode(text)?;
            Ok(Start::Mode { k, amplitude })
        }
        (None, Some(path)) => {
            let (q, v) = read_initial(path, n, inputs)?;
            Ok(Start::State { q, v })
        }
        (None, None) => Ok(Start::Rest),
    }
}

/// q(0) (and q̇(0)) from a file: N or 2N numbers, separated by commas,
/// spaces or newlines (`#` comments and a header line of names allowed).
pub fn read_initial(path: &Path, n: usize, inputs: &mut Inputs) -> Result<(Vec<f64>, Vec<f64>), CliError> {
    inputs.add(path);
    let text = std::fs::read_to_string(path).map_err(|e| user(format!("error: cannot read `{}`: {e}", path.display())))?;
    let mut vals = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        for tok in line.split([',', ' ', '\t', ';']).map(str::trim).filter(|t| !t.is_empty()) {
            match tok.parse::<f64>() {
                Ok(v) if v.is_finite() => vals.push(v),
                Ok(_) => return Err(user(format!("error: {}:{}: `{tok}` is not finite", path.display(), ln + 1))),
                Err(_) if ln == 0 && vals.is_empty() => {} // a header of names
                Err(_) => return Err(user(format!("error: {}:{}: `{tok}` is not a number", path.display(), ln + 1))),
            }
        }
    }
    match vals.len() {
        m if m == n => Ok((vals, vec![0.0; n])),
        m if m == 2 * n => Ok((vals[..n].to_vec(), vals[n..].to_vec())),
        m => Err(user(format!(
            "error: {}: {m} values; this problem has N = {n} coordinates: give q (N values) or q then q̇ (2N)",
            path.display()
        ))),
    }
}
