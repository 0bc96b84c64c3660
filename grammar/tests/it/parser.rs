//! Every construct of the language parses, and lowers to the right linear
//! forms. Expected coefficients are written by hand from the language spec and
//! compared numerically (coefficients are evaluated with `Scalar::eval`, never
//! compared as printed text).

use auxblade_grammar::ast::{BinOp, ExprKind, Item, StatementKind, Unit};
use auxblade_grammar::ir::{BladeSym, Condition, ConditionKind, Field, Quantity, QuantityKind};
use auxblade_grammar::{compile, parse, parse_expr, Program};
use std::collections::BTreeMap;
use std::f64::consts::PI;

// ---------------------------------------------------------------- helpers

/// Blade symbols used to evaluate coefficients: distinct values so a wrong
/// symbol lookup shows.
const BLADE: [f64; BladeSym::COUNT] = [10.0, 40.0, 1.1e5, 2.2e5, 3.3e4, 14.0, 0.05, 0.07, 0.0, 0.0, 0.0, 0.0];

fn blade(sym: BladeSym) -> f64 {
    BLADE[sym.index()]
}

fn ok(src: &str) -> Program {
    compile(src).unwrap_or_else(|ds| {
        let lines: Vec<String> = ds.0.iter().map(|d| d.plain(src)).collect();
        panic!("expected {src:?} to compile, got:\n{}", lines.join("\n"))
    })
}

/// Parameter values: the declared defaults.
fn defaults(p: &Program) -> Vec<f64> {
    p.params.iter().map(|q| q.default.unwrap_or_else(|| panic!("parameter {} has no default", q.name))).collect()
}

fn q(f: Field, x: u8) -> Quantity {
    Quantity::field(f, x)
}

fn qt(f: Field, x: u8, t: u8) -> Quantity {
    Quantity::field(f, x).with_t_order(t)
}

fn resultant(kind: QuantityKind) -> Quantity {
    Quantity::resultant(kind)
}

/// The terms of `c`, evaluated.
fn terms(c: &Condition, params: &[f64]) -> BTreeMap<Quantity, f64> {
    let mut m = BTreeMap::new();
    for t in c.terms() {
        let prev = m.insert(t.quantity, t.coef.eval(params, &BLADE));
        assert!(prev.is_none(), "quantity {} appears twice in {:?}", t.quantity, c.text);
    }
    m
}

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= 1e-13 * want.abs().max(1.0)
}

/// Asserts that `c` has exactly the terms `want` (values within 1e-13).
fn assert_terms(c: &Condition, params: &[f64], want: &[(Quantity, f64)]) {
    let got = terms(c, params);
    let want_map: BTreeMap<Quantity, f64> = want.iter().copied().collect();
    assert_eq!(got.keys().collect::<Vec<_>>(), want_map.keys().collect::<Vec<_>>(), "quantities of {:?}", c.text);
    for (k, w) in &want_map {
        let g = got[k];
        assert!(close(g, *w), "{:?}: coefficient of {k}: got {g}, want {w}", c.text);
    }
}

fn rest(c: &Condition, params: &[f64]) -> f64 {
    c.rest().eval(params, &BLADE)
}

fn station(c: &Condition, params: &[f64]) -> f64 {
    c.station.eval(params, &BLADE)
}

/// Value of a constant expression parsed on its own (numbers, functions,
/// operators): lowered as a parameter default.
fn value(expr: &str) -> f64 {
    let p = ok(&format!("param e = {expr}"));
    p.params[0].default.expect("default")
}

fn number(src: &str) -> (f64, Option<Unit>) {
    match parse_expr(src).unwrap_or_else(|e| panic!("{src}: {e:?}")).kind {
        ExprKind::Number { value, unit } => (value, unit),
        k => panic!("{src}: not a number: {k:?}"),
    }
}

// ------------------------------------------------------ statement kinds (AST)

