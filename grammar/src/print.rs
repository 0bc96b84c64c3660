//! Printing the AST back to source text (`parse → print → parse` is the
//! identity up to spans), and the normalized form `auxblade check` shows.

use crate::ast::*;
use crate::ir::{fmt_num, Condition, ConditionKind, Program};
use std::fmt::{self, Write};

/// The shortest decimal number of degrees that parses back to exactly
/// `rad` (the parser converts with `f64::to_radians`), so that printing
/// and parsing a degree literal keeps its value: `to_degrees` alone can be
/// 1 ulp off (`3 deg` came back as `3.0000000000000004 deg`).
fn degrees(rad: f64) -> String {
    let d = rad.to_degrees();
    let back = |v: f64| v.to_radians() == rad;
    for digits in 0..17 {
        if let Ok(v) = format!("{d:.digits$e}").parse::<f64>() {
            if back(v) {
                return fmt_num(v);
            }
        }
    }
    // No decimal rounding of `d` maps back: one of its neighbours does.
    let (mut up, mut down) = (d, d);
    for _ in 0..8 {
        (up, down) = (up.next_up(), down.next_down());
        for v in [up, down] {
            if back(v) {
                return fmt_num(v);
            }
        }
    }
    fmt_num(d)
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            ExprKind::Number { value, unit } => match unit {
                Some(Unit::Deg) => write!(f, "{} deg", degrees(*value)),
                Some(Unit::Rad) => write!(f, "{} rad", fmt_num(*value)),
                None => f.write_str(&fmt_num(*value)),
            },
            ExprKind::Name { ident, primes, blade } => {
                write!(f, "{}{}", ident.name, "'".repeat(*primes as usize))?;
                match blade {
                    Some(b) if b.every => f.write_str("[k]"),
                    Some(BladeIndex { k: Some(k), .. }) => write!(f, "[{k}]"),
                    _ => Ok(()),
                }
            }
            ExprKind::Neg(a) => write!(f, "-{a}"),
            ExprKind::Binary { op, lhs, rhs } => write!(f, "{lhs} {} {rhs}", op.symbol()),
            ExprKind::Call { func, args } => {
                write!(f, "{}(", func.name)?;
                for (i, a) in args.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "{a}")?;
                }
                f.write_str(")")
            }
            ExprKind::Paren(a) => write!(f, "({a})"),
        }
    }
}

impl fmt::Display for Target {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut q = format!("{}{}", self.name.name, "'".repeat(self.primes as usize));
        match self.blade {
            Some(b) if b.every => q.push_str("[k]"),
            Some(BladeIndex { k: Some(k), .. }) => q = format!("{q}[{k}]"),
            _ => {}
        }
        match self.side.function() {
            Some(s) => write!(f, "{s}({q})"),
            None => f.write_str(&q),
        }
    }
}

impl fmt::Display for Statement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.kind {
            StatementKind::Constraint { lhs, rhs } => write!(f, "{lhs} = {rhs}"),
            StatementKind::Spring { rate, target } => write!(f, "spring {rate} on {target}"),
            StatementKind::Damper { rate, target } => write!(f, "damper {rate} on {target}"),
            StatementKind::Mass { rate, target } => write!(f, "mass {rate} on {target}"),
            StatementKind::OnCombination { word, rate, on } => write!(f, "{} {rate} on {on}", word.name()),
            StatementKind::Load { target, value } => write!(f, "load on {target} = {value}"),
            StatementKind::Joint { kind, options } => {
                f.write_str(kind.name())?;
                for (o, e, _) in options {
                    let w = match o {
                        JointOption::Spring => "spring",
                        JointOption::Damper => "damper",
                        JointOption::Moment => "moment",
                    };
                    write!(f, ", {w} {e}")?;
                }
                Ok(())
            }
            StatementKind::Release { target } => write!(f, "release {target}"),
        }
    }
}

impl fmt::Display for File {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for item in &self.items {
            match item {
                Item::Param(p) => match &p.default {
                    Some(d) => writeln!(f, "param {} = {d}", p.name.name)?,
                    None => writeln!(f, "param {}", p.name.name)?,
                },
                Item::At(h) => writeln!(f, "at x = {}:", h.station)?,
                Item::Along(_) => writeln!(f, "along span:")?,
                Item::Statement(s) => writeln!(f, "  {s}")?,
                Item::Rotor(r) => match r.blades {
                    Some(n) => writeln!(f, "rotor: {n} blades")?,
                    None => writeln!(f, "rotor: ? blades")?,
                },
                Item::Hub(h) => {
                    write!(f, "hub {} {}", if h.rotation { "rotation" } else { "coordinate" }, h.name.name)?;
                    for (i, (o, e, _)) in h.options.iter().enumerate() {
                        write!(f, "{} {} {e}", if i == 0 { ":" } else { "," }, o.name())?;
                    }
                    writeln!(f)?;
                }
                Item::Tilt(t) => {
                    write!(f, "hub tilt {}, {}", t.names[0].name, t.names[1].name)?;
                    for (i, (o, e, _)) in t.options.iter().enumerate() {
                        write!(f, "{} {} {e}", if i == 0 { ":" } else { "," }, o.name())?;
                    }
                    writeln!(f)?;
                }
                Item::Translation(t) => {
                    write!(f, "hub translation {}, {}", t.names[0].name, t.names[1].name)?;
                    for (i, (o, a, b, _)) in t.options.iter().enumerate() {
                        write!(f, "{} {} {a}, {b}", if i == 0 { ":" } else { ";" }, o.name())?;
                    }
                    writeln!(f)?;
                }
                Item::Blade(b) => {
                    match b.blade {
                        Some(k) => write!(f, "blade {k}")?,
                        None => write!(f, "blade ?")?,
                    }
                    for (i, (name, e, _)) in b.values.iter().enumerate() {
                        write!(f, "{} {} = {e}", if i == 0 { ":" } else { "," }, name.name)?;
                    }
                    writeln!(f)?;
                }
            }
        }
        Ok(())
    }
}

/// The normalized form of one lowered condition, with coefficients as
/// expressions; `values` are the coefficients evaluated at the defaults (one
/// per term, then the rest), when the caller could evaluate them.
pub fn normalized(p: &Program, c: &Condition, values: Option<&[f64]>) -> String {
    let names = p.param_names();
    let mut s = String::new();
    let hub = p.rotor.as_ref().map(|r| r.hub_names()).unwrap_or_default();
    let kind = match c.kind {
        ConditionKind::Constraint => "constraint".to_string(),
        ConditionKind::Load { target } => format!("load on {target}"),
        ConditionKind::Combination { rate } => format!("{} on a combination", rate.name()),
    };
    let _ = writeln!(s, "{}:{}: {kind} at x = {}: {}", c.line, c.col, c.station.display(&names), c.text.trim());
    for (i, t) in c.terms().iter().enumerate() {
        let _ = write!(s, "    {:<12} × {}", t.quantity.name_of(t.member, &hub), t.coef.display(&names));
        if let Some(v) = values {
            let _ = write!(s, "  = {}", fmt_g(v[i]));
        }
        s.push('\n');
    }
    if !c.rest().is_zero() {
        let label = match c.kind {
            ConditionKind::Constraint => "constant",
            ConditionKind::Load { .. } => "force",
            ConditionKind::Combination { rate } => rate.name(),
        };
        let _ = write!(s, "    {label:<12}   {}", c.rest().display(&names));
        if let Some(v) = values {
            let _ = write!(s, "  = {}", fmt_g(v[c.terms().len()]));
        }
        s.push('\n');
    }
    s
}

pub use crate::diag::fmt_g;
