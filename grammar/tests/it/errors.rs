//! One test per kind of diagnostic. Each pins the `line:col:` of the plain
//! rendering (counted by hand from the source text), the [`Code`], and the
//! source text under the primary span.

use auxblade_grammar::{compile, Code, Diagnostic};

// ---------------------------------------------------------------- helpers

fn errors(src: &str) -> Vec<Diagnostic> {
    match compile(src) {
        Ok(p) => panic!("expected {src:?} to fail, it compiled to {} condition(s)", p.conditions.len()),
        Err(ds) => {
            assert!(!ds.0.is_empty(), "Err with no diagnostics for {src:?}");
            ds.0
        }
    }
}

/// The single diagnostic of `src`: asserts its code, its `line:col:` prefix,
/// and the source text under its span.
fn only(src: &str, code: Code, at: &str, under: &str) -> Diagnostic {
    let ds = errors(src);
    let plain: Vec<String> = ds.iter().map(|d| d.plain(src)).collect();
    assert_eq!(ds.len(), 1, "expected one diagnostic for {src:?}, got:\n{}", plain.join("\n"));
    let d = ds.into_iter().next().unwrap();
    assert_eq!(d.code, code, "{}", plain[0]);
    assert!(plain[0].starts_with(&format!("{at}: ")), "expected `{at}: ...`, got `{}`", plain[0]);
    assert_eq!(&src[d.span.range()], under, "span of `{}`", plain[0]);
    assert!(!d.label.is_empty(), "every diagnostic has a label: {}", plain[0]);
    d
}

fn contains(d: &Diagnostic, needle: &str) {
    assert!(d.message.contains(needle), "message `{}` lacks `{needle}`", d.message);
}

fn hint(d: &Diagnostic) -> &str {
    d.help.as_deref().unwrap_or_else(|| panic!("no hint on `{}`", d.message))
}

/// Names of pest rules that must never leak into what a user reads.
const RULE_NAMES: &[&str] = &[
    "expr",
    "primary",
    "EOI",
    "SOI",
    "quantity_num",
    "param_decl",
    "at_header",
    "x_var",
    "ident",
    "ident_char",
    "kw_param",
    "kw_at",
    "kw_spring",
    "kw_damper",
    "kw_mass",
    "kw_load",
    "kw_on",
    "lparen",
    "rparen",
    "infix",
    "prefix",
    "neg",
    "pos",
    "paren",
    "call",
    "eq",
    "colon",
    "comma",
    "sep",
    "add",
    "sub",
    "mul",
    "div",
    "pow",
    "WHITESPACE",
    "COMMENT",
    "Rule",
];

fn assert_no_rule_names(d: &Diagnostic) {
    let all = format!("{} {} {}", d.message, d.label, d.help.as_deref().unwrap_or(""));
    for word in all.split(|c: char| !(c.is_alphanumeric() || c == '_')) {
        assert!(!RULE_NAMES.contains(&word), "rule name `{word}` leaks into `{all}`");
    }
}

/// A syntax error: code, position, and an "expected …" message in words.
fn syntax(src: &str, at: &str, expected: &[&str], found: &str) -> Diagnostic {
    let ds = errors(src);
    assert_eq!(ds.len(), 1, "{ds:?}");
    let d = ds.into_iter().next().unwrap();
    let plain = d.plain(src);
    assert_eq!(d.code, Code::Syntax, "{plain}");
    assert!(plain.starts_with(&format!("{at}: syntax error: expected ")), "{plain}");
    for e in expected {
        contains(&d, e);
    }
    assert!(d.message.ends_with(&format!("found {found}")), "`{}` should end with `found {found}`", d.message);
    assert_no_rule_names(&d);
    d
}

// ------------------------------------------------------------ syntax errors

#[test]
fn syntax_missing_right_hand_side() {
    syntax("at x = 0:\n  w = \n", "2:7", &["expected", "an expression"], "end of line");
}