#[test]
fn every_statement_kind_parses() {
    let src = "\
param k = 1e4
param c
at x = 0:
  w' = 0
  spring k on w'
  damper c on v''
  mass 2 on phi
  load on phi' = -k*phi
";
    let f = parse(src).expect("parses");
    assert_eq!(f.items.len(), 8);
    match &f.items[0] {
        Item::Param(p) => {
            assert_eq!(p.name.name, "k");
            assert!(matches!(p.default.as_ref().map(|e| &e.kind), Some(ExprKind::Number { value, unit: None }) if *value == 1e4));
        }
        i => panic!("{i:?}"),
    }
    match &f.items[1] {
        Item::Param(p) => {
            assert_eq!(p.name.name, "c");
            assert!(p.default.is_none());
        }
        i => panic!("{i:?}"),
    }
    match &f.items[2] {
        Item::At(h) => {
            assert!(matches!(h.station.kind, ExprKind::Number { value, .. } if value == 0.0));
        }
        i => panic!("{i:?}"),
    }
    let stmt = |i: usize| match &f.items[i] {
        Item::Statement(s) => s.clone(),
        i => panic!("{i:?}"),
    };
    match stmt(3).kind {
        StatementKind::Constraint { lhs, rhs } => {
            assert!(matches!(&lhs.kind, ExprKind::Name { ident, primes: 1, .. } if ident.name == "w"));
            assert!(matches!(rhs.kind, ExprKind::Number { value, .. } if value == 0.0));
        }
        k => panic!("{k:?}"),
    }
    match stmt(4).kind {
        StatementKind::Spring { rate, target } => {
            assert!(matches!(&rate.kind, ExprKind::Name { ident, primes: 0, .. } if ident.name == "k"));
            assert_eq!((target.name.name.as_str(), target.primes), ("w", 1));
        }
        k => panic!("{k:?}"),
    }
    match stmt(5).kind {
        StatementKind::Damper { target, .. } => {
            assert_eq!((target.name.name.as_str(), target.primes), ("v", 2));
        }
        k => panic!("{k:?}"),
    }
    match stmt(6).kind {
        StatementKind::Mass { rate, target } => {
            assert!(matches!(rate.kind, ExprKind::Number { value, .. } if value == 2.0));
            assert_eq!((target.name.name.as_str(), target.primes), ("phi", 0));
        }
        k => panic!("{k:?}"),
    }
    match stmt(7).kind {
        StatementKind::Load { target, value } => {
            assert_eq!((target.name.name.as_str(), target.primes), ("phi", 1));
            assert!(matches!(value.kind, ExprKind::Binary { op: BinOp::Mul, .. }));
        }
        k => panic!("{k:?}"),
    }
    // Statement spans cover the statement text exactly.
    let s = stmt(4);
    assert_eq!(&src[s.span.range()], "spring k on w'");
}

#[test]
fn one_line_block_with_semicolons() {
    let p = ok("at x=0: w = 0; phi' = v");
    assert_eq!(p.conditions.len(), 2);
    for c in &p.conditions {
        assert_eq!(c.kind, ConditionKind::Constraint);
        assert_eq!(station(c, &[]), 0.0);
    }
    assert_terms(&p.conditions[0], &[], &[(q(Field::W, 0), 1.0)]);
    assert_terms(&p.conditions[1], &[], &[(q(Field::Phi, 1), 1.0), (q(Field::V, 0), -1.0)]);
    assert_eq!(p.conditions[1].text, "phi' = v");
    assert_eq!((p.conditions[1].line, p.conditions[1].col), (1, 16));
}

#[test]
fn semicolons_newlines_and_blank_lines_mix() {
    let p = ok("\n\nparam a = 1; param b = 2;\n;;\nat x = 0:\n\n  w = a;; v = b;\n\n");
    assert_eq!(p.params.len(), 2);
    assert_eq!(p.conditions.len(), 2);
    assert_eq!(rest(&p.conditions[0], &defaults(&p)), -1.0);
    assert_eq!(rest(&p.conditions[1], &defaults(&p)), -2.0);
}

