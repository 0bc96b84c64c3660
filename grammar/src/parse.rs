//! Text → [`crate::ast::File`]. The pest grammar lives in `aux.pest`.

use crate::ast::*;
use crate::diag::{Code, Diagnostic, Diagnostics};
use crate::span::Span;
use pest::iterators::Pair;
use pest::pratt_parser::{Assoc, Op, PrattParser};
use pest::Parser as _;
use std::sync::OnceLock;

#[derive(pest_derive::Parser)]
#[grammar = "aux.pest"]
struct AuxParser;

/// Deepest expression tree accepted (parentheses, operator chains, calls).
/// Deeper input gets a clear nesting-limit error instead of exhausting the
/// stack in the parser or in later passes.
pub const MAX_DEPTH: usize = 200;

fn pratt() -> &'static PrattParser<Rule> {
    static P: OnceLock<PrattParser<Rule>> = OnceLock::new();
    P.get_or_init(|| {
        PrattParser::new()
            .op(Op::infix(Rule::add, Assoc::Left) | Op::infix(Rule::sub, Assoc::Left))
            .op(Op::infix(Rule::mul, Assoc::Left) | Op::infix(Rule::div, Assoc::Left))
            .op(Op::prefix(Rule::neg) | Op::prefix(Rule::pos))
            .op(Op::infix(Rule::pow, Assoc::Right))
    })
}

/// Parse a whole `.aux` text.
pub fn parse(src: &str) -> Result<File, Diagnostics> {
    if let Some(d) = nesting_precheck(src) {
        return Err(Diagnostics(vec![d]));
    }
    let mut pairs = AuxParser::parse(Rule::file, src).map_err(|e| Diagnostics(syntax_errors(src, e)))?;
    let file = pairs.next().expect("file rule always yields one pair");
    let mut items = Vec::new();
    let mut errors = Vec::new();
    for p in file.into_inner() {
        match p.as_rule() {
            Rule::sep | Rule::EOI => {}
            Rule::param_decl => match param_decl(p) {
                Ok(d) => items.push(Item::Param(d)),
                Err(e) => errors.push(e),
            },
            Rule::at_header => {
                let span = p.as_span().into();
                let e = p.into_inner().find(|q| q.as_rule() == Rule::expr).expect("at header has a station");
                match expr(e) {
                    Ok((station, _)) => items.push(Item::At(AtHeader { station, span })),
                    Err(e) => errors.push(e),
                }
            }
            Rule::along_header => items.push(Item::Along(p.as_span().into())),
            Rule::rotor_decl => items.push(Item::Rotor(rotor_decl(p))),
            Rule::hub_decl => match hub_decl(p) {
                Ok(h) => items.push(Item::Hub(h)),
                Err(e) => errors.push(e),
            },
            Rule::hub_translation => match translation_decl(p) {
                Ok(t) => items.push(Item::Translation(t)),
                Err(e) => errors.push(e),
            },
            Rule::hub_tilt => match tilt_decl(p) {
                Ok(t) => items.push(Item::Tilt(t)),
                Err(e) => errors.push(e),
            },
            Rule::blade_decl => match blade_decl(p) {
                Ok(b) => items.push(Item::Blade(b)),
                Err(e) => errors.push(e),
            },
            _ => match statement(p) {
                Ok(s) => items.push(Item::Statement(s)),
                Err(e) => errors.push(e),
            },
        }
    }
    if errors.is_empty() {
        Ok(File { items })
    } else {
        Err(Diagnostics(errors))
    }
}

/// Parse one expression on its own (used by tests and the `--set` option).
pub fn parse_expr(src: &str) -> Result<Expr, Diagnostics> {
    let f = parse(&format!("param __e = {src}")).map_err(|Diagnostics(ds)| {
        Diagnostics(
            ds.into_iter()
                .map(|mut d| {
                    let sh = |x: usize| x.saturating_sub(12).min(src.len());
                    d.span = Span::new(sh(d.span.start), sh(d.span.end));
                    d
                })
                .collect(),
        )
    })?;
    match f.items.into_iter().next() {
        Some(Item::Param(ParamDecl { default: Some(e), .. })) => Ok(shift(e, -12)),
        _ => Err(Diagnostics(vec![Diagnostic::error(Code::Syntax, Span::new(0, src.len()), "expected an expression")])),
    }
}