#[test]
fn syntax_missing_expression_at_end_of_input() {
    let src = "param k = 1\nat x = 0:\n  spring k on w\n  phi = 2 *";
    syntax(src, "4:12", &["an expression"], "end of input");
}

#[test]
fn syntax_unclosed_paren() {
    syntax("at x = 0:\n  w = (phi + 1\n", "2:15", &["`)`", "an operator"], "end of line");
}

#[test]
fn syntax_param_without_name() {
    syntax("param = 3\n", "1:7", &["a name"], "`=`");
}

#[test]
fn syntax_header_without_colon() {
    syntax("at x = 0\n  w = 0\n", "1:9", &["`:`", "an operator"], "end of line");
}

#[test]
fn syntax_spring_without_on() {
    syntax("at x = 0:\n  spring 3 w\n", "2:12", &["`on`"], "`w`");
}

#[test]
fn syntax_double_equals_has_a_specific_hint() {
    let d = syntax("at x = 0:\n  w == 0\n", "2:6", &["an expression"], "`=`");
    assert!(hint(&d).contains("write `=` once"), "{:?}", d.help);
}

#[test]
fn syntax_primes_on_a_number_have_a_specific_hint() {
    let d = syntax("at x = 0:\n  3' = 0\n", "2:4", &["`=`"], "`'`");
    assert!(hint(&d).contains("primes"), "{:?}", d.help);
}

#[test]
fn syntax_two_expressions_in_a_row() {
    syntax("at x = 0:\n  w = 0 0\n", "2:9", &["an operator", "end of statement"], "`0`");
}

#[test]
fn syntax_stray_character() {
    syntax("at x = 0:\n  w = 3 @ 2\n", "2:9", &["an operator"], "`@`");
}

#[test]
fn syntax_keyword_as_a_name() {
    // `on` is a keyword: it cannot be a parameter name.
    syntax("param on = 1\n", "1:7", &["a name"], "`on`");
}

#[test]
fn syntax_error_position_counts_characters_not_bytes() {
    // `φ` is two bytes in UTF-8 but one column.
    let src = "# φφφ\nat x = 0:\n  φ = 0\n";
    let ds = errors(src);
    let plain = ds[0].plain(src);
    assert!(plain.starts_with("3:3: syntax error"), "{plain}");
    assert!(plain.contains("found `φ`"), "{plain}");
}

#[test]
fn every_bad_line_gets_its_syntax_error() {
    // pest stops at the first error; the other bad lines must be reported
    // too, each at its own line:col, in source order, and the first one
    // exactly as when it is the only error. Good lines give nothing, and
    // a `;` inside a comment is not a statement separator.
    let src = "param k = 1   # a; b\nat x = 0:\n  w = \n  spring k on w'\n  spring 3 w; phi = 0\n  w = 0 0\n";
    let ds = errors(src);
    let plain: Vec<String> = ds.iter().map(|d| d.plain(src)).collect();
    assert_eq!(plain.len(), 3, "{plain:#?}");
    assert!(ds.iter().all(|d| d.code == Code::Syntax), "{plain:#?}");
    for (p, at) in plain.iter().zip(["3:7: ", "5:12: ", "6:9: "]) {
        assert!(p.starts_with(at), "expected `{at}…`, got `{p}`");
    }
    let alone = errors("param k = 1   # a; b\nat x = 0:\n  w = \n");
    assert_eq!(alone.len(), 1);
    assert_eq!(alone[0].plain(src), plain[0]);
    assert!(ds[1].message.ends_with("found `w`"), "{}", ds[1].message);
    ds.iter().for_each(assert_no_rule_names);
}

// --------------------------------------------------------- semantic errors

#[test]
fn unknown_identifier_with_did_you_mean() {
    let d = only("at x = 0:\n  EI_flapp * w'' = 0\n", Code::UnknownName, "2:3", "EI_flapp");
    contains(&d, "unknown name `EI_flapp`");
    assert_eq!(hint(&d), "did you mean `EI_flap`?");
}