#[test]
fn empty_and_comment_only_files_compile_to_nothing() {
    for src in ["", "\n", "# nothing here", "# a\n\n   # b\n", ";"] {
        let p = ok(src);
        assert!(p.params.is_empty() && p.conditions.is_empty(), "{src:?}");
    }
}

#[test]
fn blocks_last_until_the_next_at() {
    let p = ok("at x = 0:\n  w = 0\n  v = 0\nat x = 2:\n  phi = 0\n");
    let xs: Vec<f64> = p.conditions.iter().map(|c| station(c, &[])).collect();
    assert_eq!(xs, [0.0, 0.0, 2.0]);
}

// ---------------------------------------------------------------- comments

#[test]
fn comments_everywhere() {
    let src = "\
# header comment ((((( with ; and = signs
param d3 = 30 deg   # trailing on a param
at x = 0:           # trailing on a header
  # indented comment line
  w' * tan(d3) - phi = 0   # trailing on a condition ; not a separator
";
    let p = ok(src);
    assert_eq!(p.params.len(), 1);
    assert_eq!(p.conditions.len(), 1);
    // The statement text (used in messages) excludes the trailing comment.
    assert_eq!(p.conditions[0].text, "w' * tan(d3) - phi = 0");
    assert_eq!((p.conditions[0].line, p.conditions[0].col), (5, 3));
}

#[test]
fn deep_parens_inside_a_comment_are_not_nesting() {
    let src = format!("# {}\nat x = 0:\n  w = 0", "(".repeat(1000));
    assert_eq!(ok(&src).conditions.len(), 1);
}

// ----------------------------------------------------------------- numbers

#[test]
fn number_forms() {
    for (text, want) in [
        ("12", 12.0),
        ("1.5", 1.5),
        ("1e-3", 1e-3),
        ("2.5E+4", 2.5e4),
        (".5", 0.5),
        ("5.", 5.0),
        ("0", 0.0),
        ("007", 7.0),
        ("1E3", 1000.0),
        ("3e+0", 3.0),
    ] {
        let (v, unit) = number(text);
        assert_eq!(v, want, "{text}");
        assert_eq!(unit, None, "{text}");
    }
}

#[test]
fn units_deg_and_rad() {
    let (v, u) = number("30 deg");
    assert_eq!(u, Some(Unit::Deg));
    assert!((v - PI / 6.0).abs() < 1e-15, "{v}");
    let (v, u) = number("30deg");
    assert_eq!(u, Some(Unit::Deg));
    assert!((v - PI / 6.0).abs() < 1e-15, "{v}");
    let (v, u) = number("0.25 rad");
    assert_eq!((v, u), (0.25, Some(Unit::Rad)));
    assert!((value("180 deg") - PI).abs() < 1e-15);
    assert!((value("1.5e2 deg") - 150f64.to_radians()).abs() < 1e-15);
    assert_eq!(value("2 rad"), 2.0);
    // A unit binds to its number only: `2*90 deg` is 2·(π/2).
    assert!((value("2*90 deg") - PI).abs() < 1e-15);
}

#[test]
fn deg_converts_to_radians_in_coefficients_and_params() {
    let p = ok("param d = 45 deg\nat x = 0:\n  w' * tan(d) + sin(90 deg) * phi = 0");
    assert!((p.params[0].default.unwrap() - PI / 4.0).abs() < 1e-15);
    let vals = defaults(&p);
    assert_terms(&p.conditions[0], &vals, &[(q(Field::W, 1), 1.0), (q(Field::Phi, 0), 1.0)]);
}

// ---------------------------------------------------- functions and operators