/// `e` with every span moved by `by` bytes (back when negative).
pub(crate) fn shift(mut e: Expr, by: isize) -> Expr {
    fn mv(s: Span, by: isize) -> Span {
        Span::new(s.start.saturating_add_signed(by), s.end.saturating_add_signed(by))
    }
    fn go(e: &mut Expr, by: isize) {
        e.span = mv(e.span, by);
        match &mut e.kind {
            ExprKind::Number { .. } => {}
            ExprKind::Name { ident, blade, .. } => {
                ident.span = mv(ident.span, by);
                if let Some(b) = blade {
                    b.span = mv(b.span, by);
                }
            }
            ExprKind::Neg(a) | ExprKind::Paren(a) => go(a, by),
            ExprKind::Binary { lhs, rhs, .. } => {
                go(lhs, by);
                go(rhs, by);
            }
            ExprKind::Call { func, args } => {
                func.span = mv(func.span, by);
                args.iter_mut().for_each(|a| go(a, by));
            }
        }
    }
    go(&mut e, by);
    e
}

/// Parentheses deeper than [`MAX_DEPTH`] would recurse deeply inside pest
/// itself, so they are rejected before parsing, in one linear scan. So are
/// the other chains that recurse in the operator-precedence parser before any
/// node exists to count: more than [`MAX_DEPTH`] signs in prefix position (a
/// unary `+` builds no node at all) or `^` operators (right-associative) in
/// one statement.
fn nesting_precheck(src: &str) -> Option<Diagnostic> {
    let mut depth = 0usize;
    let mut chain = 0usize;
    let mut in_comment = false;
    // Last significant character of the statement (`None` at its start).
    let mut prev: Option<char> = None;
    for (i, ch) in src.char_indices() {
        if in_comment && ch != '\n' {
            continue;
        }
        match ch {
            '#' => in_comment = true,
            '\n' | ';' => {
                in_comment = false;
                depth = 0;
                chain = 0;
                prev = None;
            }
            '(' => {
                depth += 1;
                if depth > MAX_DEPTH {
                    return Some(nesting_error(Span::new(i, i + 1)));
                }
            }
            ')' => depth = depth.saturating_sub(1),
            '+' | '-' if matches!(prev, None | Some('(' | ',' | '=' | ':' | '+' | '-' | '*' | '/' | '^')) => {
                chain += 1;
                if chain > MAX_DEPTH {
                    return Some(nesting_error(Span::new(i, i + 1)));
                }
            }
            '^' => {
                chain += 1;
                if chain > MAX_DEPTH {
                    return Some(nesting_error(Span::new(i, i + 1)));
                }
            }
            _ => {}
        }
        if !ch.is_whitespace() && ch != '#' && ch != ';' && ch != '\n' {
            prev = Some(ch);
        }
    }
    None
}

fn nesting_error(span: Span) -> Diagnostic {
    Diagnostic::error(Code::NestingLimit, span, format!("expression nested more than {MAX_DEPTH} levels deep"))
        .with_label("nesting limit reached here")
        .with_help(
            "split the expression into parameters or simpler conditions (each operator of a chain, such as a long sum, counts one level)",
        )
}

