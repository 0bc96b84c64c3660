//! Semantic checks and lowering: [`crate::ast::File`] → [`crate::ir::Program`].
//!
//! Each condition is expanded symbolically into a linear form
//! Σ coef_k·Quantity_k + rest. Products of field quantities, field quantities
//! inside functions or divisors, and the other misuses listed in
//! [`crate::Code`] are reported with their spans. All errors are collected.

use crate::ast::{self, BinOp, Expr, ExprKind, Item, StatementKind, Target};
use crate::diag::{did_you_mean, Code, Diagnostic, Diagnostics};
use crate::ir::*;
use crate::span::{LineIndex, Span};

/// The label of a nonlinear use of a field quantity inside a condition or a
/// load's value: such statements are lowered as nonlinear.
const NONLINEAR_LABEL: &str = "not linear in v, w, phi";

mod rotor;
pub use rotor::MAX_BLADES;

/// Most joints that may release one quantity (v', w' or phi) on a blade.
pub const MAX_JOINTS_PER_FIELD: usize = 8;

/// Names with a fixed meaning in the language.
pub const FIELD_NAMES: [&str; 4] = ["v", "w", "phi", "u"];
pub const RESULTANT_NAMES: [&str; 3] = ["M_eta", "M_zeta", "M_x"];

/// Parse and lower a text in one go.
pub fn compile(src: &str) -> Result<Program, Diagnostics> {
    let file = crate::parse(src)?;
    lower(src, &file)
}

/// Lower a parsed file. `src` is the text it was parsed from (for positions).
pub fn lower(src: &str, file: &ast::File) -> Result<Program, Diagnostics> {
    let mut cx = Cx::new(src);
    let mut conditions = Vec::new();
    let mut distributed = Vec::new();
    let mut station: Option<Scalar> = None;
    // Inside an `along span:` block (until the next `at`).
    let mut along = false;
    // Whether an `at` header has been seen (a failed one reported its own
    // error, so its statements are not reported again).
    let mut seen_at = false;
    for item in &file.items {
        match item {
            Item::Param(p) => cx.declare(p),
            Item::Rotor(r) => cx.rotor_decl(r, seen_at),
            Item::Hub(h) => cx.hub_decl(h, seen_at),
            Item::Translation(t) => cx.translation_decl(t, seen_at),
            Item::Tilt(t) => cx.tilt_decl(t, seen_at),
            Item::Blade(b) => cx.blade_decl(b, seen_at),
            Item::At(h) => {
                seen_at = true;
                along = false;
                station = cx.station(&h.station);
            }
            Item::Along(_) => {
                seen_at = true;
                along = true;
                station = None;
            }
            Item::Statement(s) if along => distributed.extend(cx.distributed(s)),
            Item::Statement(s) => match &station {
                Some(x) => conditions.extend(cx.statement(s, x.clone())),
                None => {
                    if !seen_at {
                        cx.errors.push(
                            Diagnostic::error(Code::StatementOutsideBlock, s.span, "condition outside an `at x = ...:` block")
                                .with_label("no station for this condition")
                                .with_help("open a block first, e.g. `at x = 0:`"),
                        );
                    }
                }
            },
        }
    }
    cx.check_sides(&conditions);
    cx.check_azimuths(&conditions, &distributed);
    let conditions = cx.expand_per_blade(conditions);
    if cx.errors.is_empty() {
        Ok(Program { rotor: cx.rotor, params: cx.params, joints: cx.joints, conditions, distributed, warnings: Vec::new() })
    } else {
        Err(Diagnostics(cx.errors))
    }
}

struct Cx<'s> {
    src: &'s str,
    index: LineIndex,
    params: Vec<Param>,
    errors: Vec<Diagnostic>,
    // The rest keeps lowering linear in the input size on hostile input
    // (tens of thousands of parameters, statements or errors).
    /// Parameter index by name.
    by_name: std::collections::HashMap<String, usize>,
    /// Parameter defaults so far (NaN when absent), for evaluating defaults.
    defaults: Vec<f64>,
    /// line:col of each parameter's declaration.
    param_pos: Vec<(usize, usize)>,
    /// Last position asked of [`Cx::line_col`]: (byte offset, line, col).
    cursor: (usize, usize, usize),
    /// "Did you mean" searches done so far (capped at [`MAX_SUGGESTIONS`]).
    suggestions: usize,
    /// Joints so far.
    joints: Vec<Joint>,
    /// The rotor declared (`rotor: N blades`) and its hub coordinates so far.
    rotor: Option<Rotor>,
}

/// Unknown names beyond this many get no "did you mean" search (each search
/// is over every name in scope).
const MAX_SUGGESTIONS: usize = 100;

/// A linear form under construction.
#[derive(Debug, Clone)]
struct Lin {
    terms: Vec<Term>,
    rest: Scalar,
}

impl Lin {
    fn constant(s: Scalar) -> Lin {
        Lin { terms: Vec::new(), rest: s }
    }
    fn is_constant(&self) -> bool {
        self.terms.is_empty()
    }
    fn scale(mut self, c: &Scalar) -> Lin {
        for t in &mut self.terms {
            t.coef = Scalar::bin(BinOp::Mul, c.clone(), std::mem::replace(&mut t.coef, Scalar::zero()));
        }
        self.rest = Scalar::bin(BinOp::Mul, c.clone(), self.rest);
        self
    }
    fn divide(mut self, c: &Scalar) -> Lin {
        for t in &mut self.terms {
            t.coef = Scalar::bin(BinOp::Div, std::mem::replace(&mut t.coef, Scalar::zero()), c.clone());
        }
        self.rest = Scalar::bin(BinOp::Div, self.rest, c.clone());
        self
    }
    fn add(mut self, other: Lin, sign: f64) -> Lin {
        for t in other.terms {
            let coef = if sign < 0.0 { Scalar::negate(t.coef) } else { t.coef };
            match self.terms.iter_mut().find(|s| s.quantity == t.quantity && s.member == t.member) {
                Some(s) => s.coef = Scalar::bin(BinOp::Add, std::mem::replace(&mut s.coef, Scalar::zero()), coef),
                None => self.terms.push(Term { coef, ..t }),
            }
        }
        let op = if sign < 0.0 { BinOp::Sub } else { BinOp::Add };
        self.rest = Scalar::bin(op, self.rest, other.rest);
        self
    }
}

enum Resolved {
    /// Hub coordinate k of the rotor.
    Hub(u32),
    Field(Field),
    Resultant(QuantityKind),
    Blade(BladeSym),
    Param(usize),
    Pi,
    /// `psi`: a blade's azimuth.
    Psi,
}