#[test]
fn did_you_mean_finds_declared_params() {
    let d = only("param k_flap = 1\nat x = 0:\n  spring k_flp on w'\n", Code::UnknownName, "3:10", "k_flp");
    assert_eq!(hint(&d), "did you mean `k_flap`?");
}

#[test]
fn unknown_identifier_without_a_near_match_lists_the_names() {
    let d = only("at x = 0:\n  zork * w = 0\n", Code::UnknownName, "2:3", "zork");
    let h = hint(&d);
    assert!(h.contains("param zork"), "{h}");
    for name in ["v", "w", "phi", "M_eta", "EI_flap", "GJ", "pi"] {
        assert!(h.contains(name), "{h} lacks {name}");
    }
}

#[test]
fn a_one_letter_name_is_not_suggested_for_another() {
    // `k` is not a typo of the field `v` or `w`: no suggestion, the list
    // of names instead; but a doubled letter still finds its name.
    let d = only("at x = 0:\n  k * w = 0\n", Code::UnknownName, "2:3", "k");
    let h = hint(&d);
    assert!(!h.contains("did you mean"), "{h}");
    assert!(h.contains("param k"), "{h}");
    let d = only("param k = 1\nat x = 0:\n  spring kk on w'\n", Code::UnknownName, "3:10", "kk");
    assert_eq!(hint(&d), "did you mean `k`?");
}

#[test]
fn unknown_function_with_did_you_mean() {
    let d = only("at x = 0:\n  sine(3) * w = 0\n", Code::UnknownName, "2:3", "sine");
    contains(&d, "unknown function `sine`");
    assert_eq!(hint(&d), "did you mean `sin`?");
}

#[test]
fn duplicate_param() {
    let d = only("param k = 1\nparam j = 2\n  param k = 3\n", Code::DuplicateParam, "3:9", "k");
    contains(&d, "`k` is declared twice");
    assert!(hint(&d).contains("1:7"), "hint names the first declaration: {:?}", d.help);
}

#[test]
fn reserved_names() {
    for (name, col) in [("GJ", 7), ("phi", 7), ("sin", 7), ("pi", 7), ("x", 7), ("deg", 7), ("M_x", 7), ("ddot", 7)] {
        let src = format!("param {name} = 1\n");
        let d = only(&src, Code::ReservedName, &format!("1:{col}"), name);
        contains(&d, &format!("`{name}` is a reserved name"));
    }
}

#[test]
fn product_of_field_quantities_inside_dot() {
    // Nonlinear conditions are allowed, but `dot` applies to a
    // linear expression.
    let d = only("at x = 0:\n  dot(w'*phi) = 0\n", Code::NonLinear, "2:7", "w'*phi");
    contains(&d, "product of two field quantities");
}

#[test]
fn nonlinear_conditions_compile_with_their_quantities() {
    // Products, functions, divisors and powers of field quantities, in
    // conditions and in load values: each is a nonlinear body whose
    // linearization at rest is its `terms`.
    for (src, quantities) in [
        ("at x = 0:\n  w'*phi = 0\n", vec!["w'", "phi"]),
        ("at x = 0:\n  2 + (w + 1)*(phi - 1) = 0\n", vec!["w", "phi"]),
        ("at x = 0:\n  sin(phi) = 0\n", vec!["phi"]),
        ("at x = 0:\n  1/(1 + w) = 1\n", vec!["w"]),
        ("at x = 0:\n  w^2 + dot(phi)*abs(dot(phi)) = 0\n", vec!["w", "dot(phi)"]),
        ("at x = 0:\n  load on phi = -2*dot(phi)*abs(dot(phi))\n", vec!["dot(phi)"]),
    ] {
        let p = compile(src).unwrap_or_else(|e| panic!("{src}: {e:?}"));
        let nl = p.conditions[0].nonlinear.as_ref().unwrap_or_else(|| panic!("{src}: not nonlinear"));
        let got: Vec<String> = nl.quantities.iter().map(|q| q.to_string()).collect();
        assert_eq!(got, quantities, "{src}");
    }
    // The linearization of (w + 1)*(phi − 1) + 2 at rest: −w + phi + 1.
    let p = compile("at x = 0:\n  2 + (w + 1)*(phi - 1) = 0\n").unwrap();
    let c = &p.conditions[0];
    let vals: Vec<f64> = c.terms().iter().map(|t| t.coef.eval(&[], &[0.0; 12])).collect();
    assert_eq!(vals, [-1.0, 1.0]);
    assert_eq!(c.rest().eval(&[], &[0.0; 12]), 1.0);
}