fn rule_words(r: &Rule) -> &'static str {
    match r {
        Rule::expr | Rule::primary | Rule::quantity_num | Rule::number | Rule::call | Rule::paren | Rule::name => "an expression",
        Rule::ident | Rule::target | Rule::plain_target | Rule::sided_target => "a name",
        Rule::combination => "an expression",
        Rule::blade_index => "`[k]`",
        Rule::blade_count => "a number of blades",
        Rule::kw_blades => "`blades`",
        Rule::hub_opt | Rule::hub_word => "a hub coordinate's `inertia I`, `spring K` or `damper C`",
        Rule::pair_opt | Rule::pair_word => "a translation's `mass MX, MY`, `spring KX, KY` or `damper CX, CY`",
        Rule::rotor_decl | Rule::hub_decl | Rule::hub_translation | Rule::hub_tilt | Rule::kw_rotor | Rule::kw_hub => "a statement",
        Rule::blade_decl | Rule::kw_blade => "a statement",
        Rule::blade_value => "a parameter's value, `NAME = VALUE`",
        Rule::kw_coordinate | Rule::kw_translation | Rule::kw_tilt | Rule::kw_rotation => {
            "`coordinate`, `rotation`, `translation` or `tilt`"
        }
        Rule::every_blade => "`k`",
        Rule::side_fn => "`jump`, `inboard` or `outboard`",
        Rule::joint | Rule::joint_kind | Rule::release | Rule::kw_release => "a statement",
        Rule::joint_opt | Rule::joint_word => "a joint option (`spring K`, `damper C`, `moment M`)",
        Rule::add | Rule::sub | Rule::mul | Rule::div | Rule::pow => "an operator",
        Rule::neg | Rule::pos => "an expression",
        Rule::sep | Rule::EOI => "end of statement",
        Rule::eq => "`=`",
        Rule::colon => "`:`",
        Rule::lparen => "`(`",
        Rule::rparen => "`)`",
        Rule::comma => "`,`",
        Rule::kw_on => "`on`",
        Rule::x_var => "`x`",
        Rule::along_header | Rule::kw_along | Rule::kw_span => "`along span:`",
        Rule::unit => "a unit (`deg` or `rad`)",
        Rule::primes => "`'`",
        Rule::param_decl | Rule::at_header | Rule::spring | Rule::damper | Rule::mass | Rule::load | Rule::constraint => "a statement",
        Rule::kw_param | Rule::kw_at | Rule::kw_spring | Rule::kw_damper | Rule::kw_mass | Rule::kw_load => "a statement",
        _ => "something else",
    }
}

fn found_at(src: &str, pos: usize) -> (String, Span) {
    let rest = &src[pos.min(src.len())..];
    match rest.chars().next() {
        None => ("end of input".into(), Span::new(src.len(), src.len())),
        Some('\n') => ("end of line".into(), Span::new(pos, pos + 1)),
        Some(c) if c.is_alphanumeric() || c == '_' => {
            let w: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '.').collect();
            (format!("`{}`", crate::diag::excerpt(&w)), Span::new(pos, pos + w.len()))
        }
        // Control characters (a NUL byte, a stray escape) are shown escaped.
        Some(c) => (format!("`{}`", crate::diag::escape_controls(&c.to_string())), Span::new(pos, pos + c.len_utf8())),
    }
}

/// Every syntax error of `src`, whose whole-file parse failed with
/// `first`. pest stops at the first error, but no statement spans a
/// newline, so each line can be parsed on its own: one more linear pass,
/// one diagnostic per bad line. A line keeps its newline, so that its
/// messages read as in the whole file (the first equals `first`'s). Only
/// syntax errors are reported then: names checked against a file with
/// lines missing would give misleading errors.
fn syntax_errors(src: &str, first: pest::error::Error<Rule>) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let mut start = 0;
    for line in src.split_inclusive('\n') {
        if let Err(e) = AuxParser::parse(Rule::file, line) {
            out.push(syntax_error_at(src, start + error_pos(&e), &e.variant));
        }
        start += line.len();
    }
    if out.is_empty() {
        out.push(syntax_error_at(src, error_pos(&first), &first.variant));
    }
    out
}

fn error_pos(e: &pest::error::Error<Rule>) -> usize {
    match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    }
}

fn syntax_error_at(src: &str, pos: usize, variant: &pest::error::ErrorVariant<Rule>) -> Diagnostic {
    use pest::error::ErrorVariant;
    let (found, span) = found_at(src, pos);
    let expected = match variant {
        ErrorVariant::ParsingError { positives, .. } => {
            let mut words: Vec<&str> = positives.iter().map(rule_words).collect();
            words.sort_unstable();
            words.dedup();
            if words.contains(&"an expression") {
                words.retain(|w| *w != "a name" && *w != "`(`");
            }
            words
        }
        ErrorVariant::CustomError { .. } => vec![],
    };
    let list = match expected.len() {
        0 => "valid input".to_string(),
        1 => expected[0].to_string(),
        n => format!("{} or {}", expected[..n - 1].join(", "), expected[n - 1]),
    };
    let mut d = Diagnostic::error(Code::Syntax, span, format!("syntax error: expected {list}, found {found}"))
        .with_label(format!("expected {list}"));
    d.help = Some(if found == "`=`" && src[..pos].trim_end().ends_with('=') {
        "write `=` once; conditions read `lhs = rhs`".to_string()
    } else if found.starts_with("`'") {
        "primes (x-derivatives) go on v, w or phi: w', w'', phi'".to_string()
    } else {
        "statements are `param NAME = VALUE`, `at x = STATION:`, `LHS = RHS`, `spring K on Q`, `damper C on Q`, `mass M on Q`, `load on Q = EXPR`, `flap hinge`, `lag hinge`, `pitch joint` or `release Q`".to_string()
    });
    d
}

