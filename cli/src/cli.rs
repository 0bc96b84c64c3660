//! The commands, each a thin layer over the library: loading a study,
//! rendering its errors and warnings, and `check`, `codegen`, `modes` and
//! `shapes` (`sweep` is in [`crate::sweep`], `paper` in [`crate::paper`]).
//! `main` only maps [`CliError`] to exit codes.

pub use crate::args::{Cli, Command, CoordinatesArg, Format, MethodArg, ProblemArgs, ShapeFormat};
use crate::diagnostics;
pub use crate::error::CliError;
use auxblade::constraints::{blade_values, AssembleError, BindError, ConditionKind, ConstraintSet};
use auxblade::modal::{self, Method, Options, Solution};
use auxblade::model::Blade;
use auxblade::study::{ErrorEstimates, Study, StudyError};
use auxblade_grammar::Code;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub(crate) fn user(s: impl Into<String>) -> CliError {
    CliError::User(s.into())
}

fn read(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|e| user(format!("error: cannot read `{}`: {e}", path.display())))
}

/// Load a blade file of any format, or the built-in paper blade; prints
/// the reader's warnings and notes to stderr.
pub fn load_blade(path: Option<&Path>, ignore: &[String]) -> Result<auxblade::model::readers::BladeInput, CliError> {
    use auxblade::model::readers::{read_blade, BladeFormat, BladeInput, ReadOptions};
    let Some(p) = path else {
        return Ok(BladeInput {
            blade: Blade::paper_sample(),
            format: BladeFormat::Toml,
            warnings: Vec::new(),
            notes: Vec::new(),
            root_conditions: None,
            sources: Vec::new(),
        });
    };
    let input = read_blade(p, &ReadOptions { ignore: ignore.to_vec() }).map_err(|e| {
        let file = e.file.clone().map_or_else(|| p.to_path_buf(), |b| *b);
        if e.line == 0 {
            return user(format!("error: {}: {}", file.display(), e.message));
        }
        let src = std::fs::read(&file)
            .map(|b| String::from_utf8(b).unwrap_or_else(|e| e.into_bytes().iter().map(|&b| b as char).collect()))
            .unwrap_or_default();
        let span = e.span.clone().map(|r| (r.start, r.end)).unwrap_or((0, 0));
        // The renderer adds FILE:LINE:COL and the hint itself.
        let msg = if e.key.is_empty() { e.message.clone() } else { format!("key `{}`: {}", e.key, e.message) };
        let code = match auxblade::model::readers::detect(&std::fs::read_to_string(p).unwrap_or_default()) {
            BladeFormat::Toml => Code::BladeFile,
            BladeFormat::BModes => Code::BladeBModes,
            BladeFormat::ElastoDyn | BladeFormat::ElastoDynBlade => Code::BladeElastoDyn,
        };
        user(diagnostics::render_at(&file.display().to_string(), &src, code, span, &msg, "here", e.hint.as_deref()))
    })?;
    for f in &input.sources {
        crate::output::register_input(f);
    }
    for w in &input.warnings {
        eprintln!("warning: {}: {w}", p.display());
    }
    for n in &input.notes {
        eprintln!("note: {}: {n}", p.display());
    }
    // An --ignore that matched nothing is a typo or a field of another
    // format: say so rather than accept it without a word.
    for name in ignore {
        let alias = match name.as_str() {
            "tc_offst" => "tension_centre_offset",
            "sc_offst" => "shear_centre_offset",
            n => n,
        };
        if !input.warnings.iter().any(|w| w.contains(&format!("--ignore {name}")) || w.contains(&format!("--ignore {alias}"))) {
            eprintln!(
                "warning: {}: `--ignore {name}` matched no refused field of this file (the names are those the refusals give, e.g. `precone`, `tc_offst`, `BldFlDmp`)",
                p.display()
            );
        }
    }
    Ok(input)
}

/// Diagnostics rendered at most this many per file (each rendering copies
/// and scans the source: tens of thousands of them would take minutes).
const MAX_RENDERED: usize = 50;

/// Render the first [`MAX_RENDERED`] diagnostics, and count the rest.
fn render_diagnostics(name: &str, src: &str, ds: &[auxblade_grammar::Diagnostic]) -> String {
    let mut out: String = ds.iter().take(MAX_RENDERED).map(|d| diagnostics::render(name, src, d)).collect();
    if ds.len() > MAX_RENDERED {
        let _ = writeln!(out, "error: {name}: {} more error(s) not shown ({} in all)", ds.len() - MAX_RENDERED, ds.len());
    }
    out
}

