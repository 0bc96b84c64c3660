//! `auxblade check FILE.aux...`: the files checked, and every lowered
//! condition and load printed.

use crate::error::CliError;
use crate::load::{assemble_error_at, load_blade, read, render_diagnostics, user};
use auxblade::constraints::{blade_values, ConditionKind, ConstraintSet};
use auxblade::modal::Options;
use auxblade::study::{Study, StudyError};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// `auxblade check FILE...`: every lowered condition and load, its
/// coefficients as expressions and as values at the defaults, and every
/// error of the files.
pub fn run(files: &[PathBuf], blade: Option<&Path>, ignore: &[String]) -> Result<String, CliError> {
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