fn ident(p: Pair<Rule>) -> Ident {
    Ident { name: p.as_str().to_string(), span: p.as_span().into() }
}

fn primes_of(p: Option<Pair<Rule>>) -> u32 {
    p.map(|q| q.as_str().len() as u32).unwrap_or(0)
}

fn param_decl(p: Pair<Rule>) -> Result<ParamDecl, Diagnostic> {
    let span = p.as_span().into();
    let mut name = None;
    let mut default = None;
    for q in p.into_inner() {
        match q.as_rule() {
            Rule::ident => name = Some(ident(q)),
            Rule::expr => default = Some(expr(q)?.0),
            _ => {}
        }
    }
    Ok(ParamDecl { name: name.expect("param has a name"), default, span })
}

fn rotor_decl(p: Pair<Rule>) -> RotorDecl {
    let span = trimmed_span(&p);
    let n = p.into_inner().find(|q| q.as_rule() == Rule::blade_count).expect("rotor has a blade count");
    RotorDecl { blades: n.as_str().parse().ok(), count: n.as_span().into(), span }
}

fn blade_decl(p: Pair<Rule>) -> Result<BladeDecl, Diagnostic> {
    let span = trimmed_span(&p);
    let (mut blade, mut count, mut values) = (None, Span::new(0, 0), Vec::new());
    for q in p.into_inner() {
        match q.as_rule() {
            Rule::blade_count => {
                blade = q.as_str().parse().ok();
                count = q.as_span().into();
            }
            Rule::blade_value => {
                let vspan: Span = q.as_span().into();
                let mut it = q.into_inner();
                let name = ident(it.next().expect("a blade value names its parameter"));
                let e = it.find(|r| r.as_rule() == Rule::expr).expect("a blade value has a value");
                values.push((name, expr(e)?.0, vspan));
            }
            _ => {}
        }
    }
    Ok(BladeDecl { blade, count, values, span })
}

/// The names and `inertia I, spring K, damper C` options of a hub
/// coordinate's or a tilt's declaration.
type HubParts = (Vec<Ident>, Vec<(HubOption, Expr, Span)>, bool);

fn hub_parts(p: Pair<Rule>) -> Result<HubParts, Diagnostic> {
    let (mut names, mut options, mut rotation) = (Vec::new(), Vec::new(), false);
    for q in p.into_inner() {
        match q.as_rule() {
            Rule::kw_rotation => rotation = true,
            Rule::ident => names.push(ident(q)),
            Rule::hub_opt => {
                let ospan: Span = q.as_span().into();
                let mut it = q.into_inner();
                let which = match it.next().expect("hub option word").as_str() {
                    "inertia" => HubOption::Inertia,
                    "spring" => HubOption::Spring,
                    _ => HubOption::Damper,
                };
                options.push((which, expr(it.next().expect("hub option value"))?.0, ospan));
            }
            _ => {}
        }
    }
    Ok((names, options, rotation))
}

fn hub_decl(p: Pair<Rule>) -> Result<HubDecl, Diagnostic> {
    let span = trimmed_span(&p);
    let (names, options, rotation) = hub_parts(p)?;
    let name = names.into_iter().next().expect("hub coordinate has a name");
    Ok(HubDecl { name, rotation, options, span })
}

fn tilt_decl(p: Pair<Rule>) -> Result<TiltDecl, Diagnostic> {
    let span = trimmed_span(&p);
    let (names, options, _) = hub_parts(p)?;
    let [c, s]: [Ident; 2] = names.try_into().expect("a tilt has two names");
    Ok(TiltDecl { names: [c, s], options, span })
}