#[test]
fn field_in_a_spring_rate() {
    only("at x = 0:\n  spring 3*w on w\n", Code::NonLinear, "2:12", "w");
}

#[test]
fn w_fourth_derivative() {
    let d = only("at x = 0:\n  w'''' = 0\n", Code::DerivativeOrder, "2:3", "w''''");
    assert!(hint(&d).contains("w'''"), "{:?}", d.help);
}

#[test]
fn phi_third_derivative() {
    let d = only("at x = 0:\n  w = phi'''\n", Code::DerivativeOrder, "2:7", "phi'''");
    assert!(hint(&d).contains("phi''"), "{:?}", d.help);
}

#[test]
fn derivative_order_on_a_load_target() {
    only("at x = 0:\n  spring 1 on v''''\n", Code::DerivativeOrder, "2:15", "v''''");
}

#[test]
fn ddot_in_a_constraint() {
    // The span is the quantity under `ddot`, not the whole call.
    let d = only("at x = 0:\n  w + ddot(w') = 0\n", Code::DdotInConstraint, "2:12", "w'");
    contains(&d, "`ddot` is not allowed in a condition");
    assert!(hint(&d).contains("mass"), "{:?}", d.help);
}

#[test]
fn dot_dot_in_a_constraint_is_a_second_derivative_too() {
    only("at x = 0:\n  dot(dot(phi)) = 0\n", Code::DdotInConstraint, "2:11", "phi");
}

#[test]
fn third_time_derivative() {
    let d = only("at x = 0:\n  load on w = dot(dot(ddot(w)))\n", Code::TimeDerivativeOrder, "2:19", "dot(ddot(w))");
    contains(&d, "beyond the second");
}

#[test]
fn negative_station() {
    let d = only("at x = -1:\n  w = 0\n", Code::BadStation, "1:8", "-1");
    contains(&d, "outside the blade");
}

#[test]
fn negative_station_from_constant_arithmetic() {
    only("at x = 2 - 3*1:\n  w = 0\n", Code::BadStation, "1:8", "2 - 3*1");
}

#[test]
fn field_in_a_station() {
    only("at x = 0.5*w:\n  v = 0\n", Code::BadStation, "1:12", "w");
}

#[test]
fn constraint_without_a_field_quantity() {
    let d = only("param a = 1\nat x = 0:\n  a = 2 * pi   # oops\n", Code::NoFieldQuantity, "3:3", "a = 2 * pi");
    contains(&d, "no field quantity");
}

#[test]
fn statement_before_any_at() {
    let d = only("w = 0\nat x = 0:\n  v = 0\n", Code::StatementOutsideBlock, "1:1", "w = 0");
    assert!(hint(&d).contains("at x = 0:"), "{:?}", d.help);
}

#[test]
fn statement_in_a_file_without_any_at() {
    only("param k = 1\nspring k on w\n", Code::StatementOutsideBlock, "2:1", "spring k on w");
}

#[test]
fn load_on_a_resultant() {
    let d = only("at x = 0:\n  spring 3 on M_x\n", Code::BadLoadTarget, "2:15", "M_x");
    contains(&d, "not on `M_x`");
    only("param k = 1\nat x = 0:\n  load on k = w\n", Code::BadLoadTarget, "3:11", "k");
}