impl<'s> Cx<'s> {
    fn new(src: &'s str) -> Cx<'s> {
        Cx {
            src,
            index: LineIndex::new(src),
            params: Vec::new(),
            errors: Vec::new(),
            by_name: std::collections::HashMap::new(),
            defaults: Vec::new(),
            param_pos: Vec::new(),
            cursor: (0, 1, 1),
            suggestions: 0,
            joints: Vec::new(),
            rotor: None,
        }
    }

    /// 1-based line:col of byte offset `at`. Positions are asked in source
    /// order, so the column is counted on from the previous position when it
    /// is on the same line: linear overall even on a single 1 MB line.
    fn line_col(&mut self, at: usize) -> (usize, usize) {
        let at = at.min(self.src.len());
        let (c_at, c_line, c_col) = self.cursor;
        let lc = match self.src.get(c_at..at) {
            Some(gap) if !gap.contains('\n') => (c_line, c_col + gap.chars().count()),
            _ => self.index.line_col(self.src, at),
        };
        self.cursor = (at, lc.0, lc.1);
        lc
    }

    fn all_names(&self) -> Vec<&str> {
        let mut v: Vec<&str> = FIELD_NAMES.iter().chain(RESULTANT_NAMES.iter()).copied().collect();
        v.extend(BladeSym::ALL.iter().map(|b| b.name()));
        v.extend(self.params.iter().map(|p| p.name.as_str()));
        if let Some(r) = &self.rotor {
            v.extend(r.hub.iter().map(|h| h.name.as_str()));
            v.extend(r.translation.iter().flat_map(|t| t.names.iter().map(String::as_str)));
        }
        v.push("pi");
        v
    }

    fn reserved(name: &str) -> bool {
        FIELD_NAMES.contains(&name)
            || RESULTANT_NAMES.contains(&name)
            || BladeSym::from_name(name).is_some()
            || Func::from_name(name).is_some()
            || matches!(name, "pi" | "psi" | "dot" | "ddot" | "deg" | "rad" | "table")
    }

    fn declare(&mut self, p: &ast::ParamDecl) {
        let name = &p.name.name;
        if Self::reserved(name) {
            self.errors.push(
                Diagnostic::error(Code::ReservedName, p.name.span, format!("`{name}` is a reserved name"))
                    .with_label("cannot be a parameter")
                    .with_help(
                        "field quantities, resultants, blade symbols, functions, `pi`, `x`, `t`, `omega`, `deg` and `rad` are reserved",
                    ),
            );
            return;
        }
        if let Some(&prev) = self.by_name.get(name) {
            let (l, c) = self.param_pos[prev];
            self.errors.push(
                Diagnostic::error(Code::DuplicateParam, p.name.span, format!("parameter `{name}` is declared twice"))
                    .with_label("second declaration")
                    .with_help(format!("the first declaration is at {l}:{c}; remove one or rename it")),
            );
            return;
        }
        let default = p.default.as_ref().and_then(|e| {
            let lin = self.lin(e, Ctx::ParamDefault)?;
            let mut names = Vec::new();
            lin.rest.params_used(&mut names);
            if let Some(&i) = names.iter().find(|&&i| self.params[i].default.is_none()) {
                self.errors.push(
                    Diagnostic::error(
                        Code::BadParamDefault,
                        e.span,
                        format!("default of `{name}` uses `{}`, which has no default", self.params[i].name),
                    )
                    .with_label("not a constant"),
                );
                return None;
            }
            let v = lin.rest.eval(&self.defaults, &[f64::NAN; BladeSym::COUNT]);
            if !v.is_finite() {
                self.errors.push(
                    Diagnostic::error(Code::NonFinite, e.span, format!("default of `{name}` is not finite ({v})"))
                        .with_label("evaluates to a non-finite value"),
                );
                return None;
            }
            Some(v)
        });
        let pos = self.line_col(p.name.span.start);
        self.by_name.insert(name.clone(), self.params.len());
        self.defaults.push(default.unwrap_or(f64::NAN));
        self.param_pos.push(pos);
        let unit = p.default.as_ref().and_then(literal_unit);
        self.params.push(Param { name: name.clone(), default, unit, span: p.name.span });
    }

    fn station(&mut self, e: &Expr) -> Option<Scalar> {
        let lin = self.lin(e, Ctx::Station)?;
        if let Scalar::Num(v) = lin.rest {
            if v < 0.0 {
                self.errors.push(
                    Diagnostic::error(Code::BadStation, e.span, format!("station x = {v} is outside the blade [0, L]"))
                        .with_label("negative station")
                        .with_help("x runs from 0 at the root to L at the tip"),
                );
                return None;
            }
        }
        Some(lin.rest)
    }

    fn target(&mut self, t: &Target) -> Option<Quantity> {
        self.no_index(t.blade)?;
        let name = t.name.name.as_str();
        let field = match name {
            "v" => Field::V,
            "w" => Field::W,
            "phi" => Field::Phi,
            "u" => Field::U,
            _ => {
                self.errors.push(
                    Diagnostic::error(Code::BadLoadTarget, t.span, format!("a load acts on a field quantity, not on `{name}`"))
                        .with_label("not v, w, phi or u")
                        .with_help("write the quantity the load does work on: v, w, phi, u or an x-derivative such as w'"),
                );
                return None;
            }
        };
        self.check_order(field, t.primes, t.span)?;
        Some(Quantity::field(field, t.primes as u8).with_side(t.side))
    }

    fn check_order(&mut self, f: Field, primes: u32, span: Span) -> Option<()> {
        if primes > f.max_x_order() as u32 {
            self.errors.push(
                Diagnostic::error(
                    Code::DerivativeOrder,
                    span,
                    format!(
                        "`{}{}` is beyond the highest x-derivative of {} ({}{})",
                        f.name(),
                        "'".repeat(primes as usize),
                        f.name(),
                        f.name(),
                        "'".repeat(f.max_x_order() as usize)
                    ),
                )
                .with_label("derivative order too high")
                .with_help(format!(
                    "{} is defined up to {}{}: the basis recovers v and w to the third x-derivative, phi to the second, u to the first",
                    f.name(),
                    f.name(),
                    "'".repeat(f.max_x_order() as usize)
                )),
            );
            return None;
        }
        Some(())
    }

    /// A joint statement: the joint itself, and its options as loads on
    /// `jump(Q)` (docs/dsl.md, "Joints").
    fn joint(&mut self, s: &ast::Statement, station: Scalar) -> Vec<Condition> {
        let (kind, field, options): (JointKind, Field, &[(ast::JointOption, Expr, Span)]) = match &s.kind {
            StatementKind::Joint { kind, options } => {
                let f = match kind {
                    JointKind::FlapHinge => Field::W,
                    JointKind::LagHinge => Field::V,
                    _ => Field::Phi,
                };
                (*kind, f, options)
            }
            StatementKind::Release { target } => {
                if !["v", "w", "phi"].contains(&target.name.name.as_str()) {
                    self.errors.push(
                        Diagnostic::error(Code::BadJoint, target.span, format!("`release {target}` is not a joint"))
                            .with_label("cannot be released")
                            .with_help("a joint releases the lag slope `v'`, the flap slope `w'` or the twist `phi`: `release w'`"),
                    );
                    return Vec::new();
                }
                let Some(q) = self.target(target) else { return Vec::new() };
                let QuantityKind::Field(f) = q.kind else { return Vec::new() };
                if q.side != Side::Plain || q.x_order != Joint::order(f) {
                    self.errors.push(
                        Diagnostic::error(Code::BadJoint, target.span, format!("`release {target}` is not a joint"))
                            .with_label("cannot be released")
                            .with_help("a joint releases the lag slope `v'`, the flap slope `w'` or the twist `phi`: `release w'`, or write `flap hinge`, `lag hinge`, `pitch joint`"),
                    );
                    return Vec::new();
                }
                (JointKind::Release, f, &[])
            }
            _ => unreachable!("joint() is called for joint statements"),
        };
        // A joint at x = 0 is a root hinge: the root's slope (twist) is
        // free, its spring and damper load it in the energy and in its
        // natural condition (Eq. 29), as a joint's load its jump.
        let root = matches!(station, Scalar::Num(v) if v <= 0.0);
        if root && kind == JointKind::Release {
            return Vec::new();
        }
        if let Some(j) = self.joints.iter().find(|j| !root && j.field == field && j.station == station) {
            let (l, c) = (j.line, j.col);
            self.errors.push(
                Diagnostic::error(Code::BadJoint, s.span, format!("a second joint releases {} at this station", Joint::order_name(field)))
                    .with_label("duplicate joint")
                    .with_help(format!("the first is at {l}:{c}; one joint per quantity and station")),
            );
            return Vec::new();
        }
        if !root && self.joints.iter().filter(|j| j.field == field).count() >= MAX_JOINTS_PER_FIELD {
            self.errors.push(
                Diagnostic::error(
                    Code::BadJoint,
                    s.span,
                    format!("more than {MAX_JOINTS_PER_FIELD} joints release {}", Joint::order_name(field)),
                )
                .with_label("too many joints")
                .with_help("each joint adds one coordinate; merge joints that sit at the same place"),
            );
            return Vec::new();
        }
        let (line, col) = self.line_col(s.span.start);
        if !root {
            self.joints.push(Joint {
                kind,
                field,
                station: station.clone(),
                span: s.span,
                line,
                col,
                text: self.src[s.span.range()].to_string(),
            });
        }
        let side = if root { Side::Plain } else { Side::Jump };
        let q = Quantity::field(field, Joint::order(field)).with_side(side);
        let mut out = Vec::new();
        let mut seen: Vec<ast::JointOption> = Vec::new();
        // The joint's natural condition, imposed as a constraint (as a root
        // spring's is, paper Eq. 29): the moment on both sides is the one the
        // spring, damper and moment carry,
        //   flap:  M_eta + k·jump(w') + c·dot(jump(w')) = M
        //   lag:   M_zeta − k·jump(v') − c·dot(jump(v')) = −M
        //   pitch: M_x − k·jump(phi) − c·dot(jump(phi)) = −M.
        // `release Q` is the bare joint: no condition.
        let natural = kind != JointKind::Release;
        let (moment, sign) = match field {
            Field::W => (QuantityKind::MEta, 1.0),
            Field::V => (QuantityKind::MZeta, -1.0),
            // No joint is on u (`release u` is refused above).
            Field::Phi | Field::U => (QuantityKind::MX, -1.0),
        };
        let mut nat_terms = vec![Term::new(Quantity::resultant(moment), Scalar::Num(1.0), s.span)];
        let mut nat_rest = Scalar::zero();
        let mut nat_text: Vec<String> = Vec::new();
        for (opt, e, ospan) in options {
            if seen.contains(opt) {
                self.errors.push(
                    Diagnostic::error(Code::BadJoint, *ospan, "this joint option is given twice")
                        .with_label("second time")
                        .with_help("give each of `spring`, `damper` and `moment` at most once; add rates inside the expression"),
                );
                continue;
            }
            seen.push(*opt);
            let Some(v) = self.lin(e, Ctx::Coefficient) else { continue };
            let signed = |x: Scalar| if sign < 0.0 { Scalar::negate(x) } else { x };
            match opt {
                ast::JointOption::Spring => {
                    nat_terms.push(Term::new(q, signed(v.rest.clone()), *ospan));
                    nat_text.push(format!("{} ({e})*{q}", if sign < 0.0 { "-" } else { "+" }));
                }
                ast::JointOption::Damper => {
                    nat_terms.push(Term::new(q.with_t_order(1), signed(v.rest.clone()), *ospan));
                    nat_text.push(format!("{} ({e})*dot({q})", if sign < 0.0 { "-" } else { "+" }));
                }
                // lhs − rhs = 0 with rhs = sign·M.
                ast::JointOption::Moment => nat_rest = Scalar::negate(signed(v.rest.clone())),
            }
            let (word, terms, rest) = match opt {
                ast::JointOption::Spring => ("spring", vec![Term::new(q, Scalar::negate(v.rest), *ospan)], Scalar::zero()),
                ast::JointOption::Damper => ("damper", vec![Term::new(q.with_t_order(1), Scalar::negate(v.rest), *ospan)], Scalar::zero()),
                ast::JointOption::Moment => ("moment", Vec::new(), v.rest),
            };
            let (line, col) = self.line_col(ospan.start);
            let text = match opt {
                ast::JointOption::Moment => format!("load on {q} = {e}"),
                _ => format!("{word} {e} on {q}"),
            };
            out.push(Condition {
                nonlinear: None,
                kind: ConditionKind::Load { target: q },
                station: station.clone(),
                body: Body::Linear { terms, rest },
                span: *ospan,
                line,
                col,
                text,
            });
        }
        if natural {
            let rhs = match seen.iter().find(|o| **o == ast::JointOption::Moment) {
                Some(_) => {
                    let m = options.iter().find(|o| o.0 == ast::JointOption::Moment).map(|o| o.1.to_string()).unwrap_or_default();
                    if sign < 0.0 {
                        format!("-({m})")
                    } else {
                        m
                    }
                }
                None => "0".into(),
            };
            let name = match moment {
                QuantityKind::MEta => "M_eta",
                QuantityKind::MZeta => "M_zeta",
                _ => "M_x",
            };
            out.push(Condition {
                nonlinear: None,
                kind: ConditionKind::Constraint,
                station,
                body: Body::Linear { terms: nat_terms, rest: nat_rest },
                span: s.span,
                line,
                col,
                text: format!("{} = {rhs}", std::iter::once(name.to_string()).chain(nat_text).collect::<Vec<_>>().join(" ")),
            });
        }
        out
    }

    /// At a joint's station, a quantity that jumps there must name its side
    /// (`inboard(w')`, `outboard(w')`, `jump(w')`), and a side is only
    /// meaningful where a joint is. Stations are compared as written; the
    /// assembly compares their values too.
    fn check_sides(&mut self, conditions: &[Condition]) {
        for c in conditions {
            let joints: Vec<&Joint> = self.joints.iter().filter(|j| j.station == c.station).collect();
            let target = match c.kind {
                ConditionKind::Load { target } => Some((target, c.span)),
                ConditionKind::Constraint | ConditionKind::Combination { .. } => None,
            };
            for (q, span) in c.terms().iter().map(|t| (t.quantity, t.span)).chain(target) {
                let QuantityKind::Field(f) = q.kind else { continue };
                if q.side == Side::Plain {
                    if let Some(j) = joints.iter().find(|j| j.field == f && q.x_order == Joint::order(f)) {
                        let base = Quantity { t_order: 0, ..q };
                        self.errors.push(
                            Diagnostic::error(
                                Code::AmbiguousAtJoint,
                                span,
                                format!("`{base}` jumps at the {} of {}:{}: say which side", j.kind.name(), j.line, j.col),
                            )
                            .with_label("two values here")
                            .with_help(format!("write `inboard({base})`, `outboard({base})` or `jump({base})`")),
                        );
                    }
                }
            }
        }
    }

    /// A statement of an `along span:` block: `load on Q = EXPR`, EXPR in x,
    /// t, omega, parameters and blade symbols, and linear in the field
    /// quantities at x with coefficients free of time.
    fn distributed(&mut self, s: &ast::Statement) -> Option<Distributed> {
        let StatementKind::Load { target, value } = &s.kind else {
            self.errors.push(
                Diagnostic::error(Code::AlongSpan, s.span, "an `along span:` block holds distributed loads only")
                    .with_label("not `load on Q = EXPR`")
                    .with_help("write `load on w = EXPR` with EXPR in x and t; conditions, springs, dampers, masses and joints belong in an `at x = ...:` block"),
            );
            return None;
        };
        let q = self.target(target);
        let lin = self.lin(value, Ctx::Load);
        let (q, lin) = (q?, lin?);
        self.linear_on_rotor(&lin)?;
        if q.side != Side::Plain {
            self.errors.push(
                Diagnostic::error(Code::AlongSpan, target.span, "a distributed load acts on a plain quantity")
                    .with_label("a side of a joint")
                    .with_help("a distributed load acts along the whole span: write `load on w = ...`"),
            );
            return None;
        }
        if let Some(t) = lin.terms.iter().find(|t| t.quantity.side != Side::Plain) {
            self.errors.push(
                Diagnostic::error(Code::AlongSpan, t.span, format!("a distributed load cannot depend on `{}`", t.quantity))
                    .with_label("a side of a joint")
                    .with_help("a distributed load acts along the whole span, on the plain quantities at x: `load on w = -k*w`"),
            );
            return None;
        }
        if let Some(t) = lin.terms.iter().find(|t| t.coef.uses_time()) {
            self.errors.push(
                Diagnostic::error(Code::TimeCoefficient, t.span, format!("the coefficient of `{}` depends on time", t.quantity))
                    .with_label("a time-varying coefficient")
                    .with_help("`t` and `omega` may appear in a load's prescribed part, not in a coefficient of a field quantity (the system matrices are constant)"),
            );
            return None;
        }
        let (line, col) = self.line_col(s.span.start);
        Some(Distributed {
            target: q,
            terms: lin.terms,
            value: lin.rest,
            span: s.span,
            line,
            col,
            text: self.src[s.span.range()].to_string(),
        })
    }

    fn statement(&mut self, s: &ast::Statement, station: Scalar) -> Vec<Condition> {
        if matches!(s.kind, StatementKind::Joint { .. } | StatementKind::Release { .. }) {
            return self.joint(s, station);
        }
        self.condition(s, station).into_iter().collect()
    }

    fn condition(&mut self, s: &ast::Statement, station: Scalar) -> Option<Condition> {
        let (kind, body) = match &s.kind {
            StatementKind::Constraint { lhs, rhs } => {
                let mark = self.errors.len();
                let (l, r) = (self.lin(lhs, Ctx::Condition), self.lin(rhs, Ctx::Condition));
                if (l.is_none() || r.is_none()) && self.only_nonlinear_since(mark) {
                    self.errors.truncate(mark);
                    return self.nonlinear_condition(s, station, ConditionKind::Constraint, lhs, Some(rhs));
                }
                let lin = l?.add(r?, -1.0);
                self.rotor_terms(&lin, s.span)?;
                if lin.is_constant() {
                    self.errors.push(
                        Diagnostic::error(Code::NoFieldQuantity, s.span, "this condition has no field quantity")
                            .with_label("constrains nothing")
                            .with_help("a condition relates v, w, phi (or M_eta, M_zeta, M_x) at the station"),
                    );
                    return None;
                }
                if let Some(t) = lin.terms.iter().find(|t| t.quantity.t_order >= 2) {
                    self.errors.push(
                        Diagnostic::error(Code::DdotInConstraint, t.span, "`ddot` is not allowed in a condition")
                            .with_label("second time derivative")
                            .with_help("Eq. 2 has only q and q'; a mass belongs in a load: `mass M on Q`"),
                    );
                    return None;
                }
                (ConditionKind::Constraint, lin)
            }
            StatementKind::OnCombination { word, rate, on } => self.combination(s, *word, rate, on)?,
            StatementKind::Spring { rate, target } | StatementKind::Damper { rate, target } | StatementKind::Mass { rate, target }
                if target.blade.is_some() || self.hub_index(&target.name.name).is_some() =>
            {
                let word = match s.kind {
                    StatementKind::Spring { .. } => Rate::Spring,
                    StatementKind::Damper { .. } => Rate::Damper,
                    _ => Rate::Mass,
                };
                let on = Expr {
                    kind: ExprKind::Name { ident: target.name.clone(), primes: target.primes, blade: target.blade },
                    span: target.span,
                };
                self.combination(s, word, rate, &on)?
            }
            StatementKind::Spring { rate, target } | StatementKind::Damper { rate, target } | StatementKind::Mass { rate, target } => {
                let t_order = match s.kind {
                    StatementKind::Spring { .. } => 0,
                    StatementKind::Damper { .. } => 1,
                    _ => 2,
                };
                let q = self.target(target);
                let k = self.lin(rate, Ctx::Coefficient);
                let (q, k) = (q?, k?);
                let lin =
                    Lin { terms: vec![Term::new(q.with_t_order(t_order), Scalar::negate(k.rest), target.span)], rest: Scalar::zero() };
                (ConditionKind::Load { target: q }, lin)
            }
            StatementKind::Load { target, value } => {
                if let Some(ix) = target.blade {
                    self.rotor_error(
                        ix.span,
                        "a load on one blade's quantity",
                        "a rotor's load",
                        "a load without an index acts on every blade; between blades and the hub write `spring`, `damper` or `mass` on the combination",
                    );
                    return None;
                }
                let q = self.target(target)?;
                let mark = self.errors.len();
                let lin = self.lin(value, Ctx::Load);
                if let Some(l) = &lin {
                    if let Some(t) = l.terms.iter().find(|t| t.member != Member::Every) {
                        self.rotor_error(
                            t.span,
                            "a load that depends on another blade or the hub",
                            "a rotor's quantity",
                            "a load's value holds the blade's own quantities; between blades and the hub write `spring`, `damper` or `mass` on the combination",
                        );
                        return None;
                    }
                }
                if lin.is_none() && self.only_nonlinear_since(mark) {
                    self.errors.truncate(mark);
                    return self.nonlinear_condition(s, station, ConditionKind::Load { target: q }, value, None);
                }
                (ConditionKind::Load { target: q }, lin?)
            }
            StatementKind::Joint { .. } | StatementKind::Release { .. } => unreachable!("joints are lowered by joint()"),
        };
        if let Some(t) = body.terms.iter().find(|t| t.coef.uses_time()) {
            self.errors.push(
                Diagnostic::error(Code::TimeCoefficient, t.span, format!("the coefficient of `{}` depends on time", t.quantity))
                    .with_label("a time-varying coefficient")
                    .with_help("`t` and `omega` may appear in a load's value and in a condition's right-hand side, not in a coefficient of v, w, phi or a moment (the system matrices are constant)"),
            );
            return None;
        }
        let (line, col) = self.line_col(s.span.start);
        Some(Condition {
            nonlinear: None,
            kind,
            station,
            body: Body::Linear { terms: body.terms, rest: body.rest },
            span: s.span,
            line,
            col,
            text: self.src[s.span.range()].to_string(),
        })
    }

    /// True when an error since `mark` is a nonlinear use of a field
    /// quantity: the statement is lowered again as nonlinear, which reports
    /// its other errors itself.
    fn only_nonlinear_since(&self, mark: usize) -> bool {
        self.errors[mark..].iter().any(|d| d.code == Code::NonLinear && d.label == NONLINEAR_LABEL)
    }

    /// A condition (`lhs − rhs`) or load (`value`) that is nonlinear in
    /// field quantities: its expression tree, its Jacobian
    /// ([`crate::jacobian::nonlinear`]), and as its body the linearization
    /// about Q = 0.
    fn nonlinear_condition(
        &mut self,
        s: &ast::Statement,
        station: Scalar,
        kind: ConditionKind,
        lhs: &Expr,
        rhs: Option<&Expr>,
    ) -> Option<Condition> {
        let cx = if rhs.is_some() { Ctx::Condition } else { Ctx::Load };
        let mut quantities = Vec::new();
        let l = self.nexpr(lhs, cx, &mut quantities);
        let r = rhs.map(|r| self.nexpr(r, cx, &mut quantities));
        let residual = match (l, r) {
            (Some(l), None) => l,
            (Some(l), Some(Some(r))) => NExpr::bin(BinOp::Sub, l, r),
            _ => return None,
        };
        if let Some(q) = quantities.iter().find(|q| q.t_order >= 2) {
            let what = if rhs.is_some() { "a condition" } else { "a nonlinear load" };
            self.errors.push(
                Diagnostic::error(Code::DdotInConstraint, s.span, format!("`{q}` in {what}"))
                    .with_label("second time derivative")
                    .with_help("a nonlinear condition or load holds q and q' only; a mass belongs in a linear load: `mass M on Q`"),
            );
            return None;
        }
        let nl = crate::jacobian::nonlinear(quantities, residual);
        if let Some(k) = nl.jacobian.iter().position(|j| j.uses_time()) {
            self.errors.push(
                Diagnostic::error(Code::TimeCoefficient, s.span, format!("the derivative by `{}` depends on time", nl.quantities[k]))
                    .with_label("a time-varying coefficient")
                    .with_help("`t` and `omega` may appear in terms without field quantities only (a load's value, a right-hand side)"),
            );
            return None;
        }
        let terms = nl.quantities.iter().zip(&nl.jacobian).map(|(q, j)| Term::new(*q, j.at_zero(), s.span)).collect();
        let rest = nl.residual.at_zero();
        let (line, col) = self.line_col(s.span.start);
        Some(Condition {
            kind,
            station,
            body: Body::Linear { terms, rest },
            nonlinear: Some(nl),
            span: s.span,
            line,
            col,
            text: self.src[s.span.range()].to_string(),
        })
    }

    /// An expression tree over field quantities. Time derivatives and sides
    /// apply to linear arguments only (`dot(phi)`, not `dot(phi^2)`).
    fn nexpr(&mut self, e: &Expr, cx: Ctx, qs: &mut Vec<Quantity>) -> Option<NExpr> {
        let index = |q: Quantity, qs: &mut Vec<Quantity>| match qs.iter().position(|p| *p == q) {
            Some(k) => k,
            None => {
                qs.push(q);
                qs.len() - 1
            }
        };
        Some(match &e.kind {
            ExprKind::Number { value, .. } => NExpr::Num(*value),
            ExprKind::Paren(a) => self.nexpr(a, cx, qs)?,
            ExprKind::Neg(a) => NExpr::negate(self.nexpr(a, cx, qs)?),
            ExprKind::Name { .. } => {
                let l = self.lin(e, cx)?;
                self.linear_on_rotor(&l)?;
                let mut out = NExpr::from_scalar(&l.rest);
                for t in l.terms {
                    let k = index(t.quantity, qs);
                    out = NExpr::bin(BinOp::Add, out, NExpr::bin(BinOp::Mul, NExpr::from_scalar(&t.coef), NExpr::Q(k)));
                }
                out
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let (a, b) = (self.nexpr(lhs, cx, qs), self.nexpr(rhs, cx, qs));
                NExpr::bin(*op, a?, b?)
            }
            ExprKind::Call { func, args } => {
                let n = func.name.as_str();
                if n == "dot" || n == "ddot" || Side::from_function(n).is_some() || args.len() != 1 {
                    // Linear in its argument (or an error lin reports).
                    let l = self.lin(e, cx)?;
                    self.linear_on_rotor(&l)?;
                    let mut out = NExpr::from_scalar(&l.rest);
                    for t in l.terms {
                        let k = index(t.quantity, qs);
                        out = NExpr::bin(BinOp::Add, out, NExpr::bin(BinOp::Mul, NExpr::from_scalar(&t.coef), NExpr::Q(k)));
                    }
                    return Some(out);
                }
                let Some(f) = Func::from_name(n) else {
                    // lin reports the unknown function with its hints.
                    self.lin(e, cx)?;
                    return None;
                };
                NExpr::call(f, self.nexpr(&args[0], cx, qs)?)
            }
        })
    }

    /// `table(arg, x_1, y_1, …, x_n, y_n)`: piecewise linear in arg (free of
    /// field quantities) through n ≥ 2 points of numbers, x increasing, 0
    /// outside [x_1, x_n].
    fn table(&mut self, e: &Expr, args: &[Expr], cx: Ctx) -> Option<Lin> {
        let bad = |this: &mut Self, span: Span, msg: String, label: &str| {
            this.errors.push(Diagnostic::error(Code::BadCall, span, msg).with_label(label).with_help(
                "write `table(x, x1, y1, x2, y2, …)`: two or more points (numbers, x increasing), linear between them and 0 outside",
            ));
            None
        };
        if args.len() < 5 || args.len().is_multiple_of(2) {
            return bad(
                self,
                e.span,
                format!("`table` takes an argument and two or more points (x, y), found {} argument(s)", args.len()),
                "wrong number of arguments",
            );
        }
        let arg = self.lin(&args[0], cx)?;
        if !arg.is_constant() {
            return self.nonlinear(args[0].span, "a field quantity inside `table`");
        }
        let mut points = Vec::with_capacity(args.len() / 2);
        for pair in args[1..].chunks(2) {
            let mut xy = [0.0; 2];
            for (slot, a) in xy.iter_mut().zip(pair) {
                match self.lin(a, cx)?.rest {
                    Scalar::Num(v) if v.is_finite() => *slot = v,
                    _ => return bad(self, a.span, "a table's points are numbers".into(), "not a number"),
                }
            }
            if points.last().is_some_and(|&(x, _): &(f64, f64)| xy[0] <= x) {
                return bad(
                    self,
                    pair[0].span,
                    format!("the table's stations must increase: {} follows {}", xy[0], points.last().unwrap().0),
                    "not increasing",
                );
            }
            points.push((xy[0], xy[1]));
        }
        Some(Lin::constant(Scalar::table(arg.rest, points)))
    }

    fn resolve(&mut self, id: &ast::Ident, cx: Ctx) -> Option<Resolved> {
        let n = id.name.as_str();
        let r = match n {
            "v" => Resolved::Field(Field::V),
            "w" => Resolved::Field(Field::W),
            "phi" => Resolved::Field(Field::Phi),
            "u" => Resolved::Field(Field::U),
            "M_eta" => Resolved::Resultant(QuantityKind::MEta),
            "M_zeta" => Resolved::Resultant(QuantityKind::MZeta),
            "M_x" => Resolved::Resultant(QuantityKind::MX),
            "pi" => Resolved::Pi,
            "psi" => Resolved::Psi,
            _ => {
                if let Some(k) = self.hub_index(n) {
                    Resolved::Hub(k)
                } else if let Some(&i) = self.by_name.get(n) {
                    Resolved::Param(i)
                } else if let Some(b) = BladeSym::from_name(n) {
                    Resolved::Blade(b)
                } else {
                    let mut d = Diagnostic::error(Code::UnknownName, id.span, format!("unknown name `{}`", crate::diag::excerpt(n)))
                        .with_label("not declared");
                    self.suggestions += 1;
                    let names = if self.suggestions <= MAX_SUGGESTIONS { self.all_names() } else { Vec::new() };
                    d.help = Some(match did_you_mean(n, names.iter().copied()) {
                        Some(s) => format!("did you mean `{s}`?"),
                        None if Func::from_name(n).is_some() || n == "dot" || n == "ddot" => format!("`{n}` is a function: write `{n}(...)`"),
                        None => format!("declare it with `param {} = VALUE`, or use one of: v, w, phi, u, M_eta, M_zeta, M_x, L, Omega, EI_flap, EI_lag, GJ, m, I_chord, I_flap, x, t, omega, pi", crate::diag::excerpt(n)),
                    });
                    self.errors.push(d);
                    return None;
                }
            }
        };
        let bad = match (&r, cx) {
            (Resolved::Field(_) | Resolved::Resultant(_) | Resolved::Hub(_), Ctx::Station | Ctx::ParamDefault | Ctx::Coefficient) => true,
            (Resolved::Blade(b), Ctx::Station) => *b != BladeSym::L,
            (Resolved::Blade(_), Ctx::ParamDefault) => true,
            (Resolved::Psi, Ctx::Station | Ctx::ParamDefault | Ctx::Coefficient | Ctx::Load) => true,
            _ => false,
        };
        if let (Resolved::Blade(b), Ctx::Coefficient) = (&r, cx) {
            if b.is_time() {
                self.errors.push(
                    Diagnostic::error(Code::TimeCoefficient, id.span, format!("a rate cannot depend on `{n}`"))
                        .with_label("a time-varying rate")
                        .with_help("spring, damper and mass rates are constant; `t` and `omega` may appear in a load's value and in a condition's right-hand side"),
                );
                return None;
            }
        }
        if bad {
            let what = match cx {
                _ if matches!(r, Resolved::Psi) => "`psi` is a blade's azimuth: it appears in a rotor's conditions between blades and the hub (`phi = theta_0 + theta_1c*cos(psi) + theta_1s*sin(psi)`)",
                Ctx::Station => "a station is an expression of numbers, parameters and L",
                Ctx::ParamDefault => "a parameter default is a constant: numbers, `pi` and earlier parameters",
                _ => "a spring, damper or mass rate is a coefficient: it cannot contain field quantities",
            };
            self.errors.push(
                Diagnostic::error(
                    if matches!(r, Resolved::Psi) {
                        Code::Rotor
                    } else if cx == Ctx::Station {
                        Code::BadStation
                    } else if cx == Ctx::ParamDefault {
                        Code::BadParamDefault
                    } else {
                        Code::NonLinear
                    },
                    id.span,
                    format!("`{n}` cannot appear here"),
                )
                .with_label("not allowed here")
                .with_help(what),
            );
            return None;
        }
        Some(r)
    }

    fn nonlinear(&mut self, span: Span, what: &str) -> Option<Lin> {
        self.errors.push(
            Diagnostic::error(Code::NonLinear, span, format!("non-linear use of a field quantity: {what}"))
                .with_label(NONLINEAR_LABEL)
                .with_help(
                    "a condition or a load's value may be nonlinear, but `dot`, `ddot` and the sides of a joint apply to linear expressions (write `dot(w)*phi + w*dot(phi)` for `dot(w*phi)`)",
                ),
        );
        None
    }

    /// Expand `e` into a linear form.
    fn lin(&mut self, e: &Expr, cx: Ctx) -> Option<Lin> {
        match &e.kind {
            ExprKind::Number { value, .. } => Some(Lin::constant(Scalar::Num(*value))),
            ExprKind::Paren(a) => self.lin(a, cx),
            ExprKind::Neg(a) => {
                let l = self.lin(a, cx)?;
                Some(l.scale(&Scalar::Num(-1.0)))
            }
            ExprKind::Name { ident, primes, blade } => {
                let r = self.resolve(ident, cx)?;
                if matches!(r, Resolved::Psi) {
                    return self.azimuth(e.span, *primes, *blade).map(Lin::constant);
                }
                let member = self.member(ident, &r, *blade)?;
                let q = match r {
                    Resolved::Hub(_) if *primes > 0 => {
                        self.errors.push(
                            Diagnostic::error(
                                Code::PrimesOnNonField,
                                e.span,
                                format!("hub coordinate `{}` cannot take x-derivatives", ident.name),
                            )
                            .with_label("primes here")
                            .with_help("a hub coordinate is one number; primes (x-derivatives) apply to v, w and phi"),
                        );
                        return None;
                    }
                    Resolved::Hub(_) => Quantity::resultant(QuantityKind::Hub),
                    Resolved::Field(f) => {
                        self.check_order(f, *primes, e.span)?;
                        Quantity::field(f, *primes as u8)
                    }
                    other => {
                        if *primes > 0 {
                            self.errors.push(
                                Diagnostic::error(Code::PrimesOnNonField, e.span, format!("`{}` cannot take x-derivatives", ident.name))
                                    .with_label("primes here")
                                    .with_help("primes (x-derivatives) apply to v, w and phi only"),
                            );
                            return None;
                        }
                        match other {
                            Resolved::Resultant(k) => Quantity::resultant(k),
                            Resolved::Blade(b) => return Some(Lin::constant(Scalar::Blade(b))),
                            Resolved::Param(i) => return Some(Lin::constant(Scalar::Param(i))),
                            Resolved::Pi => return Some(Lin::constant(Scalar::Num(std::f64::consts::PI))),
                            Resolved::Field(_) | Resolved::Hub(_) | Resolved::Psi => unreachable!("matched above"),
                        }
                    }
                };
                Some(Lin { terms: vec![Term { member, ..Term::new(q, Scalar::Num(1.0), e.span) }], rest: Scalar::zero() })
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let (a, b) = (self.lin(lhs, cx), self.lin(rhs, cx));
                let (a, b) = (a?, b?);
                match op {
                    BinOp::Add => Some(a.add(b, 1.0)),
                    BinOp::Sub => Some(a.add(b, -1.0)),
                    BinOp::Mul => match (a.is_constant(), b.is_constant()) {
                        (true, _) => Some(b.scale(&a.rest)),
                        (_, true) => Some(a.scale(&b.rest)),
                        _ => self.nonlinear(e.span, "a product of two field quantities"),
                    },
                    BinOp::Div => {
                        if b.is_constant() {
                            Some(a.divide(&b.rest))
                        } else {
                            self.nonlinear(rhs.span, "a field quantity as a divisor")
                        }
                    }
                    BinOp::Pow => {
                        if a.is_constant() && b.is_constant() {
                            Some(Lin::constant(Scalar::bin(BinOp::Pow, a.rest, b.rest)))
                        } else {
                            self.nonlinear(e.span, "a power of a field quantity")
                        }
                    }
                }
            }
            ExprKind::Call { func, args } if func.name == "table" => self.table(e, args, cx),
            ExprKind::Call { func, args } => {
                let n = func.name.as_str();
                if args.len() != 1 {
                    self.errors.push(
                        Diagnostic::error(Code::BadCall, e.span, format!("`{n}` takes one argument, found {}", args.len()))
                            .with_label("wrong number of arguments"),
                    );
                    return None;
                }
                let arg = &args[0];
                if let Some(side) = Side::from_function(n) {
                    if cx != Ctx::Condition && cx != Ctx::Load {
                        self.errors.push(
                            Diagnostic::error(Code::BadCall, e.span, format!("`{n}` cannot appear here"))
                                .with_label("a side of a joint outside a condition or load"),
                        );
                        return None;
                    }
                    let mut l = self.lin(arg, cx)?;
                    for t in &mut l.terms {
                        if t.quantity.kind == QuantityKind::Hub {
                            self.errors.push(
                                Diagnostic::error(Code::Rotor, e.span, format!("`{n}` of a hub coordinate"))
                                    .with_label("a hub coordinate has no sides")
                                    .with_help("sides belong to a blade quantity at a joint"),
                            );
                            return None;
                        }
                        if t.quantity.side != Side::Plain {
                            self.errors.push(
                                Diagnostic::error(Code::BadCall, e.span, format!("`{n}` of a quantity that already has a side"))
                                    .with_label("nested sides")
                                    .with_help("write one of inboard(Q), outboard(Q), jump(Q) around a plain quantity"),
                            );
                            return None;
                        }
                        t.quantity.side = side;
                    }
                    // A constant has no jump; its sides are itself.
                    if side == Side::Jump {
                        l.rest = Scalar::zero();
                    }
                    return Some(l);
                }
                if n == "dot" || n == "ddot" {
                    if cx != Ctx::Condition && cx != Ctx::Load {
                        self.errors.push(
                            Diagnostic::error(Code::BadCall, e.span, format!("`{n}` cannot appear here"))
                                .with_label("time derivative outside a condition or load"),
                        );
                        return None;
                    }
                    let by = if n == "dot" { 1 } else { 2 };
                    let mut l = self.lin(arg, cx)?;
                    for t in &mut l.terms {
                        t.quantity.t_order += by;
                        if t.quantity.t_order > 2 {
                            self.errors.push(
                                Diagnostic::error(Code::TimeDerivativeOrder, e.span, "time derivatives beyond the second are not defined")
                                    .with_label("third or higher time derivative"),
                            );
                            return None;
                        }
                    }
                    if l.rest.uses_time() {
                        self.errors.push(
                            Diagnostic::error(Code::BadCall, e.span, format!("`{n}` of a time-dependent expression"))
                                .with_label("differentiates a function of t")
                                .with_help("dot and ddot apply to field quantities; write the time derivative of a prescribed function out, e.g. `theta0*Omega*cos(Omega*t)`"),
                        );
                        return None;
                    }
                    // The constant part is time-invariant: its derivative is 0.
                    l.rest = Scalar::zero();
                    return Some(l);
                }
                let Some(f) = Func::from_name(n) else {
                    let names = Func::ALL.iter().map(|f| f.name()).chain(["table", "dot", "ddot", "jump", "inboard", "outboard"]);
                    let mut d =
                        Diagnostic::error(Code::UnknownName, func.span, format!("unknown function `{n}`")).with_label("not a function");
                    d.help = Some(match did_you_mean(n, names) {
                        Some(s) => format!("did you mean `{s}`?"),
                        None => "functions are sin, cos, tan, sqrt, exp, ln, abs, sign, table, dot, ddot, and jump, inboard, outboard at a joint".into(),
                    });
                    self.errors.push(d);
                    return None;
                };
                let l = self.lin(arg, cx)?;
                if !l.is_constant() {
                    return self.nonlinear(arg.span, &format!("a field quantity inside `{n}`"));
                }
                Some(Lin::constant(Scalar::call(f, l.rest)))
            }
        }
    }
}

/// Compile a probe `Q@x=X` of `simulate` and `respond` against the
/// parameters `params` of a program: Q one field quantity or resultant,
/// with its sides and time derivatives (`phi`, `dot(w')`, `jump(w')`,
/// `M_eta`), X a station in numbers, parameters and L.
pub fn compile_probe(text: &str, params: &[String]) -> Result<Probe, Diagnostics> {
    compile_probe_on(text, params, None)
}

/// [`compile_probe`] on a rotor of `rotor.0` blades whose hub coordinates
/// are named `rotor.1` (translations last, in the order of
/// [`Member::Hub`]), when given: Q may then be blade k's (`w[2]@x=L`,
/// `dot(v'[1])@x=0`) or a hub coordinate, which has no station (`x_h`,
/// `dot(teeter)`); the probe's [`Probe::member`] says whose.
pub fn compile_probe_on(text: &str, params: &[String], rotor: Option<(u32, &[String])>) -> Result<Probe, Diagnostics> {
    let bad = |span: Span, msg: String| {
        let help = if rotor.is_some() {
            "write a quantity and a station, e.g. `phi[1]@x=L`, `dot(w[2])@x=0.5*L` or `phi@x=L` (one per blade), or a hub coordinate alone (`x_h`)"
        } else {
            "write a quantity and a station, e.g. `phi@x=L`, `dot(w)@x=0.5*L` or `M_eta@x=0`"
        };
        Diagnostics(vec![Diagnostic::error(Code::BadProbe, span, msg).with_label("not a probe").with_help(help)])
    };
    let whole = Span::new(0, text.len());
    let (q_text, x_part) = match text.find('@') {
        Some(at) => (&text[..at], Some((at, &text[at + 1..]))),
        None if rotor.is_some() => (text, None),
        None => return Err(bad(whole, format!("`{}` has no `@x=` station", crate::diag::excerpt(text)))),
    };
    let x_text = match x_part {
        Some((at, rest)) => {
            let after_x = rest.trim_start().strip_prefix('x').map(str::trim_start).and_then(|r| r.strip_prefix('='));
            let Some(x_text) = after_x else {
                return Err(bad(Span::new(at, text.len()), "the station is written `@x=X`".into()));
            };
            Some(x_text)
        }
        None => None,
    };
    let q_expr = crate::parse::parse_expr(q_text)?;
    let x_expr = match x_text {
        Some(x_text) => {
            let x_off = text.len() - x_text.len();
            let x_expr = crate::parse::parse_expr(x_text).map_err(|d| d.shifted(x_off))?;
            Some(crate::parse::shift(x_expr, x_off as isize))
        }
        None => None,
    };
    let mut cx = Cx::new(text);
    cx.rotor = rotor.map(|(blades, hub)| Rotor {
        blades,
        hub: hub
            .iter()
            .map(|name| HubCoordinate {
                name: name.clone(),
                inertia: Scalar::zero(),
                spring: Scalar::zero(),
                damper: Scalar::zero(),
                span: whole,
                line: 1,
                col: 1,
                text: String::new(),
            })
            .collect(),
        translation: None,
        tilts: Vec::new(),
        rotation: None,
        differ: Vec::new(),
        span: whole,
        line: 1,
    });
    for name in params {
        cx.by_name.insert(name.clone(), cx.params.len());
        cx.defaults.push(f64::NAN);
        cx.param_pos.push((1, 1));
        cx.params.push(Param { name: name.clone(), default: None, unit: None, span: whole });
    }
    let lin = cx.lin(&q_expr, Ctx::Condition);
    let station = match &x_expr {
        Some(x) => cx.station(x),
        None => Some(Scalar::Num(0.0)),
    };
    if !cx.errors.is_empty() {
        return Err(Diagnostics(cx.errors));
    }
    let (Some(lin), Some(station)) = (lin, station) else {
        return Err(bad(whole, "not a probe".into()));
    };
    match lin.terms.as_slice() {
        [t] if t.coef == Scalar::Num(1.0) && lin.rest.is_zero() => match (t.member, &x_expr) {
            (Member::Hub(_), Some(x)) => Err(bad(
                Span::new(q_text.len(), x.span.end),
                "a hub coordinate has no station: write it alone, as `x_h` or `dot(teeter)`".into(),
            )),
            (Member::Blade(_) | Member::Every, None) => Err(bad(whole, format!("`{}` has no `@x=` station", crate::diag::excerpt(text)))),
            _ => Ok(Probe { quantity: t.quantity, station, member: t.member }),
        },
        _ => Err(bad(q_expr.span, format!("`{}` is not one field quantity", q_text.trim()))),
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ctx {
    Condition,
    Load,
    Coefficient,
    Station,
    ParamDefault,
}

/// The unit of a default written as a literal with a unit (`30 deg`,
/// `-0.5 rad`): the parameter's declared unit.
fn literal_unit(e: &Expr) -> Option<Unit> {
    match &e.kind {
        ExprKind::Number { unit, .. } => *unit,
        ExprKind::Neg(inner) => literal_unit(inner),
        _ => None,
    }
}