fn translation_decl(p: Pair<Rule>) -> Result<TranslationDecl, Diagnostic> {
    let span = trimmed_span(&p);
    let mut names = Vec::new();
    let mut options = Vec::new();
    for q in p.into_inner() {
        match q.as_rule() {
            Rule::ident => names.push(ident(q)),
            Rule::pair_opt => {
                let ospan: Span = q.as_span().into();
                let mut it = q.into_inner();
                let which = match it.next().expect("translation option word").as_str() {
                    "mass" => PairOption::Mass,
                    "spring" => PairOption::Spring,
                    _ => PairOption::Damper,
                };
                let mut vals = it.filter(|r| r.as_rule() == Rule::expr);
                let a = expr(vals.next().expect("first value"))?.0;
                let b = expr(vals.next().expect("second value"))?.0;
                options.push((which, a, b, ospan));
            }
            _ => {}
        }
    }
    let [x, y]: [Ident; 2] = names.try_into().expect("a translation has two names");
    Ok(TranslationDecl { names: [x, y], options, span })
}

fn blade_index(p: Option<Pair<Rule>>) -> Option<BladeIndex> {
    let p = p?;
    let span: Span = p.as_span().into();
    let inner = p.into_inner().next();
    let every = inner.as_ref().is_some_and(|n| n.as_rule() == Rule::every_blade);
    let k = inner.filter(|_| !every).and_then(|n| n.as_str().parse().ok());
    Some(BladeIndex { k, every, span })
}

fn target(p: Pair<Rule>) -> Target {
    let span = p.as_span().into();
    let inner = p.into_inner().next().expect("target has a body");
    let (side, plain) = match inner.as_rule() {
        Rule::sided_target => {
            let mut it = inner.into_inner();
            let f = it.next().expect("side function");
            let side = crate::ir::Side::from_function(f.as_str()).expect("grammar's side functions");
            (side, it.find(|q| q.as_rule() == Rule::plain_target).expect("sided target has a quantity"))
        }
        _ => (crate::ir::Side::Plain, inner),
    };
    let mut it = plain.into_inner().peekable();
    let name = ident(it.next().expect("target has a name"));
    let primes = primes_of(it.next_if(|q| q.as_rule() == Rule::primes));
    Target { name, primes, side, blade: blade_index(it.next()), span }
}

/// The statement's span without trailing blanks and comment.
fn trimmed_span(p: &Pair<Rule>) -> Span {
    let s = p.as_span();
    let text = s.as_str();
    let code = text.split('#').next().unwrap_or(text).trim_end();
    Span::new(s.start(), s.start() + code.len())
}

fn statement(p: Pair<Rule>) -> Result<Statement, Diagnostic> {
    let span = trimmed_span(&p);
    let rule = p.as_rule();
    let mut exprs = Vec::new();
    let mut tgt = None;
    let mut joint = None;
    let mut options = Vec::new();
    let mut on = None;
    for q in p.into_inner() {
        match q.as_rule() {
            Rule::expr => exprs.push(expr(q)?.0),
            Rule::target => tgt = Some(target(q)),
            Rule::combination => {
                let e = q.into_inner().next().expect("combination has an expression");
                on = Some(expr(e)?.0);
            }
            Rule::joint_kind => {
                let words: Vec<&str> = q.as_str().split_whitespace().collect();
                joint = Some(match words.first() {
                    Some(&"flap") => crate::ir::JointKind::FlapHinge,
                    Some(&"lag") => crate::ir::JointKind::LagHinge,
                    _ => crate::ir::JointKind::PitchJoint,
                });
            }
            Rule::joint_opt => {
                let ospan: Span = q.as_span().into();
                let mut it = q.into_inner();
                let word = it.next().expect("joint option word");
                let which = match word.as_str() {
                    "spring" => JointOption::Spring,
                    "damper" => JointOption::Damper,
                    _ => JointOption::Moment,
                };
                let e = expr(it.next().expect("joint option value"))?.0;
                options.push((which, e, ospan));
            }
            _ => {}
        }
    }
    let mut exprs = exprs.into_iter();
    let mut next = || exprs.next().expect("grammar guarantees the expressions");
    let word = match rule {
        Rule::spring => Some(crate::ir::Rate::Spring),
        Rule::damper => Some(crate::ir::Rate::Damper),
        Rule::mass => Some(crate::ir::Rate::Mass),
        _ => None,
    };
    if let (Some(word), Some(on)) = (word, on) {
        return Ok(Statement { kind: StatementKind::OnCombination { word, rate: next(), on }, span });
    }
    let kind = match rule {
        Rule::constraint => StatementKind::Constraint { lhs: next(), rhs: next() },
        Rule::spring => StatementKind::Spring { rate: next(), target: tgt.expect("target") },
        Rule::damper => StatementKind::Damper { rate: next(), target: tgt.expect("target") },
        Rule::mass => StatementKind::Mass { rate: next(), target: tgt.expect("target") },
        Rule::load => StatementKind::Load { target: tgt.expect("target"), value: next() },
        Rule::joint => StatementKind::Joint { kind: joint.expect("joint kind"), options },
        Rule::release => StatementKind::Release { target: tgt.expect("target") },
        r => unreachable!("not a statement rule: {r:?}"),
    };
    Ok(Statement { kind, span })
}