#[test]
fn primes_on_a_param() {
    let d = only("param k = 1\nat x = 0:\n  k' * w = 0\n", Code::PrimesOnNonField, "3:3", "k'");
    contains(&d, "`k` cannot take x-derivatives");
}

#[test]
fn primes_on_a_resultant_or_blade_symbol() {
    only("at x = 0:\n  M_eta' = 0\n", Code::PrimesOnNonField, "2:3", "M_eta'");
    only("at x = 0:\n  GJ'*phi = 0\n", Code::PrimesOnNonField, "2:3", "GJ'");
}

#[test]
fn wrong_number_of_arguments() {
    let d = only("at x = 0:\n  sin(1, 2)*w = 0\n", Code::BadCall, "2:3", "sin(1, 2)");
    contains(&d, "takes one argument, found 2");
}

#[test]
fn dot_outside_a_condition() {
    only("at x = dot(1):\n  w = 0\n", Code::BadCall, "1:8", "dot(1)");
}

#[test]
fn param_default_with_a_blade_symbol_or_an_unset_param() {
    only("param c = L\n", Code::BadParamDefault, "1:11", "L");
    let d = only("param a\nparam b = a + 1\n", Code::BadParamDefault, "2:11", "a + 1");
    contains(&d, "uses `a`, which has no default");
}

#[test]
fn non_finite_numbers() {
    let d = only("param a = 1e400\n", Code::NonFinite, "1:11", "1e400");
    contains(&d, "overflows");
    only("param a = tan(90 deg)\n", Code::NonFinite, "1:11", "tan(90 deg)");
    only("param a = 0\nparam b = 1/a\n", Code::NonFinite, "2:11", "1/a");
}

// -------------------------------------------------------- nesting and depth

#[test]
fn parens_1000_deep_hit_the_nesting_limit() {
    let src = format!("at x = 0:\n  w = {}1{}\n", "(".repeat(1000), ")".repeat(1000));
    let ds = errors(&src);
    assert_eq!(ds.len(), 1);
    assert_eq!(ds[0].code, Code::NestingLimit);
    // "  w = " is 6 columns; the limit is 200, so the 201st `(` is flagged.
    let plain = ds[0].plain(&src);
    assert!(plain.starts_with("2:207: "), "{plain}");
    assert!(plain.contains("nested more than 200 levels"), "{plain}");
}

#[test]
fn a_long_flat_sum_counts_its_operators_and_the_hint_says_so() {
    // 200 terms (199 operators) compile; 250 do not, with a hint that
    // explains why a sum without parentheses is "nested".
    let sum = |n: usize| format!("at x = 0:\n  {} = 0\n", vec!["w"; n].join(" + "));
    assert!(compile(&sum(200)).is_ok());
    let ds = errors(&sum(250));
    assert_eq!(ds.len(), 1);
    assert_eq!(ds[0].code, Code::NestingLimit);
    assert!(hint(&ds[0]).contains("such as a long sum"), "{}", hint(&ds[0]));
}

#[test]
fn calls_1000_deep_hit_the_nesting_limit() {
    let src = format!("param a = {}1{}\n", "sin(".repeat(1000), ")".repeat(1000));
    let ds = errors(&src);
    assert_eq!(ds.len(), 1);
    assert_eq!(ds[0].code, Code::NestingLimit);
}

#[test]
fn parens_at_the_limit_still_compile() {
    // 199 parens plus the number: 200 levels.
    let src = format!("at x = 0:\n  w = {}1{}\n", "(".repeat(199), ")".repeat(199));
    compile(&src).unwrap_or_else(|ds| panic!("{}", ds.0[0].plain(&src)));
}

/// Either compiles or fails cleanly with a syntax-free, non-empty diagnostic
/// list; never panics or overflows the (2 MiB) test-thread stack.
fn compiles_or_clean_error(src: &str) {
    if let Err(ds) = compile(src) {
        assert!(!ds.0.is_empty());
        for d in &ds.0 {
            assert!(d.span.end <= src.len());
            let _ = d.plain(src);
        }
    }
}

