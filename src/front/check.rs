//! What `check` reports of a conditions file: every lowered condition and
//! load, its coefficients as expressions and as values at the defaults
//! (the rows of Eq. 2 before binding), each joint's released coordinate,
//! each distributed load's integrand (Eq. 15), and the errors that only
//! values show (a station or joint outside the blade), found by assembling
//! against the blade with every parameter at its default.

use crate::constraints::{blade_values, station_values, ConditionKind, ConstraintSet};
use crate::front::problem::{rotor_error, study_error, study_notices};
use crate::front::Notice;
use crate::front::{Dialect, Opt};
use crate::modal::Options;
use crate::model::Blade;
use crate::study::{Study, StudyError};
use crate::Error;
use auxblade_grammar::ir::{Field, Joint};
use auxblade_grammar::print::{fmt_g, normalized};
use std::fmt::Write as _;

/// The report of the conditions `text` (named `name`) against `blade`, and
/// the notices of the study at the defaults (the lints, a free root: what
/// `modes` would warn of), or the first error: the diagnostics of the text
/// ([`Error::Conditions`]) or an assembly error at the defaults
/// ([`Error::Study`]). Hints name options in `d`'s terms.
pub fn describe(name: &str, text: &str, blade: &Blade, d: &dyn Dialect) -> Result<(String, Vec<Notice>), Error> {
    let prog = auxblade_grammar::compile(text).map_err(|diagnostics| Error::Conditions {
        name: name.to_string(),
        text: text.to_string(),
        diagnostics,
    })?;
    let set = ConstraintSet::from_program(name, text, &prog);
    let mut out = String::new();
    let n_c = set.n_constraints();
    let mut joints = if prog.joints.is_empty() { String::new() } else { format!(", {} joint(s)", prog.joints.len()) };
    if !prog.distributed.is_empty() {
        let _ = write!(joints, ", {} distributed load(s)", prog.distributed.len());
    }
    let _ =
        writeln!(out, "{name}: {} parameter(s), {n_c} constraint(s), {} load(s){joints}", prog.params.len(), set.conditions.len() - n_c);
    if let Some(r) = &set.rotor {
        let c = r.rows.iter().filter(|r| r.kind == ConditionKind::Constraint).count();
        let _ = writeln!(out, "  (on every blade) and {c} rotor condition row(s), {} rotor load(s)", r.rows.len() - c);
    }
    for (p, spec) in prog.params.iter().zip(&set.params) {
        match p.default {
            // In its declared unit: `param d3 = 45 deg` shows as 45 deg.
            Some(v) => {
                let unit = spec.unit_symbol().map(|u| format!(" {u}")).unwrap_or_default();
                let _ = writeln!(out, "  param {} = {}{unit}", p.name, fmt_g(spec.show(v)));
            }
            None => {
                let _ = writeln!(out, "  param {} (no default: bind with {})", p.name, d.option(Opt::Set, None));
            }
        }
    }
    let vals: Vec<f64> = prog.params.iter().map(|p| p.default.unwrap_or(f64::NAN)).collect();
    let names = prog.param_names();
    for j in &prog.joints {
        let q = Joint::order_name(j.field);
        let (what, function) = match j.field {
            Field::Phi => ("phi", "the step H(x - a)"),
            Field::V => ("v", "the ramp (x - a)+"),
            Field::W => ("w", "the ramp (x - a)+"),
            // No joint is on u.
            Field::U => ("u", "none"),
        };
        let _ = writeln!(out, "  {}:{}: joint at x = {}: {}", j.line, j.col, j.station.display(&names), j.text.trim());
        let _ = writeln!(
            out,
            "      releases {q}: one coordinate, {function} in the {what} series, whose value is jump({q}); \
             its spring, damper and moment are the loads on jump({q}) below"
        );
    }
    if let Some(r) = &prog.rotor {
        let v = |s: &auxblade_grammar::ir::Scalar| fmt_g(s.eval(&vals, &station_values(blade, blade.omega())));
        let in_tilt = |k: usize| r.tilts.iter().any(|t| t.coordinates.contains(&(k as u32)));
        let hub: Vec<String> = r
            .hub
            .iter()
            .enumerate()
            .filter(|(k, _)| !in_tilt(*k))
            .map(|(k, h)| {
                let what = if r.rotation == Some(k as u32) { "the hub's rotation about the shaft; own " } else { "" };
                format!("{} ({what}inertia {}, spring {}, damper {})", h.name, v(&h.inertia), v(&h.spring), v(&h.damper))
            })
            .chain(r.tilts.iter().map(|t| {
                let [c, s] = t.coordinates.map(|k| r.hub[k as usize].name.as_str());
                format!(
                    "tilt {c}, {s} of the fixed frame (line {}; inertia {}, spring {}, damper {} about each axis)",
                    t.line,
                    v(&t.inertia),
                    v(&t.spring),
                    v(&t.damper)
                )
            }))
            .collect();
        let _ = writeln!(
            out,
            "  rotor: {} blades (line {}); hub coordinates: {}{}",
            r.blades,
            r.line,
            if hub.is_empty() { "none".to_string() } else { hub.join(", ") },
            r.translation
                .as_ref()
                .map_or(String::new(), |t| format!("; hub translations {}, {} (line {})", t.names[0], t.names[1], t.line))
        );
        let _ = writeln!(
            out,
            "  conditions without a blade index hold on every blade; a row with an index or a hub coordinate is the rotor's (one per blade where its quantities carry no index)"
        );
        let turning = prog.conditions.iter().any(|c| c.rest().uses_azimuth() || c.terms().iter().any(|t| t.coef.uses_azimuth()));
        if turning || !r.tilts.is_empty() {
            let _ = writeln!(
                out,
                "  psi[k] is blade k's azimuth, shown below at the hub's azimuth 0; a tilt's components are solved in the turning frame, where rows in psi must be constant (docs/rotor.md, \"Tilts, the swashplate and psi\")"
            );
        }
        for d in &r.differ {
            let v = d.value.eval(&vals, &station_values(blade, blade.omega()));
            let _ = writeln!(
                out,
                "  blade {} (line {}): {} = {} on this blade only; its conditions and loads are the blade's at that value",
                d.blade + 1,
                d.line,
                prog.params[d.param].name,
                fmt_g(v)
            );
        }
    }
    for c in &prog.conditions {
        // Evaluated from the IR itself: a rotor's rows are not in the
        // blade's set.
        let x = c.station.eval(&vals, &station_values(blade, blade.omega()));
        let bv = blade_values(blade, blade.omega(), if x.is_finite() { x.clamp(0.0, blade.length) } else { 0.0 });
        let mut v: Vec<f64> = c.terms().iter().map(|t| t.coef.eval(&vals, &bv)).collect();
        v.push(c.rest().eval(&vals, &bv));
        for line in normalized(&prog, c, Some(&v)).lines() {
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
        if c.kind == ConditionKind::Constraint && v.iter().any(|x| x.is_infinite()) {
            let _ = writeln!(out, "    warning: a coefficient is infinite at the defaults; write the condition multiplied through (e.g. `w'*sin(d3) - phi*cos(d3) = 0`)");
        }
    }
    for d in &prog.distributed {
        let _ = writeln!(out, "  {}:{}: distributed load on {} along the span: {}", d.line, d.col, d.target, d.text.trim());
        for t in &d.terms {
            let what = match t.quantity.t_order {
                0 => "a stiffness in C̃",
                1 => "a damping in B̃",
                _ => "a mass in Ã",
            };
            let _ =
                writeln!(out, "      {:<12} × {} per unit span ({what}: −∫ coef s gᵀ dx)", t.quantity.to_string(), t.coef.display(&names));
        }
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
    let mut notices = Vec::new();
    if prog.params.iter().all(|p| p.default.is_some()) {
        match Study::new(blade.clone(), set.clone(), &[], Options::default()) {
            Err(e @ StudyError::Assemble(_)) => return Err(study_error(&set, e)),
            Ok(study) => {
                notices = study_notices(&study);
                // A rotor's rows are checked by building its system.
                if set.rotor.is_some() {
                    crate::rotor::Rotor::from_study(study).and_then(|r| r.averaged().system()).map_err(|e| rotor_error(&set, e))?;
                }
            }
            Err(_) => {}
        }
    }
    Ok((out, notices))
}