type Built = Result<(Expr, usize), Diagnostic>;

fn node(kind: ExprKind, span: Span, depth: usize) -> Built {
    if depth > MAX_DEPTH {
        return Err(nesting_error(span));
    }
    Ok((Expr { kind, span }, depth))
}

fn expr(p: Pair<Rule>) -> Built {
    pratt()
        .map_primary(primary)
        .map_prefix(|op, rhs| {
            let (rhs, d) = rhs?;
            let span = Span::from(op.as_span()).join(rhs.span);
            match op.as_rule() {
                Rule::pos => Ok((rhs, d)),
                _ => node(ExprKind::Neg(Box::new(rhs)), span, d + 1),
            }
        })
        .map_infix(|lhs, op, rhs| {
            let (lhs, dl) = lhs?;
            let (rhs, dr) = rhs?;
            let op = match op.as_rule() {
                Rule::add => BinOp::Add,
                Rule::sub => BinOp::Sub,
                Rule::mul => BinOp::Mul,
                Rule::div => BinOp::Div,
                _ => BinOp::Pow,
            };
            let span = lhs.span.join(rhs.span);
            node(ExprKind::Binary { op, lhs: Box::new(lhs), rhs: Box::new(rhs) }, span, dl.max(dr) + 1)
        })
        .parse(p.into_inner())
}

fn primary(p: Pair<Rule>) -> Built {
    let span: Span = p.as_span().into();
    match p.as_rule() {
        Rule::quantity_num => {
            let mut it = p.into_inner();
            let num = it.next().expect("number");
            let text = num.as_str();
            let value: f64 = text
                .parse()
                .map_err(|_| Diagnostic::error(Code::Syntax, span, format!("`{text}` is not a number")).with_label("not a number"))?;
            let unit = it.next().map(|u| if u.as_str() == "deg" { Unit::Deg } else { Unit::Rad });
            let value = if unit == Some(Unit::Deg) { value.to_radians() } else { value };
            if !value.is_finite() {
                return Err(Diagnostic::error(Code::NonFinite, span, format!("`{text}` overflows a 64-bit float")).with_label("too large"));
            }
            node(ExprKind::Number { value, unit }, span, 1)
        }
        Rule::name => {
            let mut it = p.into_inner().peekable();
            let id = ident(it.next().expect("name"));
            let primes = primes_of(it.next_if(|q| q.as_rule() == Rule::primes));
            node(ExprKind::Name { ident: id, primes, blade: blade_index(it.next()) }, span, 1)
        }
        Rule::paren => {
            let inner = p.into_inner().find(|q| q.as_rule() == Rule::expr).expect("paren has expr");
            let (e, d) = expr(inner)?;
            node(ExprKind::Paren(Box::new(e)), span, d + 1)
        }
        Rule::call => {
            let mut func = None;
            let mut args = Vec::new();
            let mut depth = 0;
            for q in p.into_inner() {
                match q.as_rule() {
                    Rule::ident => func = Some(ident(q)),
                    Rule::expr => {
                        let (e, d) = expr(q)?;
                        depth = depth.max(d);
                        args.push(e);
                    }
                    _ => {}
                }
            }
            node(ExprKind::Call { func: func.expect("call has a name"), args }, span, depth + 1)
        }
        Rule::expr => expr(p),
        r => unreachable!("not a primary: {r:?}"),
    }
}