#[test]
fn all_functions() {
    let x: f64 = 0.7;
    for (f, want) in
        [("sin", x.sin()), ("cos", x.cos()), ("tan", x.tan()), ("sqrt", x.sqrt()), ("exp", x.exp()), ("ln", x.ln()), ("abs", x.abs())]
    {
        let got = value(&format!("{f}(0.7)"));
        assert!(close(got, want), "{f}: {got} vs {want}");
    }
    assert_eq!(value("abs(-2.5)"), 2.5);
    assert!(close(value("ln(exp(3))"), 3.0));
    assert!(close(value("sqrt(16) + cos(0) * 2"), 6.0));
    // Functions of parameters stay symbolic and are evaluated per value.
    let p = ok("param a\nat x = 0:\n  sqrt(a) * w + exp(a) * v + ln(a) * phi + abs(a) * M_x = 0");
    let a: f64 = 2.0;
    assert_terms(
        &p.conditions[0],
        &[a],
        &[(q(Field::W, 0), a.sqrt()), (q(Field::V, 0), a.exp()), (q(Field::Phi, 0), a.ln()), (resultant(QuantityKind::MX), a.abs())],
    );
}

#[test]
fn operator_precedence_and_associativity() {
    assert_eq!(value("1 + 2 * 3"), 7.0);
    assert_eq!(value("(1 + 2) * 3"), 9.0);
    assert_eq!(value("8 / 4 / 2"), 1.0); // left-assoc
    assert_eq!(value("8 - 4 - 2"), 2.0); // left-assoc
    assert_eq!(value("2 ^ 3 ^ 2"), 512.0); // right-assoc: 2^(3^2)
    assert_eq!(value("(2 ^ 3) ^ 2"), 64.0);
    assert_eq!(value("-2 ^ 2"), -4.0); // -(2^2)
    assert_eq!(value("2 ^ -1"), 0.5);
    assert_eq!(value("- - 3"), 3.0);
    assert_eq!(value("-(-(-3))"), -3.0);
    assert_eq!(value("4 - -2"), 6.0);
    assert_eq!(value("+3"), 3.0);
    assert_eq!(value("2 * -3 + 1"), -5.0);
    assert_eq!(value("2*3^2"), 18.0);
    assert!(close(value("pi"), PI));
    assert!(close(value("2*pi/4"), PI / 2.0));
}

#[test]
fn pow_is_right_associative_in_the_tree() {
    let e = parse_expr("a ^ b ^ c").unwrap();
    match e.kind {
        ExprKind::Binary { op: BinOp::Pow, lhs, rhs } => {
            assert!(matches!(&lhs.kind, ExprKind::Name { ident, .. } if ident.name == "a"));
            assert!(matches!(rhs.kind, ExprKind::Binary { op: BinOp::Pow, .. }));
        }
        k => panic!("{k:?}"),
    }
    // ... while `-` is left-associative.
    let e = parse_expr("a - b - c").unwrap();
    match e.kind {
        ExprKind::Binary { op: BinOp::Sub, lhs, rhs } => {
            assert!(matches!(lhs.kind, ExprKind::Binary { op: BinOp::Sub, .. }));
            assert!(matches!(&rhs.kind, ExprKind::Name { ident, .. } if ident.name == "c"));
        }
        k => panic!("{k:?}"),
    }
}

#[test]
fn nested_parens_and_unary_minus() {
    assert_eq!(value("((((((1 + 2))))))"), 3.0);
    assert_eq!(value("-((2) * (-(3 - 1)))"), 4.0);
    let p = ok("at x = 0:\n  -(-(w')) = ((phi))");
    assert_terms(&p.conditions[0], &[], &[(q(Field::W, 1), 1.0), (q(Field::Phi, 0), -1.0)]);
    // Paren nodes are kept in the AST (printing round-trips).
    let e = parse_expr("((w))").unwrap();
    assert!(matches!(e.kind, ExprKind::Paren(_)));
    assert_eq!(e.to_string(), "((w))");
}