/// Compile an `.aux` file, rendering its diagnostics on failure.
pub fn load_set(path: &Path) -> Result<ConstraintSet, CliError> {
    crate::output::register_input(path);
    let src = read(path)?;
    let name = path.display().to_string();
    ConstraintSet::from_text(&name, &src).map_err(|ds| user(render_diagnostics(&name, &src, &ds.0)))
}

/// Parse `NAME=VALUE[unit]` (the value may be any constant expression of the
/// language, such as `45deg` or `2*pi`).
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
fn written_unit(value: &str) -> Option<auxblade::constraints::Unit> {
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

/// `--set NAME=VALUE` against the parameter's declared unit: a bare value
/// is in that unit (`--set d3=45` is 45° for `param d3 = 30 deg`); a unit
/// on a parameter declared without one is an error.
fn bind_units(set: &ConstraintSet, raw: &str, name: &str, si: f64) -> Result<f64, CliError> {
    let value = raw.split_once('=').map_or("", |(_, v)| v);
    let written = written_unit(value);
    let Some(p) = set.param_index(name).map(|i| &set.params[i]) else {
        return Ok(si);
    };
    match (p.unit, written) {
        (Some(auxblade::constraints::Unit::Deg), None) => Ok(p.from_declared(si)),
        (None, Some(_)) => Err(user(format!(
            "error: `--set {raw}`: `{name}` is declared without a unit (line {}), so its values take none: write `--set {name}={}`",
            p.line,
            value.trim().trim_end_matches("deg").trim_end_matches("rad").trim()
        ))),
        _ => Ok(si),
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

fn assemble_error(name: &str, source: &str, e: AssembleError) -> CliError {
    assemble_error_at(name, source, e, None)
}

/// An assembly error as a located diagnostic (file, line, the condition
/// underlined, the help); `at` says where in a sweep it happened
/// (`point 3 (d3 = 90 deg)`).
pub(crate) fn assemble_error_at(name: &str, source: &str, e: AssembleError, at: Option<&str>) -> CliError {
    let code = match e {
        AssembleError::StationOutside { .. } => Code::BadStation,
        AssembleError::Basis { .. } => Code::DerivativeOrder,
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

/// Load the study a command names: the blade, the conditions and the
/// `--set` overrides, assembled once. Prints the assembly's warnings.
pub fn load_study(a: &ProblemArgs) -> Result<Study, CliError> {
    load_study_for(a, false)
}

/// [`load_study`], where `nonlinear_ok` says whether the command solves
/// nonlinear conditions and loads as such (`simulate`). The others solve
/// linear systems: a nonlinear set is an error there unless `--linearize`
/// asks for its linearization about the undeformed state (which
/// `--linearize` also gives `simulate`).
pub fn load_study_for(a: &ProblemArgs, nonlinear_ok: bool) -> Result<Study, CliError> {
    let input = load_blade(a.blade.as_deref(), &a.ignore)?;
    let mut blade = input.blade;
    let mut set = match (&a.aux, &input.root_conditions, &a.blade) {
        (Some(aux), _, _) => load_set(aux)?,
        (None, Some(text), Some(bp)) => {
            let name = format!("{} (root conditions)", bp.display());
            eprintln!("note: no --aux: using the root conditions {} implies ({})", bp.display(), text.lines().next().unwrap_or("").trim_start_matches("# "));
            ConstraintSet::from_text(&name, text).map_err(|ds| user(render_diagnostics(&name, text, &ds.0)))?
        }
        _ => return Err(user("error: --aux FILE is required: the blade file implies no root conditions (examples/constraints/cantilever.aux holds a cantilever root)")),
    };
    let nonlinear = set.nonlinear();
    if a.linearize {
        for &i in &nonlinear {
            set.conditions[i].nonlinear = None;
        }
        if !nonlinear.is_empty() {
            eprintln!(
                "note: {}: {} nonlinear condition(s) or load(s) replaced by their linearization about the undeformed state (--linearize)",
                set.name,
                nonlinear.len()
            );
        }
    } else if !nonlinear_ok {
        if let Some(&i) = nonlinear.first() {
            let o = &set.conditions[i].origin;
            return Err(user(format!(
                "error: {}:{}:{}: `{}` is nonlinear in field quantities, and this command solves a linear system\nhelp: give --linearize to use its linearization about the undeformed state (Q = 0), or run `auxblade simulate`, which solves it as written{}",
                set.name,
                o.line,
                o.col,
                o.text.trim(),
                if nonlinear.len() > 1 { format!(" ({} nonlinear statements in all)", nonlinear.len()) } else { String::new() }
            )));
        }
    }
    // `--set rotor_speed_rpm=N` (or `Nrpm`) sets the blade's rotor speed.
    let (speed, others): (Vec<&String>, Vec<&String>) =
        a.set.iter().partition(|s| s.split_once('=').is_some_and(|(n, _)| n.trim() == "rotor_speed_rpm"));
    if let Some(s) = speed.last() {
        let value = s.split_once('=').map_or("", |(_, v)| v).trim();
        let bare = value.strip_suffix("rpm").unwrap_or(value).trim();
        if written_unit(bare).is_some() {
            return Err(user(format!("error: `--set {s}`: the rotor speed takes rpm, not an angle unit")));
        }
        let (_, rpm) = parse_set(&format!("rotor_speed_rpm={bare}"))?;
        if rpm.is_nan() || rpm < 0.0 || !rpm.is_finite() {
            return Err(user(format!("error: `--set {s}`: the rotor speed must be a finite value ≥ 0 rpm")));
        }
        blade = blade.with_rpm(rpm);
    }
    let sets = others
        .into_iter()
        .map(|s| parse_set(s).and_then(|(name, v)| bind_units(&set, s, &name, v).map(|v| (name, v))))
        .collect::<Result<Vec<_>, _>>()?;
    let method = match a.method {
        MethodArg::Auto => Method::Auto,
        MethodArg::Pencil => Method::Pencil,
        MethodArg::NullSpace => Method::NullSpace,
        MethodArg::Reduced => Method::Reduced,
    };
    let (name, source) = (set.name.clone(), set.source.clone());
    let study = Study::new(blade, set, &sets, Options { method, ..Options::default() }).map_err(|e| match e {
        StudyError::Assemble(e) => assemble_error(&name, &source, e),
        StudyError::Bind(e) => bind_error(&name, &e),
        e => user(format!("error: {name}: {e}")),
    })?;
    // Dropped rows and negative rates here; the free root after the lints.
    for w in study.warnings().iter().filter(|w| !matches!(w, auxblade::study::StudyWarning::FreeRoot(_))) {
        eprintln!("warning: {}", w.describe(&study.set));
    }
    // Each kind of lint is shown at most LINTS_SHOWN times, then counted: a
    // generated file with thousands of load-only springs gave as many notes.
    let mut shown = [0usize; 3];
    for l in auxblade::constraints::lint::two_places(&study.set, &study.params, &study.blade, study.system.omega) {
        let kind = match l {
            auxblade::constraints::lint::Lint::NaturalOnly { .. } => 0,
            auxblade::constraints::lint::Lint::RatesDiffer { .. } => 1,
            auxblade::constraints::lint::Lint::LoadOnly { .. } => 2,
        };
        shown[kind] += 1;
        if shown[kind] <= LINTS_SHOWN {
            eprintln!("{}", lint_message(&study.set.name, &l));
        }
    }
    for (kind, &n) in shown.iter().enumerate() {
        if n > LINTS_SHOWN {
            let what = ["warning", "warning", "note"][kind];
            eprintln!("{what}: {}: … and {} more like the {LINTS_SHOWN} above", study.set.name, n - LINTS_SHOWN);
        }
    }
    for ci in study.slow_tip_inertias() {
        let o = &study.set.conditions[ci].origin;
        eprintln!(
            "warning: {}:{}:{}: `{}` puts a rotary inertia at the free tip, where the basis carries no tip moment (zero curvature of v and w, zero twist rate of phi there): the modes it moves converge only as ~1/N (a flap-slope inertia is 2 % off, a tip disk 0.6 %, at 30 coordinates per series) and their error estimate is several times too small; give it as the blade file's [tip_mass] (pitch_inertia, flap_inertia, lag_inertia), whose basis gets tip functions (docs/blade.md, \"Point masses in rotation\"), or compare --coordinates 60",
            study.set.name, o.line, o.col, o.text
        );
    }
    let free = study.free_root();
    if !free.is_empty() {
        eprintln!("warning: {}", auxblade::study::StudyWarning::FreeRoot(free).describe(&study.set));
    }
    Ok(study)
}

/// How many lints of one kind are printed before the rest are counted.
const LINTS_SHOWN: usize = 5;

/// One line for a [`auxblade::constraints::lint::Lint`].
fn lint_message(name: &str, l: &auxblade::constraints::lint::Lint) -> String {
    use auxblade::constraints::lint::{Lint, ALLOW_NATURAL_ONLY};
    let what = |q: &auxblade::constraints::Quantity| if q.t_order == 1 { "damper" } else { "spring" };
    match l {
        Lint::NaturalOnly { constraint: o, quantity: q, rate, station } => {
            let kind = what(q);
            let q0 = auxblade::constraints::Quantity { t_order: 0, ..*q };
            format!(
                "warning: {name}:{}:{}: `{}` holds a {kind} term on {q0} (rate {}) but no `{kind} … on {q0}` acts at x = {}: a {kind} only in its natural condition gives wrong physics (Table 1: 93 rad/s instead of 114.8) that drifts as coordinates are added; add `{kind} RATE on {q0}` at that station, or end the line with `# {ALLOW_NATURAL_ONLY}` where this is intended",
                o.line,
                o.col,
                o.text,
                auxblade_grammar::print::fmt_g(*rate),
                auxblade_grammar::print::fmt_g(*station)
            )
        }
        Lint::RatesDiffer { constraint, load, quantity: q, in_constraint, in_load } => {
            let kind = what(q);
            format!(
                "warning: {name}:{}:{}: `{}` holds a {kind} rate {} on {q}, but `{}` ({name}:{}:{}) has rate {}: a {kind} must act with the same rate in both places",
                constraint.line,
                constraint.col,
                constraint.text,
                auxblade_grammar::print::fmt_g(*in_constraint),
                load.text,
                load.line,
                load.col,
                auxblade_grammar::print::fmt_g(*in_load)
            )
        }
        Lint::LoadOnly { load: o, quantity: q, station } => {
            let kind = what(q);
            format!(
                "note: {name}:{}:{}: `{}` acts only as a load (no natural condition holds {q} at x = {}): it converges, but more slowly than with its natural condition beside it (Table 1's form, e.g. `M_x - k*phi = 0` for a {kind} on phi)",
                o.line,
                o.col,
                o.text,
                auxblade_grammar::print::fmt_g(*station)
            )
        }
    }
}

/// Solve a study, rendering its errors.
pub fn solve(study: &Study) -> Result<Solution, CliError> {
    study.solve().map_err(|e| study_error(study, e))
}

/// A [`StudyError`] as the command line reports it.
fn study_error(study: &Study, e: StudyError) -> CliError {
    match e {
        StudyError::Eigen { error: modal::EigenError::DependentRows { rank, rows, .. }, dependent } => {
            let conds: Vec<String> = dependent
                .iter()
                .map(|&c| {
                    let o = &study.set.conditions[c].origin;
                    format!("  {}:{}:{}: {}", study.set.name, o.line, o.col, o.text)
                })
                .collect();
            user(format!(
                "error: the conditions are linearly dependent (rank {rank} of {rows} rows, tolerance 1e-10 relative):\n{}\nhelp: remove or change one of them",
                conds.join("\n")
            ))
        }
        StudyError::Eigen { error: error @ modal::EigenError::NoConvergence, .. } => CliError::Internal(error.to_string()),
        e => user(format!("error: {}: {e}", study.set.name)),
    }
}

/// Run a parsed command line, returning what goes to stdout.
pub fn run(cli: Cli) -> Result<String, CliError> {
    match cli.command {
        Command::Check { files, blade, ignore } => check(&files, blade.as_deref(), &ignore),
        Command::Convert { file, out, aux, ignore } => convert(&file, &out, aux.as_deref(), &ignore),
        Command::Codegen { file } => codegen(&file),
        Command::Modes { problem, count, format, coordinates, tol } => modes(&problem, count, format, coordinates, tol),
        Command::Sweep { problem, vary, format, out, plot, no_track, threads, count, shard } => {
            crate::sweep::sweep(&problem, &vary, format, out.as_deref(), plot.as_deref(), !no_track, threads.unwrap_or(0), count, shard)
        }
        Command::Merge { files, out } => crate::shard::merge(&files, out.as_deref()),
        Command::Paper { out } => crate::paper::paper(&out),
        Command::Init { dir } => init(&dir),
        Command::Shapes { problem, mode, points, format, complex, plot } => {
            shapes(&problem, mode, points, format, complex.into(), plot.as_deref())
        }
        Command::Simulate { problem, t_end, dt, rho_inf, omega, initial, initial_file, probe, every, format, out, plot } => {
            let args = crate::respond::SimulateArgs {
                t_end,
                dt,
                rho_inf,
                omega,
                initial: initial.as_deref(),
                initial_file: initial_file.as_deref(),
                probes: &probe,
                every,
                format,
                out: out.as_deref(),
                plot: plot.as_deref(),
            };
            crate::respond::simulate(&problem, &args)
        }
        Command::Respond { problem, omega, harmonics, probe, format, out, plot } => {
            let mode = match (&omega, &harmonics) {
                (Some(o), None) => crate::respond::RespondMode::Omega(o),
                (None, Some(h)) => crate::respond::RespondMode::Harmonics(h),
                _ => {
                    return Err(user(
                        "error: respond needs one of --omega SPEC (lin:A:B:N, log:A:B:N, list:a,b; rad/s) or --harmonics K1..K2",
                    ))
                }
            };
            crate::respond::respond(&problem, mode, &probe, format, out.as_deref(), plot.as_deref())
        }
    }
}

/// The files `init` writes: a commented copy of the paper's sample blade
/// (the blade file format, every key explained) and a cantilever root.
const INIT_BLADE: &str = include_str!("init/blade.toml");
const INIT_AUX: &str = include_str!("init/root.aux");

/// `auxblade init DIR`: write `blade.toml` and `root.aux` to start from.
/// Nothing that exists is overwritten: all are checked before any is written.
fn init(dir: &Path) -> Result<String, CliError> {
    let files = [("blade.toml", INIT_BLADE), ("root.aux", INIT_AUX)];
    for (name, _) in files {
        let p = dir.join(name);
        if std::fs::symlink_metadata(&p).is_ok() {
            return Err(user(format!("error: `{}` exists: init never overwrites a file (choose another directory)", p.display())));
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| CliError::Io { path: dir.display().to_string(), source: e })?;
    for (name, text) in files {
        crate::output::write_output(Some(&dir.join(name)), text.as_bytes())?;
    }
    Ok(format!("wrote {0}/blade.toml and {0}/root.aux; next:\n  auxblade modes --blade {0}/blade.toml --aux {0}/root.aux\n", dir.display()))
}

/// `auxblade convert FILE --out blade.toml`: the blade as TOML with
/// comments, and its root conditions (if the format implies any) as `.aux`.
fn convert(file: &Path, out: &Path, aux: Option<&Path>, ignore: &[String]) -> Result<String, CliError> {
    let input = load_blade(Some(file), ignore)?;
    let mut source = format!("{} ({})", file.display(), input.format.name());
    for w in &input.warnings {
        source.push_str(&format!("\n# warning: {w}"));
    }
    for n in &input.notes {
        source.push_str(&format!("\n# note: {n}"));
    }
    let toml = auxblade::model::readers::to_toml(&input.blade, &source);
    let mut wrote = vec![out.display().to_string()];
    let aux_path = aux.map(Path::to_path_buf).unwrap_or_else(|| out.with_extension("aux"));
    if input.root_conditions.is_some() && aux_path == out {
        return Err(user(format!("error: --aux {} is the same file as --out", aux_path.display())));
    }
    // Both or neither: a directory that is not there fails before either
    // file is written.
    for p in [Some(out), input.root_conditions.as_ref().map(|_| aux_path.as_path())].into_iter().flatten() {
        crate::output::check_not_input(p)?;
        let dir = p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        if !dir.is_dir() {
            return Err(CliError::Io {
                path: p.display().to_string(),
                source: std::io::Error::new(std::io::ErrorKind::NotFound, "its directory does not exist"),
            });
        }
    }
    crate::output::write_output(Some(out), toml.as_bytes())?;
    if let Some(text) = &input.root_conditions {
        crate::output::write_output(Some(&aux_path), format!("# root conditions of {}\n{text}", file.display()).as_bytes())?;
        wrote.push(aux_path.display().to_string());
    }
    Ok(format!("wrote {}\n", wrote.join(" and ")))
}

fn check(files: &[PathBuf], blade: Option<&Path>, ignore: &[String]) -> Result<String, CliError> {
    let blade = load_blade(blade, ignore)?.blade;
    let mut out = String::new();
    let mut errors = String::new();
    for f in files {
        let src = read(f)?;
        let name = f.display().to_string();
        let prog = match auxblade_grammar::compile(&src) {
            Ok(p) => p,
            Err(ds) => {
                errors.push_str(&render_diagnostics(&name, &src, &ds.0));
                continue;
            }
        };
        let set = ConstraintSet::from_program(&name, &src, &prog);
        let n_c = set.n_constraints();
        let mut joints = if prog.joints.is_empty() { String::new() } else { format!(", {} joint(s)", prog.joints.len()) };
        if !prog.distributed.is_empty() {
            let _ = write!(joints, ", {} distributed load(s)", prog.distributed.len());
        }
        let _ = writeln!(
            out,
            "{name}: {} parameter(s), {n_c} constraint(s), {} load(s){joints}",
            prog.params.len(),
            set.conditions.len() - n_c
        );
        for p in &prog.params {
            match p.default {
                Some(v) => {
                    let _ = writeln!(out, "  param {} = {}", p.name, auxblade_grammar::print::fmt_g(v));
                }
                None => {
                    let _ = writeln!(out, "  param {} (no default: bind with --set)", p.name);
                }
            }
        }
        let vals: Vec<f64> = prog.params.iter().map(|p| p.default.unwrap_or(f64::NAN)).collect();
        let names = prog.param_names();
        for j in &prog.joints {
            let q = auxblade_grammar::ir::Joint::order_name(j.field);
            let (what, function) = match j.field {
                auxblade_grammar::ir::Field::Phi => ("phi", "the step H(x - a)"),
                auxblade_grammar::ir::Field::V => ("v", "the ramp (x - a)+"),
                auxblade_grammar::ir::Field::W => ("w", "the ramp (x - a)+"),
            };
            let _ = writeln!(out, "  {}:{}: joint at x = {}: {}", j.line, j.col, j.station.display(&names), j.text.trim());
            let _ = writeln!(
                out,
                "      releases {q}: one coordinate, {function} in the {what} series, whose value is jump({q}); \
                 its spring, damper and moment are the loads on jump({q}) below"
            );
        }
        for (c, cc) in prog.conditions.iter().zip(&set.conditions) {
            let x = cc.station.eval(&vals, &auxblade::constraints::station_values(&blade, blade.omega()));
            let bv = blade_values(&blade, blade.omega(), if x.is_finite() { x.clamp(0.0, blade.length) } else { 0.0 });
            let mut v: Vec<f64> = cc.terms.iter().map(|(_, k)| k.eval(&vals, &bv)).collect();
            v.push(cc.rest.eval(&vals, &bv));
            let text = auxblade_grammar::print::normalized(&prog, c, Some(&v));
            for line in text.lines() {
                let _ = writeln!(out, "  {line}");
            }
            if let Some(nl) = &c.nonlinear {
                let _ = writeln!(
                    out,
                    "      nonlinear in field quantities: {} {}; the terms above are its linearization at rest (Q = 0)",
                    if c.kind == ConditionKind::Constraint { "C =" } else { "value" },
                    nl.residual.display(&names, &nl.quantities)
                );
                for (q, j) in nl.quantities.iter().zip(&nl.jacobian) {
                    let _ = writeln!(out, "      ∂/∂{q} = {}", j.display(&names, &nl.quantities));
                }
            }
            if let ConditionKind::Constraint = c.kind {
                if v.iter().any(|x| x.is_infinite()) {
                    let _ = writeln!(out, "    warning: a coefficient is infinite at the defaults; write the condition multiplied through (e.g. `w'*sin(d3) - phi*cos(d3) = 0`)");
                }
            }
        }
        for d in &prog.distributed {
            let _ = writeln!(out, "  {}:{}: distributed load on {} along the span: {}", d.line, d.col, d.target, d.text.trim());
            let _ = writeln!(
                out,
                "      per unit span {}{}; integrated against the basis by Gauss quadrature (Eq. 15)",
                d.value.display(&names),
                if d.value.uses_time() { ", re-evaluated at every time step" } else { "" }
            );
        }
        if set.uses_time() {
            let _ = writeln!(out, "  note: loads or right-hand sides depend on t or omega: they drive `simulate` and `respond`; `modes` and `sweep` do not see them");
        }
        // With every parameter at its default, assemble against the blade:
        // what only values show (a station or joint outside the blade, a
        // side at a joint written another way, a non-finite rate) is an
        // error here too, as in `modes`.
        if prog.params.iter().all(|p| p.default.is_some()) {
            if let Err(StudyError::Assemble(e)) = Study::new(blade.clone(), set.clone(), &[], Options::default()) {
                match assemble_error(&name, &src, e) {
                    CliError::User(text) => errors.push_str(&text),
                    other => return Err(other),
                }
            }
        }
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(user(errors))
    }
}

fn codegen(file: &Path) -> Result<String, CliError> {
    let src = read(file)?;
    let name = file.display().to_string();
    let prog = auxblade_grammar::compile(&src).map_err(|ds| user(render_diagnostics(&name, &src, &ds.0)))?;
    let body = auxblade_grammar::codegen::emit(&prog, &src, &name);
    let item = quote::quote! {
        /// Generated by `auxblade codegen`: what `constraint!` emits for this file.
        pub fn constraints() -> ::auxblade::constraints::ConstraintSet { #body }
    };
    let file: syn::File = syn::parse2(item).map_err(|e| CliError::Internal(format!("generated code does not parse: {e}")))?;
    Ok(prettyplease::unparse(&file))
}

fn modes(
    a: &ProblemArgs,
    count: Option<usize>,
    format: Format,
    coordinates: Option<CoordinatesArg>,
    tol: Option<f64>,
) -> Result<String, CliError> {
    let auto = coordinates == Some(CoordinatesArg::Auto);
    if auto && count.is_none() {
        return Err(user(
            "error: --coordinates auto needs --count N, the modes to converge: the top modes of a series never do".to_string(),
        ));
    }
    if tol.is_some() && !auto {
        return Err(user("error: --tol is the target of --coordinates auto; give both".to_string()));
    }
    let tol = tol.unwrap_or(1e-4);
    let mut p = load_study(a)?;
    if let Some(CoordinatesArg::PerSeries(k)) = coordinates {
        let c = auxblade::model::blade::Coordinates { lag: k, flap: k, torsion: k, ..p.blade.coordinates };
        p = p.with_coordinates(c).map_err(|e| study_error(&p, e))?;
    }
    let (mut sol, mut est, mut est_failed) = solve_and_estimate(&p)?;
    let shown = |sol: &Solution, est: &Option<ErrorEstimates>| -> Vec<Option<f64>> {
        let e = listed(a, &sol.modes, est.as_ref().map(|e| e.per_mode.as_slice()));
        let n = count.unwrap_or(e.len()).min(e.len());
        e[..n].iter().map(|(_, x)| *x).collect()
    };
    if auto {
        // Grow the series until every listed mode meets the tolerance; a mode
        // with no partner in the finer solve counts as not converged.
        let mut last: Option<(usize, f64)> = None;
        loop {
            let e = shown(&sol, &est);
            let worst = e.iter().map(|e| e.unwrap_or(f64::INFINITY)).fold(0.0, f64::max);
            if worst <= tol {
                break;
            }
            if e.iter().any(Option::is_some) {
                last = Some((p.blade.coordinates.flap, worst));
            }
            let Some(next) = Study::refined(p.blade.coordinates) else {
                let at = match last {
                    Some((n, w)) if w.is_finite() => format!("; the worst error estimate was {w:.1e} at {n} per series"),
                    _ => "; some listed modes had no partner in the finer solve (their count or order changed)".to_string(),
                };
                eprintln!(
                    "warning: --coordinates auto: the first {} modes did not reach --tol {tol:e} by the cap of {} coordinates per series{at}",
                    e.len(),
                    auxblade::model::blade::Coordinates::MAX_PER_SERIES
                );
                break;
            };
            p = p.with_coordinates(next).map_err(|e| study_error(&p, e))?;
            (sol, est, est_failed) = solve_and_estimate(&p)?;
        }
    }
    for w in &sol.warnings {
        eprintln!("warning: {w}");
    }
    note_hidden_artefacts(a, &sol.modes);
    let rows = listed(a, &sol.modes, est.as_ref().map(|e| e.per_mode.as_slice()));
    let rows = &rows[..count.unwrap_or(rows.len()).min(rows.len())];
    // An instability within the mode's estimated error is not resolved
    // (auxblade::study::instability_unresolved).
    let unresolved: Vec<(usize, f64, f64)> = rows
        .iter()
        .enumerate()
        .filter_map(|(k, (m, e))| {
            let abs = m.eigenvalue[0].hypot(m.eigenvalue[1]);
            e.filter(|&e| auxblade::study::instability_unresolved(m, e)).map(|e| (k + 1, m.eigenvalue[0], e * abs))
        })
        .collect();
    if let Some(&(k, re, err)) = unresolved.first() {
        eprintln!(
            "warning: mode(s) {} are reported unstable, but Re s is within the estimated discretisation error (mode {k}: Re s = {re:.2e}, error ≈ {err:.2e}): \
             the sign of their damping, and so the instability, is not resolved at {} coordinates per series; \
             solve with more (--coordinates N, or --coordinates auto --tol T)",
            unresolved.iter().map(|u| u.0.to_string()).collect::<Vec<_>>().join(", "),
            p.blade.coordinates.flap
        );
    }
    let modes: Vec<modal::Mode> = rows.iter().map(|(m, _)| (*m).clone()).collect();
    let estimates: Vec<Option<f64>> = rows.iter().map(|(_, e)| *e).collect();
    let blade = a.blade.as_ref().map_or_else(|| "built-in paper blade".to_string(), |b| b.display().to_string());
    let view = crate::formats::ModesView {
        modes: &modes,
        method: sol.method,
        kinds: a.show_artefacts,
        blade: &blade,
        estimates: &estimates,
        refined: est.as_ref().map(|e| e.refined),
        estimate_failed: est_failed.as_deref(),
    };
    if let Some(why) = &est_failed {
        eprintln!("warning: no error estimate: the solve with more coordinates failed: {why}");
    }
    crate::formats::modes(&p, &view, format)
}

/// Solve, and estimate each mode's discretisation error by a solve with
/// more coordinates (none at the 30-per-series cap).
fn solve_and_estimate(p: &Study) -> Result<(Solution, Option<ErrorEstimates>, Option<String>), CliError> {
    let sol = solve(p)?;
    match p.error_estimates(&sol) {
        Ok(e) => Ok((sol, e, None)),
        // The modes stand; only their estimate is missing, and the output says why.
        Err(e) => Ok((sol, None, Some(e.to_string()))),
    }
}

/// The listed modes (blade modes, and artefacts with `--show-artefacts`)
/// with their error estimates.
fn listed<'m>(a: &ProblemArgs, modes: &'m [modal::Mode], est: Option<&[Option<f64>]>) -> Vec<(&'m modal::Mode, Option<f64>)> {
    modes
        .iter()
        .enumerate()
        .filter(|(_, m)| a.show_artefacts || m.kind == modal::Kind::Blade)
        .map(|(i, m)| (m, est.and_then(|e| e.get(i).copied().flatten())))
        .collect()
}

/// The modes a command lists and numbers: the blade's, plus the artefact
/// roots of damped natural conditions with `--show-artefacts`. Hidden
/// artefacts are named in a note on stderr.
pub(crate) fn listed_modes(a: &ProblemArgs, modes: &[modal::Mode]) -> Vec<modal::Mode> {
    note_hidden_artefacts(a, modes);
    listed(a, modes, None).into_iter().map(|(m, _)| m.clone()).collect()
}

/// Name the artefact roots that are not listed (without `--show-artefacts`).
fn note_hidden_artefacts(a: &ProblemArgs, modes: &[modal::Mode]) {
    let hidden: Vec<&modal::Mode> = modes.iter().filter(|m| m.kind == modal::Kind::Artefact).collect();
    if a.show_artefacts || hidden.is_empty() {
        return;
    }
    let roots: Vec<String> = hidden
        .iter()
        .map(|m| {
            if m.eigenvalue[1] == 0.0 {
                format!("{:.4}", m.eigenvalue[0])
            } else {
                format!("{:.4} ± {:.4}i", m.eigenvalue[0], m.eigenvalue[1].abs())
            }
        })
        .collect();
    eprintln!(
        "note: {} root(s) that the damped natural conditions add to Eq. (28) are not blade modes and are not listed ({}); --show-artefacts lists them (docs/verification.md)",
        hidden.len(),
        roots.join(", ")
    );
}

fn shapes(
    a: &ProblemArgs,
    k: usize,
    points: usize,
    format: ShapeFormat,
    form: modal::shapes::ShapeForm,
    plot: Option<&Path>,
) -> Result<String, CliError> {
    if let Some(path) = plot {
        crate::plot::check_path(path)?;
    }
    let p = load_study(a)?;
    let sol = solve(&p)?;
    let listed = listed_modes(a, &sol.modes);
    let Some(mode) = k.checked_sub(1).and_then(|i| listed.get(i)) else {
        return Err(user(format!("error: --mode {k}: there are {} modes (1..={})", listed.len(), listed.len())));
    };
    let shape = modal::shapes::shape(&p.model, mode, points);
    if let Some(path) = plot {
        crate::plot::shape_plot(path, &shape, k, mode).map_err(|e| crate::plot::plot_error(path, e))?;
    }
    let blade = a.blade.as_ref().map_or_else(|| "built-in paper blade".to_string(), |b| b.display().to_string());
    crate::formats::shape(&p, &crate::formats::ShapeView { shape: &shape, k, mode, blade: &blade, form }, format)
}
