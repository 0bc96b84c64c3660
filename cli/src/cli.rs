//! The commands, each a thin layer over the library: loading a study,
//! rendering its errors and warnings, and `check`, `codegen`, `modes` and
//! `shapes` (`sweep` is in [`crate::sweep`], `paper` in [`crate::paper`]).
//! `main` only maps [`CliError`] to exit codes.

pub use crate::args::{Cli, Command, CoordinatesArg, Format, MethodArg, ProblemArgs, ShapeFormat};
pub use crate::error::CliError;
use auxblade::constraints::{blade_values, ConditionKind, ConstraintSet};
use auxblade::error::RequestProblem;
use auxblade::front::{self, ModesRequest};
use auxblade::modal::{self, Options, Solution};
use auxblade::study::{Study, StudyError};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

pub use crate::load::{assemble_error_at, load_blade, parse_set, user};
use crate::load::{read, render, render_diagnostics};

/// Load the study a command names: the blade, the conditions and the
/// `--set` overrides, assembled once. Prints the notices of loading.
pub fn load_study(a: &ProblemArgs) -> Result<Study, CliError> {
    load_study_for(a, false)
}

/// [`load_study`], where `nonlinear_ok` says whether the command solves
/// nonlinear conditions and loads as such (`simulate`). The others solve
/// linear systems: a nonlinear set is an error there unless `--linearize`
/// asks for its linearization about the undeformed state (which
/// `--linearize` also gives `simulate`).
pub fn load_study_for(a: &ProblemArgs, nonlinear_ok: bool) -> Result<Study, CliError> {
    Ok(crate::load::load(a, nonlinear_ok)?.study)
}

/// Solve a study, rendering its errors.
pub fn solve(study: &Study) -> Result<Solution, CliError> {
    front::modes::solve(study).map_err(render)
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
    let mut source = format!("{} ({})", file.display(), input.format.map_or("auxblade TOML", |f| f.name()));
    for w in &input.warnings {
        source.push_str(&format!("\n# warning: {w}"));
    }
    for n in &input.notes {
        source.push_str(&format!("\n# note: {n}"));
    }
    let toml = auxblade::model::io::to_toml(&input.blade, &source);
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
                match assemble_error_at(&name, &src, e, None) {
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
    let request = ModesRequest { count, auto: coordinates == Some(CoordinatesArg::Auto), tol, show_artefacts: a.show_artefacts };
    request.validate().map_err(render)?;
    let mut problem = crate::load::problem(a, false)?;
    if let Some(CoordinatesArg::PerSeries(k)) = coordinates {
        problem.coordinates = Some(k);
    }
    let loaded = crate::load::load_problem(&problem)?;
    let report = request.run(loaded.study).map_err(render)?;
    crate::load::print_notices(&report.notices);
    let blade = a.blade.as_ref().map_or_else(|| "built-in paper blade".to_string(), |b| b.display().to_string());
    let view = crate::formats::ModesView {
        modes: &report.modes,
        method: report.method,
        kinds: a.show_artefacts,
        blade: &blade,
        estimates: &report.estimates,
        refined: report.refined,
        estimate_failed: report.estimate_failed.as_deref(),
    };
    crate::formats::modes(&report.study, &view, format)
}

/// The modes a command lists and numbers: the blade's, plus the artefact
/// roots of damped natural conditions with `--show-artefacts`. Hidden
/// artefacts are named in a note on stderr.
pub(crate) fn listed_modes(a: &ProblemArgs, modes: &[modal::Mode]) -> Vec<modal::Mode> {
    if let Some(n) = front::modes::hidden_artefacts(modes, a.show_artefacts) {
        crate::load::print_notices(&[n]);
    }
    modes.iter().filter(|m| front::modes::is_listed(m, a.show_artefacts)).cloned().collect()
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
        return Err(render(RequestProblem::NoSuchMode { given: k, listed: listed.len() }.into()));
    };
    let shape = modal::shapes::shape(&p.model, mode, points);
    if let Some(path) = plot {
        crate::plot::shape_plot(path, &shape, k, mode).map_err(|e| crate::plot::plot_error(path, e))?;
    }
    let blade = a.blade.as_ref().map_or_else(|| "built-in paper blade".to_string(), |b| b.display().to_string());
    crate::formats::shape(&p, &crate::formats::ShapeView { shape: &shape, k, mode, blade: &blade, form }, format)
}