#[test]
fn expression_spans() {
    let e = parse_expr("1 + w'").unwrap();
    assert_eq!(e.span.range(), 0..6);
    match e.kind {
        ExprKind::Binary { rhs, .. } => assert_eq!(rhs.span.range(), 4..6),
        k => panic!("{k:?}"),
    }
}

// ---------------------------------------------------------------- stations

#[test]
fn stations_with_params_and_blade_length() {
    let src = "\
param a = 0.25
param b
at x = 0.5*L:
  w = 0
at x = a*L:
  v = 0
at x = L - b:
  phi = 0
at x = L:
  M_x = 0
";
    let p = ok(src);
    let l = blade(BladeSym::L);
    let vals = [0.25, 1.5];
    let xs: Vec<f64> = p.conditions.iter().map(|c| station(c, &vals)).collect();
    assert_eq!(xs, [0.5 * l, 0.25 * l, l - 1.5, l]);
}

// ----------------------------------------------------------------- lowering

#[test]
fn delta3_condition_lowers_to_tan_and_minus_one() {
    let p = ok("param d3 = 30 deg\nat x = 0:\n  w' * tan(d3) - phi = 0");
    let c = &p.conditions[0];
    assert_eq!(c.kind, ConditionKind::Constraint);
    for d3 in [0.1, 0.7, 1.2] {
        assert_terms(c, &[d3], &[(q(Field::W, 1), d3.tan()), (q(Field::Phi, 0), -1.0)]);
        assert_eq!(rest(c, &[d3]), 0.0);
    }
}

#[test]
fn spring_damper_mass_lower_to_loads_with_time_orders() {
    let p = ok("param k = 1e4\nparam c = 25\nparam mm = 3\nat x = 0:\n  spring k on w'\n  damper c on v'\n  mass mm on phi");
    let vals = defaults(&p);
    let [s, d, m] = &p.conditions[..] else { panic!("{:?}", p.conditions) };
    assert_eq!(s.kind, ConditionKind::Load { target: q(Field::W, 1) });
    assert_terms(s, &vals, &[(qt(Field::W, 1, 0), -1e4)]);
    assert_eq!(d.kind, ConditionKind::Load { target: q(Field::V, 1) });
    assert_terms(d, &vals, &[(qt(Field::V, 1, 1), -25.0)]);
    assert_eq!(m.kind, ConditionKind::Load { target: q(Field::Phi, 0) });
    assert_terms(m, &vals, &[(qt(Field::Phi, 0, 2), -3.0)]);
    for c in [s, d, m] {
        assert_eq!(rest(c, &vals), 0.0);
    }
}

#[test]
fn spring_rate_can_be_an_expression_of_params_and_blade_symbols() {
    let p = ok("param k = 2\nat x = 0:\n  spring k * GJ / L on phi");
    let want = -2.0 * blade(BladeSym::Gj) / blade(BladeSym::L);
    assert_terms(&p.conditions[0], &defaults(&p), &[(q(Field::Phi, 0), want)]);
}

#[test]
fn general_load_with_constant_force() {
    let p = ok("param k = 100\nparam c = 7\nat x = 0:\n  load on phi = -k*phi - c*dot(phi) + 3");
    let c = &p.conditions[0];
    let vals = defaults(&p);
    assert_eq!(c.kind, ConditionKind::Load { target: q(Field::Phi, 0) });
    assert_terms(c, &vals, &[(qt(Field::Phi, 0, 0), -100.0), (qt(Field::Phi, 0, 1), -7.0)]);
    assert_eq!(rest(c, &vals), 3.0);
}

#[test]
fn load_may_couple_quantities_and_use_ddot() {
    let p = ok("at x = 0:\n  load on w' = 2*v'' - 0.5*ddot(w') + dot(M_eta)");
    assert_terms(
        &p.conditions[0],
        &[],
        &[(qt(Field::V, 2, 0), 2.0), (qt(Field::W, 1, 2), -0.5), (resultant(QuantityKind::MEta).with_t_order(1), 1.0)],
    );
}