#[test]
fn unary_minus_1000_deep_does_not_crash() {
    let src = format!("at x = 0:\n  w = {}1\n", "-".repeat(1000));
    compiles_or_clean_error(&src);
    let src = format!("at x = 0:\n  w = {}phi\n", "- ".repeat(1000));
    compiles_or_clean_error(&src);
}

#[test]
fn unary_minus_4000_deep_does_not_crash() {
    let src = format!("param a = {}1\n", "-".repeat(4000));
    compiles_or_clean_error(&src);
}

#[test]
fn sum_of_2000_terms_does_not_crash() {
    let src = format!("at x = 0:\n  {} = 0\n", vec!["w"; 2000].join(" + "));
    compiles_or_clean_error(&src);
    let src = format!("at x = 0:\n  {} = 0\n", vec!["w"; 2000].join("+"));
    compiles_or_clean_error(&src);
}

#[test]
fn power_chain_of_2000_does_not_crash() {
    // `^` is right-associative: this recurses, unlike a sum.
    let src = format!("param a = {}1\n", "1^".repeat(2000));
    compiles_or_clean_error(&src);
}

// ------------------------------------------------------- error collection

#[test]
fn all_errors_in_a_file_are_collected_in_source_order() {
    let src = "\
param k = 1
param k = 2
at x = 0:
  dot(w*v) = 0
  spring k on M_x
";
    let ds = errors(src);
    let got: Vec<(Code, String)> = ds.iter().map(|d| (d.code, d.plain(src).split(": ").next().unwrap().to_string())).collect();
    assert_eq!(
        got,
        [(Code::DuplicateParam, "2:7".to_string()), (Code::NonLinear, "4:7".to_string()), (Code::BadLoadTarget, "5:15".to_string()),]
    );
}

#[test]
fn both_sides_of_one_condition_report() {
    // A nonlinear condition is lowered as such; only the unknown name is
    // an error, and an error on the left side is kept beside it.
    let src = "at x = 0:\n  w + sin(phi) = zork\n";
    let ds = errors(src);
    let got: Vec<Code> = ds.iter().map(|d| d.code).collect();
    assert_eq!(got, [Code::UnknownName]);
    assert!(ds[0].plain(src).starts_with("2:18:"));
    let src = "at x = 0:\n  foo + sin(phi) = zork\n";
    let got: Vec<String> = errors(src).iter().map(|d| d.plain(src).split(": ").next().unwrap().to_string()).collect();
    assert_eq!(got, ["2:3", "2:20"]);
}

#[test]
fn errors_on_one_line_separated_by_semicolons() {
    let src = "at x = 0: w = 1; zork = 2; at x = 1: dot(v*v) = 0";
    let ds = errors(src);
    let got: Vec<String> = ds.iter().map(|d| d.plain(src).split(": ").next().unwrap().to_string()).collect();
    assert_eq!(got, ["1:18", "1:42"]);
}

#[test]
fn a_failed_station_does_not_cascade() {
    // The block's conditions have no station; only the station is reported,
    // and later blocks are still checked.
    let src = "at x = zork:\n  w = 0\nat x = 0:\n  dot(v*w) = 0\n";
    let ds = errors(src);
    let got: Vec<Code> = ds.iter().map(|d| d.code).collect();
    assert_eq!(got, [Code::UnknownName, Code::NonLinear]);
}

#[test]
fn statement_outside_block_is_reported_after_an_unrelated_error() {
    let src = "param k = 1\nparam k = 2\nw = 0\nat x = 0:\n  v = 0\n";
    let ds = errors(src);
    let got: Vec<Code> = ds.iter().map(|d| d.code).collect();
    assert_eq!(got, [Code::DuplicateParam, Code::StatementOutsideBlock]);
}