#[test]
fn distributes_and_collects_like_terms() {
    let p = ok("at x = 0:\n  2*(w' - phi) = phi");
    let c = &p.conditions[0];
    assert_terms(c, &[], &[(q(Field::W, 1), 2.0), (q(Field::Phi, 0), -3.0)]);
    assert_eq!(rest(c, &[]), 0.0);

    let p = ok("param a = 3\nat x = 0:\n  (w + 2*v)/a - (v - 1)*a = 4 + w");
    let c = &p.conditions[0];
    let a = 3.0;
    assert_terms(c, &defaults(&p), &[(q(Field::W, 0), 1.0 / a - 1.0), (q(Field::V, 0), 2.0 / a - a)]);
    // lhs − rhs = … + a − 4  ⇒ rest = a − 4.
    assert!(close(rest(c, &defaults(&p)), a - 4.0));
}

#[test]
fn constants_on_both_sides_go_to_rest() {
    let p = ok("at x = 0:\n  w + 2 = 5 - 3*v");
    let c = &p.conditions[0];
    assert_terms(c, &[], &[(q(Field::W, 0), 1.0), (q(Field::V, 0), 3.0)]);
    assert_eq!(rest(c, &[]), -3.0);
}

#[test]
fn dot_in_constraints_and_of_constants() {
    let p = ok("param c = 4\nat x = 0:\n  c*dot(w' + 2*phi) + v = dot(5)");
    let c = &p.conditions[0];
    assert_terms(c, &defaults(&p), &[(qt(Field::W, 1, 1), 4.0), (qt(Field::Phi, 0, 1), 8.0), (qt(Field::V, 0, 0), 1.0)]);
    // The time derivative of a constant is zero.
    assert_eq!(rest(c, &defaults(&p)), 0.0);
    // dot(dot(...)) is a second derivative, fine in a load.
    let p = ok("at x = 0:\n  load on w = dot(dot(w))");
    assert_terms(&p.conditions[0], &[], &[(qt(Field::W, 0, 2), 1.0)]);
}

#[test]
fn every_field_derivative_up_to_the_limit() {
    let p = ok("at x = 1:\n  v + v' + v'' + v''' + w + w' + w'' + w''' + phi + phi' + phi'' = 0");
    let mut want = Vec::new();
    for x in 0..=3 {
        want.push((q(Field::V, x), 1.0));
        want.push((q(Field::W, x), 1.0));
    }
    for x in 0..=2 {
        want.push((q(Field::Phi, x), 1.0));
    }
    assert_terms(&p.conditions[0], &[], &want);
}

#[test]
fn resultants_and_blade_symbols_in_coefficients() {
    let p = ok("at x = 0:\n  M_eta + EI_flap*w'' = 0\n  M_zeta - EI_lag*v'' + Omega*m*I_chord*I_flap*M_x = 0");
    assert_terms(&p.conditions[0], &[], &[(resultant(QuantityKind::MEta), 1.0), (q(Field::W, 2), blade(BladeSym::EiFlap))]);
    let coupling = blade(BladeSym::Omega) * blade(BladeSym::M) * blade(BladeSym::IChord) * blade(BladeSym::IFlap);
    assert_terms(
        &p.conditions[1],
        &[],
        &[(resultant(QuantityKind::MZeta), 1.0), (q(Field::V, 2), -blade(BladeSym::EiLag)), (resultant(QuantityKind::MX), coupling)],
    );
}

#[test]
fn param_defaults_can_reference_earlier_params() {
    let p = ok("param a = 2\nparam b = a*3 + pi\nparam c = b^2 / a\nparam d = 10 deg + a");
    let d: Vec<f64> = p.params.iter().map(|q| q.default.unwrap()).collect();
    let b = 6.0 + PI;
    assert_eq!(d[0], 2.0);
    assert!(close(d[1], b));
    assert!(close(d[2], b * b / 2.0));
    assert!(close(d[3], 10f64.to_radians() + 2.0));
    let names: Vec<&str> = p.params.iter().map(|q| q.name.as_str()).collect();
    assert_eq!(names, ["a", "b", "c", "d"]);
}

#[test]
fn params_without_default_are_symbolic() {
    let p = ok("param k\nat x = 0:\n  spring k on w");
    assert_eq!(p.params[0].default, None);
    for k in [1.0, 1e6] {
        assert_terms(&p.conditions[0], &[k], &[(q(Field::W, 0), -k)]);
    }
}

#[test]
fn conditions_record_line_col_and_text() {
    let p = ok("param k = 1\n\nat x = 0:\n    w = 0\n  spring k on phi   # root spring\n");
    let c: Vec<(usize, usize, &str)> = p.conditions.iter().map(|c| (c.line, c.col, c.text.as_str())).collect();
    assert_eq!(c, [(4, 5, "w = 0"), (5, 3, "spring k on phi")]);
}

#[test]
fn identifiers_may_contain_keywords_as_prefixes() {
    // `attack`, `onset`, `spring_k`, `mass2`, `x0` are plain identifiers.
    let p = ok("param attack = 1\nparam onset = 2\nparam spring_k = 3\nparam mass2 = 4\nparam x0 = 0\nat x = x0:\n  spring spring_k on w\n  attack*w' + onset*v + mass2*phi = 0");
    assert_eq!(p.params.len(), 5);
    let vals = defaults(&p);
    assert_terms(&p.conditions[0], &vals, &[(q(Field::W, 0), -3.0)]);
    assert_terms(&p.conditions[1], &vals, &[(q(Field::W, 1), 1.0), (q(Field::V, 0), 2.0), (q(Field::Phi, 0), 4.0)]);
}

#[test]
fn whitespace_is_flexible() {
    let a = ok("param d3=30deg\nat x=0:\n\tw'*tan(d3)-phi=0");
    let b = ok("param   d3   =   30   deg\nat   x   =   0   :\n   w'  *  tan ( d3 )  -  phi  =  0  ");
    let (va, vb) = (defaults(&a), defaults(&b));
    assert_eq!(va, vb);
    assert_eq!(terms(&a.conditions[0], &va), terms(&b.conditions[0], &vb));
}

#[test]
fn windows_line_endings() {
    let p = ok("param k = 5\r\nat x = 0:\r\n  spring k on w\r\n  v = 0\r\n");
    assert_eq!(p.conditions.len(), 2);
    assert_terms(&p.conditions[0], &defaults(&p), &[(q(Field::W, 0), -5.0)]);
}

#[test]
fn printing_keeps_degree_literals() {
    let mut bad = Vec::new();
    let extremes = ["1e-300 deg", "89.999 deg", "0.123456789012345678 deg", "1e300 deg", "12345.678 deg", "4.9e-324 deg"].map(String::from);
    for src in (0..3600).map(|i| format!("{} deg", i as f64 / 10.0)).chain(extremes) {
        let printed = parse_expr(&src).unwrap().to_string();
        let reprinted = parse_expr(&printed).unwrap().to_string();
        if number(&printed).0 != number(&src).0 {
            bad.push(format!("{src} -> {printed} -> {reprinted}"));
        }
    }
    assert!(bad.is_empty(), "{} degree literals change value when printed, e.g.\n{}", bad.len(), bad[..bad.len().min(5)].join("\n"));
}

#[test]
fn printing_degree_literals_is_close_and_stable() {
    for i in 0..3600 {
        let src = format!("{} deg", i as f64 / 10.0);
        let printed = parse_expr(&src).unwrap().to_string();
        let reprinted = parse_expr(&printed).unwrap().to_string();
        assert_eq!(printed, reprinted, "{src}");
        let (a, b) = (number(&src).0, number(&printed).0);
        assert!((a - b).abs() <= 2.0 * f64::EPSILON * a.abs(), "{src} -> {printed}");
    }
}
